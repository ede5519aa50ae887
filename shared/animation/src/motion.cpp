// Key frames of every limb: strokes of three key frames, merged where they overlap, with early
// moves between drums; the hi-hat foot follows open and closed hits and pedal strokes.
#include <algorithm>
#include <cmath>

#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "vdrum/animation/animation.hpp"
#include "vdrum/animation/collision.hpp"

namespace vdrum::anim {
namespace {

LimbPose lerp(const LimbPose& a, const LimbPose& b, float u) {
  LimbPose p;
  for (int i = 0; i < kLimbDof; ++i) p.q[i] = a.q[i] + (b.q[i] - a.q[i]) * u;
  p.lift = a.lift + (b.lift - a.lift) * u;
  return p;
}

// DOWN + s * (UP - DOWN), per joint (and the lift).
LimbPose toward_up(const LimbPose& down, const LimbPose& up, float s) { return lerp(down, up, s); }

struct Stroke {
  double t;
  DrumEvent event;
  float vel;  // stroke height factor
  bool roll = false;  // the other hand plays the same piece close by: rise along the roll UP pose
  int lean = kUpright;  // the torso's lean at contact (arm poses solved for it)
};

// A stroke is part of a two-hand roll when the other arm strikes the same piece this close to it.
constexpr double kRollWindow_s = 0.25;

constexpr double kMinKeyGap_s = 1e-4;
constexpr double kMinTravel_s = 0.1;

void push(std::vector<KeyFrame>& k, double t, const LimbPose& p, KeyKind kind) {
  if (!k.empty() && t < k.back().time_s + kMinKeyGap_s) {
    if (kind != KeyKind::Contact) return;  // contacts are never moved or dropped
    while (!k.empty() && k.back().kind != KeyKind::Contact && t < k.back().time_s + kMinKeyGap_s) k.pop_back();
    if (!k.empty() && t < k.back().time_s + kMinKeyGap_s) t = k.back().time_s + kMinKeyGap_s;
  }
  k.push_back({t, p, kind});
}

}  // namespace

struct MotionBuilder {
  static std::vector<KeyFrame> stroke_track(const Animation& a, Limb limb, const std::vector<Stroke>& strokes,
                                            const LimbPose& rest) {
    const PoseSet& ps = a.poses_;
    const StrokeTiming& tm = ps.data.timing;
    const size_t li = static_cast<size_t>(limb);
    auto down_of = [&](const Stroke& x) -> const LimbPose& {
      const size_t e = static_cast<size_t>(x.event);
      return li < 2 ? ps.lean[x.lean].down[li][e] : ps.down[li][e];
    };
    auto up_of = [&](const Stroke& x) -> const LimbPose& {
      const size_t e = static_cast<size_t>(x.event);
      return li < 2 ? ps.lean[x.lean].up[li][e] : ps.up[li][e];
    };
    std::vector<KeyFrame> k;
    k.reserve(strokes.size() * 3 + 4);
    const double t0 = strokes.empty() ? 0.0 : std::min(0.0, strokes.front().t - tm.before_s - tm.travel_max_s - 0.1);
    k.push_back({t0, rest, KeyKind::After});
    const Stroke* prev = nullptr;
    for (const Stroke& s : strokes) {
      const size_t e = static_cast<size_t>(s.event);
      const LimbPose& D = down_of(s);
      const LimbPose& U = s.roll && li < 2 ? ps.lean[s.lean].up_roll[li][e] : up_of(s);
      const float el = a.kit_.events[e].elasticity;
      const LimbPose before = toward_up(D, U, s.vel), after = toward_up(D, U, s.vel * el);
      double tb = s.t - tm.before_s;
      double after_at = prev ? prev->t + tm.after_s : t0;
      // A move to another piece needs time between `after` and `before`: with less than
      // kMinTravel_s there, both come closer to their contacts (quicker strokes) to make room.
      const bool other_piece = prev && a.kit_.event(prev->event).piece != a.kit_.event(s.event).piece;
      if (other_piece && tb > after_at && tb < after_at + kMinTravel_s) {
        const double shrink = (s.t - prev->t - kMinTravel_s) / (tm.before_s + tm.after_s);
        if (shrink > 0.3 && k.back().kind == KeyKind::After && std::abs(k.back().time_s - after_at) < 1e-9) {
          const KeyFrame f = k.back();
          k.pop_back();
          after_at = prev->t + tm.after_s * shrink;
          push(k, after_at, f.pose, KeyKind::After);
          tb = s.t - tm.before_s * shrink;
        }
      }
      if (prev && tb <= after_at) {
        // Overlap: the previous `after` and this `before` become one key frame between the contacts.
        const KeyFrame prev_after = k.back();
        if (prev_after.kind == KeyKind::After) k.pop_back();
        const double gap = s.t - prev->t;
        const double frac = tm.after_s / (tm.after_s + tm.before_s);
        const LimbPose& prevD = down_of(*prev);
        const LimbPose contact_mid = lerp(prevD, D, 0.5f);
        const LimbPose avg = lerp(prev_after.pose, before, 0.5f);
        const float scale = static_cast<float>(std::clamp(gap / (tm.before_s + tm.after_s), 0.35, 1.0));
        const bool same_piece = a.kit_.event(prev->event).piece == a.kit_.event(s.event).piece;
        // Between two drums the stick travels high (the UP poses), clear of the other hand.
        const LimbPose merged = same_piece ? lerp(contact_mid, avg, scale)
                                           : lerp(up_of(*prev), U, 0.5f);
        push(k, prev->t + gap * frac, merged, KeyKind::After);
      } else {
        const double free_from = after_at;
        const bool idle = !prev || s.t - prev->t > tm.idle_home_s;
        if (idle && prev) {
          const double home_at = free_from + tm.travel_max_s, leave_at = tb - tm.travel_max_s;
          if (leave_at > home_at) {
            push(k, home_at, rest, KeyKind::After);
            push(k, leave_at, rest, KeyKind::After);
          }
        } else if (!idle) {
          // Leave early: arrive above the next drum as soon as a move allows, then wait there.
          const double arrive = std::min(free_from + tm.travel_max_s, tb);
          const size_t pe = static_cast<size_t>(prev->event);
          if (a.kit_.events[pe].piece != a.kit_.event(s.event).piece && arrive - free_from > 0.04)
            push(k, 0.5 * (free_from + arrive), lerp(up_of(*prev), U, 0.5f), KeyKind::After);
          if (arrive < tb - 1e-3) push(k, arrive, before, KeyKind::Before);
        } else {
          const double leave_at = tb - tm.travel_max_s;
          if (leave_at > k.back().time_s + 1e-3) push(k, leave_at, rest, KeyKind::After);
        }
        if (idle && tb - k.back().time_s > 0.04)
          push(k, 0.5 * (k.back().time_s + tb), lerp(rest, U, 0.5f), KeyKind::After);
        push(k, tb, before, KeyKind::Before);
      }
      push(k, s.t, D, KeyKind::Contact);
      push(k, s.t + tm.after_s, after, KeyKind::After);
      prev = &s;
    }
    if (prev) push(k, prev->t + tm.after_s + tm.travel_max_s, rest, KeyKind::After);
    return k;
  }

  // The hi-hat foot: lift 1 = open. Open hits need it open, closed hits closed, pedal strokes press it.
  static std::vector<KeyFrame> hihat_track(const Animation& a, Limb leg, const std::vector<AnimEvent>& events,
                                           const std::vector<PlannedHit>& hits) {
    const PoseSet& ps = a.poses_;
    const StrokeTiming& tm = ps.data.timing;
    const size_t li = static_cast<size_t>(leg);
    const size_t pe = static_cast<size_t>(DrumEvent::HiHatPedal);
    const LimbPose& D = ps.down[li][pe];
    const LimbPose& U = ps.up[li][pe];
    struct Req {
      double t;
      float lift;
      bool hard;
    };
    std::vector<Req> req;
    for (size_t i = 0; i < events.size(); ++i) {
      const AnimEvent& ev = events[i];
      if (ev.event == DrumEvent::HiHatPedal) {
        const float v = ps.data.timing.min_lift + (1.0f - ps.data.timing.min_lift) * ev.velocity;
        const float el = a.kit_.event(DrumEvent::HiHatPedal).elasticity;
        req.push_back({ev.time_s - tm.before_s, v, false});
        req.push_back({ev.time_s, 0.0f, true});
        req.push_back({ev.time_s + tm.after_s, v * el, false});
      } else if (hits[i].limb != kNoLimb && (ev.event == DrumEvent::HiHatOpen || ev.event == DrumEvent::HiHatClosed)) {
        req.push_back({ev.time_s, ev.event == DrumEvent::HiHatOpen ? 1.0f : 0.0f, true});
      }
    }
    std::stable_sort(req.begin(), req.end(), [](const Req& x, const Req& y) { return x.t < y.t; });
    // Soft keys give way to hard ones nearby.
    std::vector<Req> r;
    for (size_t i = 0; i < req.size(); ++i) {
      if (!req[i].hard) {
        bool clash = false;
        for (size_t j = i; j-- > 0 && req[i].t - req[j].t < 0.03;) clash |= req[j].hard;
        for (size_t j = i + 1; j < req.size() && req[j].t - req[i].t < 0.03; ++j) clash |= req[j].hard;
        if (clash) continue;
      }
      r.push_back(req[i]);
    }
    std::vector<KeyFrame> k;
    k.reserve(r.size() * 2 + 2);
    auto pose = [&](float lift) { return toward_up(D, U, lift); };
    const double t0 = r.empty() ? 0.0 : std::min(0.0, r.front().t - 1.0);
    k.push_back({t0, ps.rest[li], KeyKind::After});
    constexpr double kChange_s = 0.08;  // the foot opens or closes the hi-hat in this time
    for (const Req& q : r) {
      const KeyFrame& last = k.back();
      if (std::abs(last.pose.lift - q.lift) > 1e-3f && q.t - kChange_s > last.time_s + 1e-3)
        push(k, q.t - kChange_s, last.pose, KeyKind::After);
      push(k, q.t, pose(q.lift), q.hard && q.lift == 0.0f ? KeyKind::Contact : KeyKind::After);
    }
    return k;
  }
};

Drummer make_drummer(const Kit& kit, const PoseData& poses, const AssignWeights& weights) {
  Drummer d{kit, solve_poses(kit, poses), weights, {}};
  d.hands = hand_position_table(d.kit, d.poses, weights);
  return d;
}

Drummer load_drummer(const std::string& kit_path, const std::string& poses_path) {
  return make_drummer(load_kit(kit_path.empty() ? default_kit_path() : kit_path),
                      load_poses(poses_path.empty() ? default_poses_path() : poses_path));
}

namespace {

// The torso leans towards the side being played: per time stamp of hand strokes, the mean X of
// the strike points played within kLeanWindow_s (nearer ones count more), with hysteresis.
constexpr double kLeanWindow_s = 0.3, kLeanMove_s = 0.35;
constexpr float kLeanEnter_m = 0.3f, kLeanLeave_m = 0.25f;
constexpr double kLeanChangeGap_s = 0.15;
constexpr double kUprightNear_s = 0.6;

}  // namespace

struct LeanPlanner {
  // `upright_at`: times where the motion was found to touch; the torso stays upright near them.
  static void run(Animation& a, const std::vector<AnimEvent>& events, const std::vector<int8_t>& limbs,
                  std::array<std::vector<Stroke>, kLimbCount>& strokes, const std::vector<double>& upright_at) {
    const PoseSet& ps = a.poses_;
    a.torso_.clear();
    if (ps.data.lean_twist == 0.0f && ps.data.lean_bend == 0.0f) return;
    std::vector<size_t> hand;
    for (size_t i = 0; i < events.size(); ++i)
      if (limbs[i] == 0 || limbs[i] == 1) hand.push_back(i);
    // Groups of hand strokes (a chord, a flam) and the lean each wants.
    struct Group {
      size_t first, end;
      double t0, t1;
      int want;
      bool forced;  // upright: near a touch, or a leaning arm cannot reach
      int lean;
    };
    std::vector<Group> groups;
    int state = kUpright;
    size_t lo = 0, hi = 0;
    for (size_t g = 0; g < hand.size();) {
      const double t = events[hand[g]].time_s;
      size_t g_end = g + 1;
      while (g_end < hand.size() && events[hand[g_end]].time_s - t < 0.02) ++g_end;
      while (lo < hand.size() && events[hand[lo]].time_s < t - kLeanWindow_s) ++lo;
      while (hi < hand.size() && events[hand[hi]].time_s <= t + kLeanWindow_s) ++hi;
      double sx = 0.0, sw = 0.0;
      for (size_t j = lo; j < hi; ++j) {
        const double w = 1.0 - std::abs(events[hand[j]].time_s - t) / (kLeanWindow_s * 1.01);
        sx += w * a.kit_.event(events[hand[j]].event).hit_world.x;
        sw += w;
      }
      const float x = static_cast<float>(sx / sw);
      if (x > kLeanEnter_m) state = 2;
      else if (x < -kLeanEnter_m) state = 0;
      else if ((state == 2 && x < kLeanLeave_m) || (state == 0 && x > -kLeanLeave_m)) state = kUpright;
      bool forced = false;
      for (double u : upright_at) forced |= std::abs(u - t) < kUprightNear_s;
      for (size_t j = g; j < g_end; ++j)
        forced |= !ps.lean[state].valid[static_cast<size_t>(limbs[hand[j]])][static_cast<size_t>(events[hand[j]].event)];
      groups.push_back({g, g_end, t, events[hand[g_end - 1]].time_s, forced ? kUpright : state, forced, kUpright});
      g = g_end;
    }
    // The torso changes its lean only in a gap of kLeanChangeGap_s between strokes; going upright
    // where it must, it straightens from the last such gap before.
    for (size_t g = 0; g < groups.size(); ++g) {
      Group& G = groups[g];
      if (g == 0 || G.want == groups[g - 1].lean || G.t0 - groups[g - 1].t1 >= kLeanChangeGap_s) {
        G.lean = G.want;
      } else if (G.forced) {
        G.lean = kUpright;
        for (size_t j = g; j-- > 0 && groups[j].lean != kUpright;) {
          groups[j].lean = kUpright;
          if (j == 0 || groups[j].t0 - groups[j - 1].t1 >= kLeanChangeGap_s) break;
        }
      } else {
        G.lean = groups[g - 1].lean;
      }
    }
    // Keys: exact at every contact; a change of lean takes at most kLeanMove_s; a long pause rests upright.
    std::vector<int> lean(events.size(), kUpright);
    for (const Group& G : groups) {
      const float v = static_cast<float>(G.lean);
      for (size_t j = G.first; j < G.end; ++j) lean[hand[j]] = G.lean;
      if (!a.torso_.empty()) {
        const Animation::TorsoKey last = a.torso_.back();
        const double gap = G.t0 - last.time_s;
        if (gap > ps.data.timing.idle_home_s) {
          a.torso_.push_back({last.time_s + kLeanMove_s, static_cast<float>(kUpright)});
          a.torso_.push_back({G.t0 - kLeanMove_s, static_cast<float>(kUpright)});
        } else if (last.lean != v && gap > kLeanMove_s) {
          a.torso_.push_back({G.t0 - kLeanMove_s, last.lean});
        }
      } else {
        a.torso_.push_back({G.t0 - kLeanMove_s, static_cast<float>(kUpright)});
      }
      a.torso_.push_back({G.t0, v});
      if (G.t1 > G.t0 + 1e-9) a.torso_.push_back({G.t1, v});  // a flam
    }
    if (!a.torso_.empty()) a.torso_.push_back({a.torso_.back().time_s + kLeanMove_s, static_cast<float>(kUpright)});
    // Runs of one lean need only their ends.
    std::vector<Animation::TorsoKey> keys;
    for (size_t i = 0; i < a.torso_.size(); ++i) {
      const bool inner = i > 0 && i + 1 < a.torso_.size() && a.torso_[i - 1].lean == a.torso_[i].lean &&
                         a.torso_[i + 1].lean == a.torso_[i].lean;
      if (!inner) keys.push_back(a.torso_[i]);
    }
    a.torso_ = std::move(keys);
    for (int l = 0; l < 2; ++l) {
      size_t j = 0;
      for (size_t i = 0; i < events.size(); ++i)
        if (limbs[i] == l && events[i].event != DrumEvent::HiHatPedal) strokes[static_cast<size_t>(l)][j++].lean = lean[i];
    }
  }
};

namespace {

void choose_leans(Animation& a, const std::vector<AnimEvent>& events, const std::vector<int8_t>& limbs,
                  std::array<std::vector<Stroke>, kLimbCount>& strokes, const std::vector<double>& upright_at) {
  LeanPlanner::run(a, events, limbs, strokes, upright_at);
}

void mark_rolls(const Kit& kit, std::vector<Stroke>& left, std::vector<Stroke>& right) {
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Stroke>& mine = pass ? right : left;
    const std::vector<Stroke>& other = pass ? left : right;
    size_t j = 0;
    for (Stroke& s : mine) {
      while (j < other.size() && other[j].t < s.t - kRollWindow_s) ++j;
      for (size_t k = j; k < other.size() && other[k].t <= s.t + kRollWindow_s; ++k)
        if (kit.event(other[k].event).piece == kit.event(s.event).piece) s.roll = true;
    }
  }
}

// The two arms' capsules at time t, by a short forward chain (the torso does not move).
struct ArmChecker {
  const Animation& a;
  glm::mat4 root;
  explicit ArmChecker(const Animation& anim) : a(anim) {
    std::array<glm::mat4, kNodeCount> w;
    a.poses().skeleton.forward(a.poses().base, w);
    root = w[idx(Node::humanoid_root)];
  }
  float gap(double t) const {
    const Skeleton& sk = a.poses().skeleton;
    std::array<glm::mat4, kNodeCount> w;
    const glm::mat4 vl5 = root * glm::translate(glm::mat4(1.0f), sk.offset[idx(Node::vl5)]) * joint_rotation(a.torso_angles(t));
    for (int arm = 0; arm < 2; ++arm) {
      const LimbPose p = a.limb_pose(static_cast<Limb>(arm), t);
      const auto j = limb_joints(static_cast<Limb>(arm));
      const glm::mat4 I(1.0f);
      w[idx(j[0])] = vl5 * glm::translate(I, sk.offset[idx(j[0])]) * joint_rotation({p.q[0], p.q[1], p.q[2]});
      w[idx(j[1])] = w[idx(j[0])] * glm::translate(I, sk.offset[idx(j[1])]) * joint_rotation({p.q[3], p.q[4], 0.0f});
      w[idx(j[2])] = w[idx(j[1])] * glm::translate(I, sk.offset[idx(j[2])]) * joint_rotation({p.q[5], 0.0f, p.q[6]});
      const Node stick = arm ? Node::r_stick : Node::l_stick, tip = arm ? Node::r_stick_tip : Node::l_stick_tip;
      w[idx(stick)] = w[idx(j[2])] * glm::translate(I, sk.offset[idx(stick)]);
      w[idx(tip)] = w[idx(stick)] * glm::translate(I, sk.offset[idx(tip)]);
    }
    const Clearance c = clearance(w, sk.dims);
    return std::min(c.arm_arm_m, c.stick_stick_m);
  }
};

// Times where the arms or sticks touch, within [t0, t1]. Steps are as long as the current gap
// allows at kMaxClosing (no faster limb parts closing in), so no touch is stepped over.
void find_collisions(const ArmChecker& chk, double t0, double t1, std::vector<std::pair<double, float>>& out) {
  constexpr double kMaxClosing_m_s = 20.0, kMinStep_s = 1.0 / 2000.0, kMaxStep_s = 1.0 / 30.0;
  constexpr float kTouch = 0.003f;  // a little clearance, so sampling between our steps finds none either
  double last = -1e9;
  for (double t = std::max(0.0, t0); t <= t1;) {
    const float g = chk.gap(t);
    if (g < kTouch && t - last > 0.1) {
      // The closest moment nearby, finely: what the report states must be the true overlap.
      float worst = g;
      double at = t;
      for (double u = t - 0.01; u <= t + 0.01; u += 1.0 / 8000.0) {
        const float gu = chk.gap(u);
        if (gu < worst) worst = gu, at = u;
      }
      out.push_back({at, worst});
      last = t;
    }
    t += std::clamp(static_cast<double>(g) / kMaxClosing_m_s, kMinStep_s, kMaxStep_s);
  }
}

}  // namespace

Animation Animation::plan(const Drummer& d, const std::vector<NoteEvent>& notes) { return plan(d, notes, {}); }

Animation Animation::plan(const Drummer& d, const std::vector<NoteEvent>& notes,
                          const std::vector<std::array<float, 2>>& arm_cost) {
  Animation a;
  a.kit_ = d.kit;
  a.poses_ = d.poses;
  const Kit& kit = d.kit;
  const PoseSet& poses = d.poses;
  PlanReport events_report;
  const std::vector<AnimEvent> events = make_events(kit, notes, events_report);
  const float min_lift = poses.data.timing.min_lift;
  const Limb hihat_leg = kit.event(DrumEvent::HiHatPedal).limbs[2] ? Limb::LeftLeg : Limb::RightLeg;
  std::vector<std::array<float, 2>> penalty(events.size(), {0.0f, 0.0f});
  const bool pinned = arm_cost.size() == events.size() && !events.empty();
  if (pinned) penalty = arm_cost;
  std::vector<int8_t> previous;
  std::vector<double> upright_at;  // where the motion touched: no torso lean there
  size_t upright_seen = 0;         // ... of which the re-check windows include these
  std::vector<std::pair<double, double>> windows{{0.0, 1e12}};
  constexpr int kMaxRepairs = 5;
  constexpr float kPenalty = 40.0f;
  for (int round = 0;; ++round) {
    PlanReport report = events_report;
    const std::vector<int8_t> limbs = assign_limbs(kit, poses, d.hands, events, report, d.weights, round || pinned ? &penalty : nullptr);
    a.hits_.clear();
    a.hits_.reserve(events.size());
    for (auto& h : a.piece_hits_) h.clear();
    std::array<std::vector<Stroke>, kLimbCount> strokes;
    for (size_t i = 0; i < events.size(); ++i) {
      const AnimEvent& ev = events[i];
      a.hits_.push_back({ev.time_s, ev.event, limbs[i], ev.velocity});
      if (limbs[i] == kNoLimb) continue;
      a.piece_hits_[static_cast<size_t>(kit.event(ev.event).piece)].push_back({ev.time_s, ev.velocity});
      if (ev.event == DrumEvent::HiHatPedal) continue;
      strokes[static_cast<size_t>(limbs[i])].push_back({ev.time_s, ev.event, min_lift + (1.0f - min_lift) * ev.velocity});
    }
    choose_leans(a, events, limbs, strokes, upright_at);
    mark_rolls(kit, strokes[0], strokes[1]);
    a.duration_s_ = 0.0;
    for (int l = 0; l < kLimbCount; ++l) {
      const Limb limb = static_cast<Limb>(l);
      a.tracks_[l] = limb == hihat_leg ? MotionBuilder::hihat_track(a, limb, events, a.hits_)
                                       : MotionBuilder::stroke_track(a, limb, strokes[l], poses.rest[l]);
      a.duration_s_ = std::max(a.duration_s_, a.tracks_[l].back().time_s);
    }
    // Check where the assignment changed (everywhere, the first time).
    if (round > 0) {
      std::vector<std::pair<double, double>> changed;
      for (size_t i = 0; i < limbs.size(); ++i)
        if (limbs[i] != previous[i]) changed.push_back({events[i].time_s - 3.0, events[i].time_s + 3.0});
      for (size_t i = upright_seen; i < upright_at.size(); ++i) changed.push_back({upright_at[i] - 3.0, upright_at[i] + 3.0});
      upright_seen = upright_at.size();
      std::sort(changed.begin(), changed.end());
      windows.clear();
      for (const auto& w : changed) {
        if (!windows.empty() && w.first <= windows.back().second) windows.back().second = std::max(windows.back().second, w.second);
        else windows.push_back(w);
      }
    }
    std::vector<std::pair<double, float>> hits;
    const ArmChecker chk(a);
    for (const auto& [t0, t1] : windows) find_collisions(chk, t0, std::min(t1, a.duration_s_), hits);
    // A changed arm may also move differently far from the change (long idle travels): before
    // accepting a re-planned song, sweep all of it.
    // (Only the torso's leans near the touches changed: their effect is local, the windows hold it.)
    if (hits.empty() && round > 0 && limbs != previous) find_collisions(chk, 0.0, a.duration_s_, hits);
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end(), [](auto& x, auto& y) { return y.first - x.first < 0.1; }), hits.end());
    report.repairs = round;
    if (hits.empty() || round == kMaxRepairs) {
      for (const auto& [t, g] : hits) {
        if (g >= 0.0f) continue;  // closer than the margin the repair aims for, but clear
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.1f mm overlap", -g * 1000.0f);
        report.collisions.push_back({t, DrumEvent::Snare, buf});
      }
      a.report_ = report;
      break;
    }
    // Where the torso leans, first try it upright there. Else steer the search: the strokes each
    // arm comes from and goes to around a collision cost more.
    for (const auto& [t, g] : hits) {
      if (std::abs(a.torso_angles(t).y - poses.lean_vl5[kUpright].y) > 1e-6f) {
        upright_at.push_back(t);
        continue;
      }
      for (int arm = 0; arm < 2; ++arm) {
        int prev = -1, next = -1;
        for (size_t i = 0; i < events.size(); ++i) {
          if (limbs[i] != arm) continue;
          if (events[i].time_s <= t) prev = static_cast<int>(i);
          else if (next < 0) next = static_cast<int>(i);
          if (events[i].time_s > t + 1.0) break;
        }
        for (int i : {prev, next})
          if (i >= 0) penalty[static_cast<size_t>(i)][static_cast<size_t>(arm)] += kPenalty * static_cast<float>(round + 1);
      }
    }
    previous = limbs;
  }
  return a;
}

}  // namespace vdrum::anim
