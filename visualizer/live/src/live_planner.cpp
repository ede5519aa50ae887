#include "vdrum/live/live_planner.hpp"

#include <algorithm>
#include <cmath>

namespace vdrum::live {
namespace {

constexpr float kPinCost = 1e5f;       // playing a pinned stroke with the other arm: never chosen
constexpr double kDedupe_s = anim::kDedupeWindow_s + 1e-4;  // a little wider than make_events'
constexpr double kWindowLead_s = 0.5;  // planning times start this long before the window's first note

bool is_leg_event(DrumEvent e) { return e == DrumEvent::Bass || e == DrumEvent::HiHatPedal; }

}  // namespace

const char* source_name(Source s) { return s == Source::Jack ? "jack" : "osc"; }

const char* reason_name(Reason r) {
  switch (r) {
    case Reason::None: return "played";
    case Reason::NoteOff: return "note_off";
    case Reason::NotDrumChannel: return "not_drum_channel";
    case Reason::Unplayable: return "unplayable";
    case Reason::Duplicate: return "duplicate";
    case Reason::TooDense: return "too_dense";
    case Reason::ChordDropped: return "chord_dropped";
    case Reason::TooFarAhead: return "too_far_ahead";
    case Reason::Overload: return "overload";
    case Reason::Exit: return "exit";
  }
  return "?";
}

float LivePicture::fade(double t) const {
  if (blend_s_ <= 0.0 || t >= replan_s_ + blend_s_) return 0.0f;
  if (t <= replan_s_) return 1.0f;
  const float u = static_cast<float>((t - replan_s_) / blend_s_);
  return 1.0f - u * u * (3.0f - 2.0f * u);  // smoothstep: no kink where the fade starts or ends
}

anim::LimbPose LivePicture::limb_pose(anim::Limb l, double t) const {
  anim::LimbPose p = anim_.limb_pose(l, t - shift_s_);
  const float k = fade(t);
  if (k > 0.0f) {
    const anim::LimbPose& o = offset_[static_cast<size_t>(l)];
    for (int i = 0; i < anim::kLimbDof; ++i) p.q[i] += k * o.q[i];
    p.lift += k * o.lift;
  }
  return p;
}

void LivePicture::sample(double t, anim::Frame& f) const {
  anim_.sample(t - shift_s_, f);
  f.time_s = t;
  if (fade(t) <= 0.0f) return;
  for (int l = 0; l < anim::kLimbCount; ++l) {
    const anim::LimbPose p = limb_pose(static_cast<anim::Limb>(l), t);
    anim::set_limb(f.angles, static_cast<anim::Limb>(l), p);
    f.lift[l] = p.lift;
  }
  anim_.poses().skeleton.forward(f.angles, f.nodes);
  f.stick_tip[0] = glm::vec3(f.nodes[anim::idx(anim::Node::l_stick_tip)][3]);
  f.stick_tip[1] = glm::vec3(f.nodes[anim::idx(anim::Node::r_stick_tip)][3]);
}

LivePlanner::LivePlanner(const anim::Drummer& drummer, const LiveConfig& config) : drummer_(drummer), config_(config) {
  config_.lookahead_s = std::max(0.0, config_.lookahead_s);
  anim::StrokeTiming& tm = drummer_.poses.data.timing;
  windup_s_ = std::min(tm.before_s, config_.lookahead_s);
  tm.before_s = windup_s_;
  // Each plan sees only a sliding window, so its torso lean could differ from the last plan's:
  // live, the torso stays upright (the limbs' fade-in does not cover it).
  drummer_.poses.data.lean_twist = drummer_.poses.data.lean_bend = 0.0f;
  // The fade ends well before the contact it leads to, so the stick reaches the strike point exactly.
  blend_s_ = config_.lookahead_s > 0.0 ? std::min(0.25 * windup_s_, 0.010) : 0.0;
  replan(0.0);
}

void LivePlanner::reject(const LiveNote& n, Reason r, const DrumEvent* ev) {
  NoteOutcome o;
  o.in = n;
  o.reason = r;
  if (ev) {
    o.has_event = true;
    o.event = *ev;
  }
  ++counters_.by_reason[static_cast<size_t>(r)];
  outcomes_.push_back(o);
}

void LivePlanner::add(const LiveNote& n, double now_s) {
  ++counters_.notes_in;
  if (n.note_off || n.velocity == 0) return reject(n, Reason::NoteOff);
  if (n.channel != kGmDrumChannel && !config_.any_channel) return reject(n, Reason::NotDrumChannel);
  const std::optional<DrumEvent> ev = drummer_.kit.gm_event(n.note);
  if (!ev) return reject(n, Reason::Unplayable);
  if (n.due_s > now_s + config_.max_ahead_s) return reject(n, Reason::TooFarAhead, &*ev);
  double contact = n.due_s + config_.lookahead_s;
  bool late = false;
  if (contact < now_s) {  // not before it is known: a timetag already past is late
    late = contact < now_s - 1e-3;  // e.g. a past timetag, or input read late on a loaded machine
    contact = now_s;
  }
  // Offline rules first: the same event twice within the dedupe window is one stroke.
  const auto first = std::lower_bound(window_.begin(), window_.end(), contact - config_.hand_gap_s - config_.leg_gap_s,
                                      [](const Slot& s, double t) { return s.o.contact_s < t; });
  int hands_near = 0;
  for (auto it = first; it != window_.end() && it->o.contact_s <= contact + config_.hand_gap_s + config_.leg_gap_s; ++it) {
    const double d = std::abs(it->o.contact_s - contact);
    if (it->o.event == *ev && d <= kDedupe_s) {
      if (!it->pinned) it->velocity = std::max(it->velocity, n.velocity / 127.0f);
      return reject(n, Reason::Duplicate, &*ev);
    }
    if (is_leg_event(*ev)) {
      if (it->o.event == *ev && d < config_.leg_gap_s) return reject(n, Reason::TooDense, &*ev);
    } else if (!is_leg_event(it->o.event) && d < config_.hand_gap_s) {
      ++hands_near;
    }
  }
  if (hands_near >= 3) return reject(n, Reason::TooDense, &*ev);
  size_t waiting = 0;
  for (auto it = window_.rbegin(); it != window_.rend() && !it->pinned; ++it) ++waiting;
  if (waiting >= config_.max_waiting) return reject(n, Reason::Overload, &*ev);

  Slot s;
  s.o.in = n;
  s.o.has_event = true;
  s.o.event = *ev;
  s.o.contact_s = contact;
  s.o.late = late;
  s.velocity = std::min(1.0f, n.velocity / 127.0f);
  const auto at = std::upper_bound(window_.begin(), window_.end(), contact,
                                   [](double t, const Slot& x) { return t < x.o.contact_s; });
  window_.insert(at, s);
  if (late) ++counters_.late;
  dirty_ = true;
}

void LivePlanner::replan(double now_s) {
  const double shift = window_.empty() ? now_s - kWindowLead_s : window_.front().o.contact_s - kWindowLead_s;
  std::vector<NoteEvent> notes;
  std::vector<std::array<float, 2>> arm_cost;
  notes.reserve(window_.size());
  arm_cost.reserve(window_.size());
  const auto& gm = drummer_.kit.gm;
  for (const Slot& s : window_) {
    NoteEvent e;
    e.time_s = s.o.contact_s - shift;
    e.channel = kGmDrumChannel;
    // Any GM note of this event will do: the planner maps it back.
    for (size_t i = 0; i < gm.size(); ++i)
      if (gm[i] == s.o.event) {
        e.note = static_cast<uint8_t>(35 + i);
        break;
      }
    e.velocity = static_cast<uint8_t>(std::clamp(std::lround(s.velocity * 127.0f), 1L, 127L));
    notes.push_back(e);
    std::array<float, 2> c{0.0f, 0.0f};
    if (s.pinned && s.o.limb == static_cast<int8_t>(anim::Limb::LeftArm)) c[1] = kPinCost;
    if (s.pinned && s.o.limb == static_cast<int8_t>(anim::Limb::RightArm)) c[0] = kPinCost;
    arm_cost.push_back(c);
  }
  anim::Animation a = anim::Animation::plan(drummer_, notes, arm_cost);
  ++counters_.plans;
  // One event per window note, in the same order: the window holds no duplicates and is sorted.
  const auto& hits = a.hits();
  if (hits.size() == window_.size())
    for (size_t i = 0; i < hits.size(); ++i)
      if (!window_[i].pinned) window_[i].o.limb = hits[i].limb;

  auto pic = std::make_shared<LivePicture>(std::move(a), shift, now_s, blend_s_);
  // Start from what is on screen: the old picture's pose now, minus the new plan's.
  if (picture_ && blend_s_ > 0.0)
    for (int l = 0; l < anim::kLimbCount; ++l) {
      const anim::Limb limb = static_cast<anim::Limb>(l);
      const anim::LimbPose was = picture_->limb_pose(limb, now_s), now = pic->anim_.limb_pose(limb, now_s - shift);
      anim::LimbPose& o = pic->offset_[static_cast<size_t>(l)];
      for (int i = 0; i < anim::kLimbDof; ++i) o.q[i] = was.q[i] - now.q[i];
      o.lift = was.lift - now.lift;
    }
  picture_ = std::move(pic);
}

bool LivePlanner::update(double now_s) {
  // Retire played notes that no longer shape the motion, and keep the window bounded.
  // In batches (a quarter second apart), so retiring does not re-plan at every note.
  if (!window_.empty() && window_.front().pinned &&
      (window_.front().o.contact_s < now_s - config_.history_s - 0.25 || window_.size() > config_.max_window))
    while (!window_.empty() && window_.front().pinned &&
           (window_.front().o.contact_s < now_s - config_.history_s || window_.size() > config_.max_window)) {
      window_.pop_front();
      dirty_ = true;
    }
  const bool planned = dirty_;
  if (dirty_) replan(now_s);
  dirty_ = false;
  // Pin the strokes that start now; decide their outcome.
  for (auto it = window_.begin(); it != window_.end();) {
    Slot& s = *it;
    if (s.pinned || s.o.contact_s - windup_s_ > now_s + config_.freeze_ahead_s) {
      ++it;
      continue;
    }
    s.pinned = true;
    if (s.o.limb == anim::kNoLimb) {
      s.o.reason = Reason::ChordDropped;
      ++counters_.by_reason[static_cast<size_t>(Reason::ChordDropped)];
      outcomes_.push_back(s.o);
      it = window_.erase(it);  // not played: it must not hold a place in later plans
      dirty_ = true;
      continue;
    }
    ++counters_.played;
    outcomes_.push_back(s.o);
    ++it;
  }
  return planned;
}

void LivePlanner::finish() {
  for (Slot& s : window_)
    if (!s.pinned) {
      s.pinned = true;
      s.o.reason = Reason::Exit;
      ++counters_.by_reason[static_cast<size_t>(Reason::Exit)];
      outcomes_.push_back(s.o);
    }
}

void LivePlanner::take_outcomes(std::vector<NoteOutcome>& out) {
  out.insert(out.end(), outcomes_.begin(), outcomes_.end());
  outcomes_.clear();
}

}  // namespace vdrum::live
