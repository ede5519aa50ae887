// Planning rules on small, exact inputs: doubles, the chord rule, alternation, preferences,
// impossible passages, the hi-hat, mirroring, and an allocation-free sampler.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "anim_test_util.hpp"
#include "vdrum/animation/collision.hpp"

using namespace vdrum;
using namespace vdrum::anim;
using test::note;

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

float tip_distance(const Animation& a, const PlannedHit& h) {
  Frame f;
  a.sample(h.time_s, f);
  return glm::length(f.stick_tip[static_cast<size_t>(h.limb)] - a.strike_point(static_cast<Limb>(h.limb), h.event));
}

}  // namespace

TEST_CASE("double events are merged, other channels and unplayable notes counted") {
  std::vector<NoteEvent> n{note(1.0, DrumEvent::Snare, 90), note(1.002, DrumEvent::Snare, 110), note(2.0, DrumEvent::Snare)};
  NoteEvent piano = note(1.5, DrumEvent::Snare);
  piano.channel = 0;
  NoteEvent whistle = note(1.7, DrumEvent::Snare);
  whistle.note = 71;  // Short Whistle: no piece plays it
  n.push_back(piano);
  n.push_back(whistle);
  const Animation a = Animation::plan(test::drummer(), n);
  REQUIRE(a.hits().size() == 2);
  CHECK(a.hits()[0].velocity == Approx(110 / 127.0));
  CHECK(a.report().duplicates_removed == 1);
  CHECK(a.report().notes_other_channels == 1);
  CHECK(a.report().notes_unplayable == 1);
  CHECK(a.report().lines().size() == 3);
}

TEST_CASE("three hand events at once: two are played, the third is reported") {
  std::vector<NoteEvent> n{note(1.0, DrumEvent::HiHatClosed), note(1.0, DrumEvent::Snare), note(1.0, DrumEvent::Crash),
                           note(1.0, DrumEvent::Bass)};
  const Animation a = Animation::plan(test::drummer(), n);
  int hands = 0;
  for (const PlannedHit& h : a.hits()) {
    INFO(drum_event_name(h.event));
    if (h.event == DrumEvent::HiHatClosed) {
      CHECK(h.limb == kNoLimb);
      continue;
    }
    if (h.event == DrumEvent::Bass) {
      CHECK(h.limb == static_cast<int8_t>(Limb::RightLeg));
      continue;
    }
    ++hands;
    REQUIRE(is_arm(static_cast<Limb>(h.limb)));
    CHECK(tip_distance(a, h) < 0.01f);
  }
  CHECK(hands == 2);
  // The two hands took different events.
  CHECK(a.hits()[1].limb != a.hits()[2].limb);
  REQUIRE(a.report().chord_dropped.size() == 1);
  CHECK(a.report().chord_dropped[0].event == DrumEvent::HiHatClosed);
  CHECK(a.report().chord_dropped[0].time_s == Approx(1.0));
}

TEST_CASE("two events on one drum at once are one stroke, reported") {
  const Animation a = Animation::plan(test::drummer(), {note(1.0, DrumEvent::Snare), note(1.0, DrumEvent::SnareRimShot)});
  int played = 0;
  for (const PlannedHit& h : a.hits()) played += h.limb != kNoLimb;
  CHECK(played == 1);
  CHECK(a.report().chord_dropped.size() == 1);
}

TEST_CASE("slow notes go to the preferred hand, fast runs between drums alternate") {
  std::vector<NoteEvent> slow;
  for (int i = 0; i < 8; ++i) slow.push_back(note(1.0 + i * 1.0, DrumEvent::Snare));
  const Animation s = Animation::plan(test::drummer(), slow);
  for (const PlannedHit& h : s.hits()) CHECK(h.limb == static_cast<int8_t>(Limb::LeftArm));
  // Snare and high tom in turn every 70 ms: the hands take turns, every stroke lands, no one is
  // asked to move faster than a human.
  std::vector<NoteEvent> run;
  for (int i = 0; i < 24; ++i) run.push_back(note(1.0 + i * 0.07, i % 2 ? DrumEvent::TomHigh : DrumEvent::Snare));
  const Animation r = Animation::plan(test::drummer(), run);
  // (The right hand starts at the hi-hat, crossed over the left: it joins from the third stroke.)
  for (size_t i = 2; i < r.hits().size(); ++i) {
    INFO(i);
    CHECK(r.hits()[i].limb != r.hits()[i - 1].limb);
  }
  for (const PlannedHit& h : r.hits()) CHECK(tip_distance(r, h) < 0.01f);
  CHECK(r.report().too_fast.empty());
}

namespace {

// The minimum gap between the two sticks, and between the two arms, sampled at 1 kHz.
float min_clearance(const Animation& a, double t0, double t1) {
  Frame f;
  float gap = 1.0f;
  for (double t = t0; t <= t1; t += 0.001) {
    a.sample(t, f);
    const Clearance c = clearance(f.nodes, a.poses().skeleton.dims);
    gap = std::min({gap, c.stick_stick_m, c.arm_arm_m});
  }
  return gap;
}

std::string hands(const Animation& a) {
  std::string s;
  for (const PlannedHit& h : a.hits()) s += h.limb == 0 ? 'L' : h.limb == 1 ? 'R' : '-';
  return s;
}

}  // namespace

TEST_CASE("fast single-drum rolls alternate hands, strictly") {
  // 32nd notes at 120 BPM (62.5 ms, 16 a second: faster than one hand's single strokes) and a
  // 40 ms buzz on the snare and the toms: R L R L ..., every stroke on its strike point, the
  // sticks never touch (both hands rise along their roll UP poses, apart).
  // (The floor tom roll starts after one floor tom note: from rest, the right hand comes back
  // across from the crossed hi-hat while the left sets off from the snare, and the two moves,
  // planned one after the other, can meet on the way; see the README's known limits.)
  for (double ioi : {0.0625, 0.04})
    for (DrumEvent e : {DrumEvent::Snare, DrumEvent::TomHigh, DrumEvent::TomMid, DrumEvent::TomFloor}) {
      std::vector<NoteEvent> roll;
      const bool lead_in = e == DrumEvent::TomFloor;
      if (lead_in) roll.push_back(note(0.5, e));
      for (int i = 0; i < 32; ++i) roll.push_back(note(1.0 + i * ioi, e, static_cast<uint8_t>(70 + (i * 29) % 58)));
      const Animation a = Animation::plan(test::drummer(), roll);
      INFO(drum_event_name(e) << " every " << ioi * 1000 << " ms: " << hands(a));
      REQUIRE(a.hits().size() == roll.size());
      for (size_t i = lead_in ? 2 : 1; i < a.hits().size(); ++i) {
        INFO(i);
        CHECK(a.hits()[i].limb != a.hits()[i - 1].limb);
      }
      for (const PlannedHit& h : a.hits()) CHECK(tip_distance(a, h) < 0.01f);
      CHECK(a.report().too_fast.empty());
      CHECK(a.report().collisions.empty());
      CHECK(min_clearance(a, 0.0, a.duration_s()) > 0.0f);
    }
  // The same on the left-handed and the open-handed kits.
  for (const char* kit : {"left_handed", "open_handed"}) {
    std::vector<NoteEvent> roll;
    for (int i = 0; i < 32; ++i) roll.push_back(note(1.0 + i * 0.0625, DrumEvent::Snare));
    const Animation a = Animation::plan(test::drummer(kit), roll);
    INFO(kit << ": " << hands(a));
    for (size_t i = 1; i < a.hits().size(); ++i) CHECK(a.hits()[i].limb != a.hits()[i - 1].limb);
    CHECK(min_clearance(a, 0.0, a.duration_s()) > 0.0f);
  }
}

TEST_CASE("slow passages keep the preferred hand, a hi-hat groove stays natural") {
  // Quarter notes at 120 BPM and 16th notes at 100 BPM (150 ms) on the snare: all left hand.
  for (double ioi : {0.5, 0.15}) {
    std::vector<NoteEvent> n;
    for (int i = 0; i < 16; ++i) n.push_back(note(1.0 + i * ioi, DrumEvent::Snare));
    const Animation a = Animation::plan(test::drummer(), n);
    INFO(ioi << ": " << hands(a));
    for (const PlannedHit& h : a.hits()) CHECK(h.limb == static_cast<int8_t>(Limb::LeftArm));
  }
  // Hi-hat eighths (and sixteenths at 100 BPM), snare on 2 and 4, kick on 1 and 3: the right
  // hand plays every hi-hat note, the left every snare note.
  for (int per_beat : {2, 4}) {
    std::vector<NoteEvent> n;
    const double beat = per_beat == 2 ? 0.5 : 0.6;
    for (int b = 0; b < 32; ++b)
      for (int s = 0; s < per_beat; ++s) {
        const double t = 1.0 + b * beat + s * beat / per_beat;
        n.push_back(note(t, DrumEvent::HiHatClosed, 80));
        if (s == 0 && b % 2 == 1) n.push_back(note(t, DrumEvent::Snare, 110));
        if (s == 0 && b % 2 == 0) n.push_back(note(t, DrumEvent::Bass, 110));
      }
    const Animation a = Animation::plan(test::drummer(), n);
    INFO(per_beat << " per beat: " << hands(a));
    int hh = 0, sn = 0;
    for (const PlannedHit& h : a.hits()) {
      if (h.event == DrumEvent::HiHatClosed) hh += h.limb == static_cast<int8_t>(Limb::RightArm);
      if (h.event == DrumEvent::Snare) sn += h.limb == static_cast<int8_t>(Limb::LeftArm);
    }
    CHECK(hh == 32 * per_beat);
    CHECK(sn == 16);
  }
}

TEST_CASE("pairwise preference: hi-hat with snare is right hand hi-hat, left hand snare (crossed)") {
  // Where hi-hat and snare sound together the kit's pair rule decides; alone, the preferred hand
  // plays most of them.
  auto check = [](const Animation& a, Limb hihat_hand) {
    const auto& h = a.hits();
    int hh = 0, hh_pref = 0, pairs = 0;
    for (size_t i = 0; i < h.size(); ++i) {
      if (h[i].event != DrumEvent::HiHatClosed) continue;
      ++hh;
      hh_pref += h[i].limb == static_cast<int8_t>(hihat_hand);
      for (size_t j = 0; j < h.size(); ++j)
        if (h[j].event == DrumEvent::Snare && std::abs(h[j].time_s - h[i].time_s) < 1e-6) {
          ++pairs;
          CHECK(h[i].limb == static_cast<int8_t>(hihat_hand));
          CHECK(h[j].limb == static_cast<int8_t>(other_arm(hihat_hand)));
        }
    }
    CHECK(pairs >= 8);
    CHECK(hh_pref >= 0.9 * hh);
  };
  check(Animation::plan(test::drummer(), test::groove(8, 100)), Limb::RightArm);
  // Open-handed, from the kit file alone: the other way round, uncrossed.
  check(Animation::plan(test::drummer("open_handed"), test::groove(8, 100)), Limb::LeftArm);
}

TEST_CASE("impossible speed is played anyway and reported") {
  // Crash and floor tom, then hi-hat and ride, alternating every 40 ms: no hand can keep up.
  std::vector<NoteEvent> n;
  for (int i = 0; i < 10; ++i) {
    const double t = 1.0 + i * 0.04;
    if (i % 2 == 0) {
      n.push_back(note(t, DrumEvent::Crash));
      n.push_back(note(t, DrumEvent::TomFloor));
    } else {
      n.push_back(note(t, DrumEvent::HiHatClosed));
      n.push_back(note(t, DrumEvent::Ride));
    }
  }
  const Animation a = Animation::plan(test::drummer(), n);
  CHECK_FALSE(a.report().too_fast.empty());
  for (const PlannedHit& h : a.hits()) {
    CHECK(h.limb != kNoLimb);
    CHECK(tip_distance(a, h) < 0.01f);
  }
  bool mentioned = false;
  for (const std::string& l : a.report().lines()) mentioned |= l.find("faster than a human") != std::string::npos;
  CHECK(mentioned);
}

TEST_CASE("the hi-hat is open at open hits, closed at closed hits and pressed by the foot") {
  const Drummer& d = test::drummer();
  std::vector<NoteEvent> n{note(1.0, DrumEvent::HiHatClosed), note(1.5, DrumEvent::HiHatOpen), note(2.0, DrumEvent::HiHatClosed),
                           note(3.0, DrumEvent::HiHatPedal), note(4.0, DrumEvent::HiHatOpen), note(4.5, DrumEvent::HiHatPedal)};
  const Animation a = Animation::plan(d, n);
  Frame f;
  const size_t hh = static_cast<size_t>(KitPiece::HiHat);
  a.sample(1.0, f);
  CHECK(f.pieces[hh].open_m == Approx(0.0f).margin(1e-5));
  a.sample(1.5, f);
  CHECK(f.pieces[hh].open_m == Approx(d.kit.hihat_open_gap_m).margin(1e-5));
  a.sample(1.75, f);
  CHECK(f.pieces[hh].open_m > 0.5f * d.kit.hihat_open_gap_m);  // rings open until closed
  a.sample(2.0, f);
  CHECK(f.pieces[hh].open_m == Approx(0.0f).margin(1e-5));
  a.sample(3.0 - 0.06, f);
  CHECK(f.lift[static_cast<size_t>(Limb::LeftLeg)] > 0.2f);  // the foot comes up before the pedal stroke
  a.sample(3.0, f);
  CHECK(f.lift[static_cast<size_t>(Limb::LeftLeg)] == Approx(0.0f).margin(1e-5));
  a.sample(4.5, f);
  CHECK(f.pieces[hh].open_m == Approx(0.0f).margin(1e-5));  // the pedal closes the open hi-hat
}

TEST_CASE("strokes: three key frames by the issue's formulas, merged where they overlap") {
  const Drummer& d = test::drummer();
  const Animation a = Animation::plan(d, {note(1.0, DrumEvent::Snare, 127), note(3.0, DrumEvent::Snare, 64)});
  const auto& k = a.track(Limb::LeftArm);
  const size_t e = static_cast<size_t>(DrumEvent::Snare);
  const LimbPose& D = d.poses.down[0][e];
  const LimbPose& U = d.poses.up[0][e];
  const float el = d.kit.event(DrumEvent::Snare).elasticity;
  const StrokeTiming& tm = d.poses.data.timing;
  for (double t : {1.0, 3.0}) {
    const float vel = t == 1.0 ? 1.0f : tm.min_lift + (1.0f - tm.min_lift) * (64 / 127.0f);
    auto at = [&](double time) {
      for (const KeyFrame& f : k)
        if (std::abs(f.time_s - time) < 1e-9) return &f;
      return static_cast<const KeyFrame*>(nullptr);
    };
    const KeyFrame* before = at(t - tm.before_s);
    const KeyFrame* contact = at(t);
    const KeyFrame* after = at(t + tm.after_s);
    REQUIRE(before);
    REQUIRE(contact);
    REQUIRE(after);
    CHECK(contact->kind == KeyKind::Contact);
    for (int j = 0; j < kLimbDof; ++j) {
      const float diff = U.q[j] - D.q[j];
      CHECK(before->pose.q[j] == Approx(D.q[j] + vel * diff).margin(1e-5));
      CHECK(contact->pose.q[j] == Approx(D.q[j]).margin(1e-6));
      CHECK(after->pose.q[j] == Approx(D.q[j] + vel * el * diff).margin(1e-5));
    }
  }
  // 100 ms apart: the first stroke's `after` and the second's `before` are one key frame.
  const Animation m = Animation::plan(d, {note(1.0, DrumEvent::Snare), note(1.1, DrumEvent::Snare)});
  REQUIRE(m.hits()[0].limb == m.hits()[1].limb);
  int between = 0;
  for (const KeyFrame& f : m.track(static_cast<Limb>(m.hits()[0].limb))) between += f.time_s > 1.0 && f.time_s < 1.1;
  CHECK(between == 1);
}

TEST_CASE("the wrist lags the forearm into contact (the whip)") {
  const Drummer& d = test::drummer();
  const Animation a = Animation::plan(d, {note(1.0, DrumEvent::Snare, 127)});
  const double tb = 1.0 - d.poses.data.timing.before_s;
  const LimbPose p0 = a.limb_pose(Limb::LeftArm, tb), p1 = a.limb_pose(Limb::LeftArm, 1.0);
  const LimbPose mid = a.limb_pose(Limb::LeftArm, tb + 0.3 * d.poses.data.timing.before_s);
  auto progress = [&](int j) { return (mid.q[j] - p0.q[j]) / (p1.q[j] - p0.q[j]); };
  // DOF 3 is the elbow's flexion, 5 the wrist's.
  CHECK(progress(5) == Approx(0.0f).margin(1e-4));
  CHECK(progress(3) > 0.01f);
}

TEST_CASE("the left-handed kit plays the mirror image of the default") {
  const auto song = test::groove(16, 120);
  const Animation r = Animation::plan(test::drummer("default"), song);
  const Animation l = Animation::plan(test::drummer("left_handed"), song);
  REQUIRE(r.hits().size() == l.hits().size());
  int mirrored = 0, hand = 0;
  Frame fr, fl;
  for (size_t i = 0; i < r.hits().size(); ++i) {
    const PlannedHit &a = r.hits()[i], &b = l.hits()[i];
    if (a.limb == kNoLimb || !is_arm(static_cast<Limb>(a.limb))) continue;
    ++hand;
    if (b.limb != static_cast<int8_t>(other_arm(static_cast<Limb>(a.limb)))) continue;
    ++mirrored;
    r.sample(a.time_s, fr);
    l.sample(b.time_s, fl);
    const glm::vec3 p = fr.stick_tip[static_cast<size_t>(a.limb)], q = fl.stick_tip[static_cast<size_t>(b.limb)];
    CHECK(glm::length(glm::vec3(-p.x, p.y, p.z) - q) < 0.005f);
  }
  CHECK(hand > 100);
  CHECK(mirrored == hand);
}

TEST_CASE("sampling allocates nothing") {
  const Animation a = Animation::plan(test::drummer(), test::groove(8, 120));
  Frame f;
  a.sample(0.0, f);
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 2000; ++i) {
    a.sample(i * 0.01, f);
    sum += f.stick_tip[0].y;
  }
  CHECK(g_allocations.load() == before);
  CHECK(sum > 0.0);
}

TEST_CASE("the torso leans towards the side being played, smoothly, and every stroke still lands") {
  const Drummer& d = test::drummer();
  const float twist = d.poses.data.lean_twist;
  REQUIRE(twist > 0.0f);
  const float upright = d.poses.data.vl5.y;
  // Ride eighths with the floor tom (the right side), then crash and hi-hat (the left), then
  // the snare alone.
  std::vector<NoteEvent> n;
  for (int i = 0; i < 16; ++i) {
    n.push_back(note(1.0 + i * 0.25, DrumEvent::Ride));
    if (i % 4 == 2) n.push_back(note(1.0 + i * 0.25, DrumEvent::TomFloor));
  }
  for (int i = 0; i < 8; ++i) n.push_back(note(6.0 + i * 0.5, i % 2 ? DrumEvent::HiHatOpen : DrumEvent::Crash));
  for (int i = 0; i < 8; ++i) n.push_back(note(12.0 + i * 0.5, DrumEvent::Snare));
  std::stable_sort(n.begin(), n.end(), [](const NoteEvent& a, const NoteEvent& b) { return a.time_s < b.time_s; });
  const Animation a = Animation::plan(d, n);
  for (const PlannedHit& h : a.hits()) {
    INFO(h.time_s << " " << drum_event_name(h.event));
    const float y = a.torso_angles(h.time_s).y;
    if (h.time_s > 1.4 && h.time_s < 5.0) CHECK(y == Approx(upright - twist).margin(1e-5));  // towards -X
    if (h.time_s > 6.4 && h.time_s < 10.0) CHECK(y == Approx(upright + twist).margin(1e-5));
    if (h.time_s > 12.4) CHECK(y == Approx(upright).margin(1e-5));
    CHECK(tip_distance(a, h) < 0.01f);
  }
  CHECK(a.report().collisions.empty());
  // No jerks, here and on every song: the lean changes only in gaps of 150 ms or more.
  auto fastest = [](const Animation& x) {
    float worst = 0.0f;
    for (double t = 0.0; t < x.duration_s(); t += 1.0 / 240.0)
      worst = std::max(worst, glm::length(x.torso_angles(t + 1.0 / 240.0) - x.torso_angles(t)) * 240.0f);
    return glm::degrees(worst);
  };
  CHECK(fastest(a) < 90.0f);
  for (const std::string& path : test::openmsx_songs()) {
    INFO(path);
    CHECK(fastest(Animation::plan(d, read_smf(path).notes)) < 90.0f);
  }
  Frame f;
  a.sample(3.0, f);
  CHECK(f.angles[idx(Node::vl5)].y == Approx(a.torso_angles(3.0).y));
}
