// The live planner, fed notes with arrival times on a simulated clock: contact times, limbs,
// strokes that reach the strike point, pinned limbs that never change, continuous motion,
// no crossing, 30 notes a second per limb all played, and an outcome for every note.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "vdrum/animation/collision.hpp"
#include "vdrum/live/live_planner.hpp"

using namespace vdrum;
using vdrum::live::LiveNote;
using vdrum::live::NoteOutcome;
using vdrum::live::Reason;

namespace {

const anim::Drummer& drummer() {
  static const anim::Drummer d = anim::load_drummer();
  return d;
}

LiveNote note_at(double arrival, uint8_t n, uint8_t vel = 100) {
  LiveNote x;
  x.arrival_s = arrival;
  x.due_s = arrival;
  x.note = n;
  x.velocity = vel;
  return x;
}

struct SimResult {
  std::vector<NoteOutcome> outcomes;
  float worst_tip_miss_m = 0.0f;    // stick or beater tip to its strike point, at contact
  float worst_step_rad = 0.0f;      // largest change of any limb angle between 0.5 ms samples
  double worst_step_at_s = 0.0;
  int worst_step_limb = -1;
  float worst_clearance_m = 1e9f;   // smallest arm-arm or stick-stick gap
  int pin_changes = 0;              // a played note found with another limb in a later plan
  int contacts_checked = 0;
};

constexpr double kT0 = 1000.0;  // steady-clock seconds, as a running machine has

// Ticks every 2 ms like the session; samples the current picture every 0.5 ms, and at each contact.
SimResult simulate(std::vector<LiveNote> notes, const live::LiveConfig& cfg, double end_s) {
  std::stable_sort(notes.begin(), notes.end(), [](auto& a, auto& b) { return a.arrival_s < b.arrival_s; });
  for (size_t i = 0; i < notes.size(); ++i) notes[i].id = i + 1;
  live::LivePlanner p(drummer(), cfg);
  SimResult r;
  size_t next = 0;
  anim::Frame f;
  std::array<anim::LimbPose, anim::kLimbCount> last{};
  bool have_last = false;
  std::vector<NoteOutcome> played;  // pinned so far, to check against later plans
  const double tick = 0.002, step = 0.0005;
  for (double now = kT0; now < kT0 + end_s; now += tick) {
    while (next < notes.size() && notes[next].arrival_s <= now) p.add(notes[next++], now);
    p.update(now);
    std::vector<NoteOutcome> fresh;
    p.take_outcomes(fresh);
    for (const NoteOutcome& o : fresh) {
      r.outcomes.push_back(o);
      if (o.reason == Reason::None) played.push_back(o);
    }
    const auto pic = p.picture();
    // Every played note still in the plan keeps its limb.
    for (const NoteOutcome& o : played) {
      const double t = o.contact_s - pic->shift_s();
      for (const anim::PlannedHit& h : pic->animation().hits())
        if (std::abs(h.time_s - t) < 1e-6 && h.event == o.event && h.limb != o.limb) ++r.pin_changes;
    }
    for (double t = now; t < now + tick - 1e-9; t += step) {
      pic->sample(t, f);
      for (int l = 0; l < anim::kLimbCount; ++l) {
        const anim::LimbPose q = pic->limb_pose(static_cast<anim::Limb>(l), t);
        if (have_last)
          for (int i = 0; i < anim::kLimbDof; ++i)
            if (std::abs(q.q[i] - last[l].q[i]) > r.worst_step_rad) {
              r.worst_step_rad = std::abs(q.q[i] - last[l].q[i]);
              r.worst_step_at_s = t - kT0;
              r.worst_step_limb = l;
            }
        last[l] = q;
      }
      have_last = true;
      const anim::Clearance c = anim::clearance(f.nodes, drummer().poses.skeleton.dims);
      r.worst_clearance_m = std::min({r.worst_clearance_m, c.arm_arm_m, c.stick_stick_m});
    }
    for (const NoteOutcome& o : played) {
      if (o.contact_s < now || o.contact_s >= now + tick) continue;
      pic->sample(o.contact_s, f);
      const auto limb = static_cast<anim::Limb>(o.limb);
      float miss = 0.0f;
      if (anim::is_arm(limb)) miss = glm::length(f.stick_tip[o.limb] - pic->animation().strike_point(limb, o.event));
      else if (o.event == DrumEvent::Bass) miss = glm::length(f.kick_beater_tip - drummer().kit.event(DrumEvent::Bass).hit_world);
      else continue;
      r.worst_tip_miss_m = std::max(r.worst_tip_miss_m, miss);
      ++r.contacts_checked;
    }
  }
  p.finish();
  p.take_outcomes(r.outcomes);
  return r;
}

// Four bars of rock at 120 bpm: kick on 1 and 3, snare on 2 and 4, closed hi-hat eighths; a tom fill.
std::vector<LiveNote> groove(double start, bool fill = true) {
  std::vector<LiveNote> n;
  for (int bar = 0; bar < 4; ++bar)
    for (int e = 0; e < 8; ++e) {
      const double t = start + bar * 2.0 + e * 0.25;
      n.push_back(note_at(t, 42, 80));
      if (e == 0 || e == 4) n.push_back(note_at(t, 36, 110));
      if (e == 2 || e == 6) n.push_back(note_at(t, 38, 110));
      if (fill && bar == 3 && e >= 6) {
        n.push_back(note_at(t + 0.0625, 48, 100));
        n.push_back(note_at(t + 0.125, 45, 100));
        n.push_back(note_at(t + 0.1875, 43, 100));
      }
    }
  return n;
}

size_t count(const std::vector<NoteOutcome>& o, Reason r) {
  return size_t(std::count_if(o.begin(), o.end(), [r](const NoteOutcome& x) { return x.reason == r; }));
}

}  // namespace

TEST_CASE("lookahead 40 ms: every note played at arrival + 40 ms, sticks on the strike point", "[live][planner]") {
  live::LiveConfig cfg;
  cfg.lookahead_s = 0.040;
  const auto notes = groove(kT0 + 0.5);
  const SimResult r = simulate(notes, cfg, 9.5);
  REQUIRE(r.outcomes.size() == notes.size());
  CHECK(count(r.outcomes, Reason::None) == notes.size());
  for (const NoteOutcome& o : r.outcomes) CHECK(o.contact_s == Approx(o.in.arrival_s + 0.040).margin(1e-9));
  CHECK(r.contacts_checked == int(notes.size()) - 0);  // hands and kick (no hi-hat pedal notes here)
  CHECK(r.worst_tip_miss_m < 0.01f);
  CHECK(r.pin_changes == 0);
  CHECK(r.worst_clearance_m > 0.0f);
  // Hi-hat by the right hand, snare by the left, kick by the right leg: the offline rules.
  std::map<std::pair<DrumEvent, int>, int> by;
  for (const NoteOutcome& o : r.outcomes) ++by[{o.event, o.limb}];
  CHECK(by[{DrumEvent::HiHatClosed, int(anim::Limb::RightArm)}] >= 30);  // the fill may borrow one
  CHECK(by[{DrumEvent::Snare, int(anim::Limb::LeftArm)}] == 8);
  CHECK(by[{DrumEvent::Bass, int(anim::Limb::RightLeg)}] == 8);
}

// The largest change of any limb angle between 0.5 ms samples of the offline plan of the same
// notes, with the same wind-up: how fast the strokes themselves move.
float offline_worst_step(const std::vector<LiveNote>& notes, double windup_s, double lookahead_s) {
  anim::Drummer d = drummer();
  d.poses.data.timing.before_s = windup_s;
  std::vector<NoteEvent> n;
  for (const LiveNote& x : notes) {
    NoteEvent e;
    e.time_s = x.due_s + lookahead_s - kT0;
    e.note = x.note;
    e.velocity = x.velocity;
    n.push_back(e);
  }
  const anim::Animation a = anim::Animation::plan(d, n);
  float worst = 0.0f;
  std::array<anim::LimbPose, anim::kLimbCount> last{};
  for (double t = 0.0; t < a.duration_s(); t += 0.0005)
    for (int l = 0; l < anim::kLimbCount; ++l) {
      const anim::LimbPose q = a.limb_pose(static_cast<anim::Limb>(l), t);
      if (t > 0.0)
        for (int i = 0; i < anim::kLimbDof; ++i) worst = std::max(worst, std::abs(q.q[i] - last[l].q[i]));
      last[l] = q;
    }
  return worst;
}

TEST_CASE("the live motion is continuous: no faster than the offline plan's strokes", "[live][planner]") {
  live::LiveConfig cfg;
  cfg.lookahead_s = 0.040;
  for (bool fill : {false, true}) {
    const auto notes = groove(kT0 + 0.5, fill);
    const SimResult r = simulate(notes, cfg, 9.5);
    const float offline = offline_worst_step(notes, 0.040, 0.040);
    // A re-plan that jumped to another pose would move a joint by tenths of a radian at once.
    INFO("fill " << fill << ": worst step " << r.worst_step_rad << " rad at " << r.worst_step_at_s << " s, limb "
                 << r.worst_step_limb << "; offline " << offline);
    CHECK(r.worst_step_rad <= 2.0f * offline);
    if (!fill) CHECK(r.worst_step_rad < 0.05f);
  }
}

TEST_CASE("lookahead 0: strokes hit at once", "[live][planner]") {
  live::LiveConfig cfg;
  cfg.lookahead_s = 0.0;
  const auto notes = groove(kT0 + 0.5);
  const SimResult r = simulate(notes, cfg, 9.5);
  REQUIRE(count(r.outcomes, Reason::None) == notes.size());
  for (const NoteOutcome& o : r.outcomes) {
    CHECK(o.contact_s >= o.in.arrival_s);
    CHECK(o.contact_s - o.in.arrival_s < 0.0021);  // the next planning tick
  }
  CHECK(r.worst_tip_miss_m < 0.01f);
  CHECK(r.pin_changes == 0);
}

TEST_CASE("30 notes a second per limb are all played", "[live][planner]") {
  for (double lookahead : {0.0, 0.040}) {
    live::LiveConfig cfg;
    cfg.lookahead_s = lookahead;
    std::vector<LiveNote> notes;
    const double gap = 1.0 / 30.0;
    for (int i = 0; i < 60; ++i) {  // two seconds: ride and snare interleaved, kick and hi-hat pedal
      const double t = kT0 + 0.3 + i * gap;
      notes.push_back(note_at(t, 51, 90));
      notes.push_back(note_at(t + gap / 2, 38, 90));
      notes.push_back(note_at(t, 36, 100));
      notes.push_back(note_at(t + gap / 2, 44, 90));
    }
    const SimResult r = simulate(notes, cfg, 3.0);
    INFO("lookahead " << lookahead);
    REQUIRE(r.outcomes.size() == notes.size());
    CHECK(count(r.outcomes, Reason::None) == notes.size());
    std::array<int, anim::kLimbCount> per_limb{};
    for (const NoteOutcome& o : r.outcomes)
      if (o.reason == Reason::None) ++per_limb[size_t(o.limb)];
    for (int l = 0; l < anim::kLimbCount; ++l) CHECK(per_limb[l] == 60);
    CHECK(r.worst_tip_miss_m < 0.01f);
    CHECK(r.pin_changes == 0);
  }
}

TEST_CASE("timetagged notes scheduled ahead, arriving out of order, sound at their timetag + lookahead", "[live][planner]") {
  live::LiveConfig cfg;
  cfg.lookahead_s = 0.040;
  std::vector<LiveNote> notes = groove(kT0 + 1.0);
  for (size_t i = 0; i < notes.size(); ++i) {
    notes[i].timetagged = true;
    // Sent 300 ms ahead with up to 40 ms of jitter, so some arrive after later ones.
    notes[i].arrival_s = notes[i].due_s - 0.3 + 0.04 * double((i * 7919) % 13) / 13.0;
  }
  const SimResult r = simulate(notes, cfg, 10.0);
  REQUIRE(count(r.outcomes, Reason::None) == notes.size());
  for (const NoteOutcome& o : r.outcomes) CHECK(o.contact_s == Approx(o.in.due_s + 0.040).margin(1e-9));
  CHECK(r.worst_tip_miss_m < 0.01f);
  CHECK(r.pin_changes == 0);
  CHECK(r.worst_clearance_m > 0.0f);
}

TEST_CASE("every note gets exactly one outcome, with the reason when it is not played", "[live][planner]") {
  live::LiveConfig cfg;
  cfg.lookahead_s = 0.040;
  cfg.max_ahead_s = 5.0;
  const double t = kT0 + 0.5;
  std::vector<LiveNote> n;
  n.push_back(note_at(t, 38));                 // played
  n.push_back(note_at(t + 0.002, 38));         // duplicate of the first (same event within 5 ms)
  LiveNote off = note_at(t + 0.1, 38, 0);      // velocity 0: note-off
  off.note_off = true;
  n.push_back(off);
  LiveNote other = note_at(t + 0.2, 38);
  other.channel = 0;                           // channel 1: not drums
  n.push_back(other);
  n.push_back(note_at(t + 0.3, 20));           // no GM percussion sound
  for (uint8_t k : {49, 51, 42, 48}) n.push_back(note_at(t + 0.5, k));  // 4 cymbals at once: 2 played, 1 dropped, 1 too dense
  LiveNote far = note_at(t + 0.6, 38);
  far.timetagged = true;
  far.due_s = t + 60.0;                        // too far ahead
  n.push_back(far);
  LiveNote pending = note_at(t + 0.7, 38);
  pending.timetagged = true;
  pending.due_s = t + 3.0;                     // still waiting when the simulation stops
  n.push_back(pending);
  const SimResult r = simulate(n, cfg, 1.5);
  REQUIRE(r.outcomes.size() == n.size());
  std::map<uint64_t, int> seen;
  for (const NoteOutcome& o : r.outcomes) ++seen[o.in.id];
  CHECK(seen.size() == n.size());
  CHECK(count(r.outcomes, Reason::None) == 3);
  CHECK(count(r.outcomes, Reason::Duplicate) == 1);
  CHECK(count(r.outcomes, Reason::NoteOff) == 1);
  CHECK(count(r.outcomes, Reason::NotDrumChannel) == 1);
  CHECK(count(r.outcomes, Reason::Unplayable) == 1);
  CHECK(count(r.outcomes, Reason::ChordDropped) == 1);
  CHECK(count(r.outcomes, Reason::TooDense) == 1);
  CHECK(count(r.outcomes, Reason::TooFarAhead) == 1);
  CHECK(count(r.outcomes, Reason::Exit) == 1);
}

TEST_CASE("a flood of notes keeps the planning window bounded", "[live][planner]") {
  live::LiveConfig cfg;
  cfg.lookahead_s = 0.040;
  live::LivePlanner p(drummer(), cfg);
  size_t biggest = 0;
  uint64_t id = 0;
  std::vector<NoteOutcome> out;
  for (int tick = 0; tick < 500; ++tick) {  // one second at 10,000 notes a second
    const double now = kT0 + tick * 0.002;
    for (int k = 0; k < 20; ++k) {
      LiveNote x = note_at(now, uint8_t(35 + (tick * 20 + k) % 47));
      x.id = ++id;
      p.add(x, now);
    }
    p.update(now);
    biggest = std::max(biggest, p.window_size());
    p.take_outcomes(out);
  }
  p.finish();
  p.take_outcomes(out);
  CHECK(out.size() == id);
  CHECK(biggest <= cfg.max_window);
  CHECK(count(out, Reason::TooDense) > 5000);
}
