// Every song of Debian's openttd-openmsx: every hand-played note lands within 1 cm of its strike
// point, moving towards it just before and away just after; every kick reaches the head; no frame
// where the sticks or the arms pass through each other.
#include <catch2/catch.hpp>

#include <cstdio>

#include "anim_test_util.hpp"
#include "vdrum/animation/collision.hpp"

using namespace vdrum;
using namespace vdrum::anim;

namespace {

struct Songs {
  std::vector<std::pair<std::string, Animation>> plans;
};

Songs plan_all(const std::string& kit) {
  Songs out;
  for (const std::string& path : test::openmsx_songs()) {
    const MidiSong song = read_smf(path);
    out.plans.emplace_back(path.substr(path.rfind('/') + 1), Animation::plan(test::drummer(kit), song.notes));
  }
  return out;
}

const Songs& songs() {
  static const Songs s = plan_all("default");
  return s;
}

bool have_songs() {
  if (!songs().plans.empty()) return true;
  WARN("SKIPPED: no songs in " VDRUM_OPENMSX_DIR " (install Debian's openttd-openmsx)");
  return false;
}

// The time to the same limb's previous and next contact.
double neighbour_gap(const std::vector<PlannedHit>& hits, size_t i) {
  double gap = 1.0;
  for (size_t j = i; j-- > 0 && hits[i].time_s - hits[j].time_s < 1.0;)
    if (hits[j].limb == hits[i].limb) {
      gap = std::min(gap, hits[i].time_s - hits[j].time_s);
      break;
    }
  for (size_t j = i + 1; j < hits.size() && hits[j].time_s - hits[i].time_s < 1.0; ++j)
    if (hits[j].limb == hits[i].limb) {
      gap = std::min(gap, hits[j].time_s - hits[i].time_s);
      break;
    }
  return gap;
}

}  // namespace

TEST_CASE("every hand-played note: the stick tip is on the strike point, coming in and going out") {
  if (!have_songs()) return;
  int notes = 0, songs_with_hands = 0, below_before = 0;
  float worst = 0.0f;
  Frame f;
  for (const auto& [name, a] : songs().plans) {
    INFO(name);
    int in_song = 0;
    const auto& hits = a.hits();
    for (size_t i = 0; i < hits.size(); ++i) {
      const PlannedHit& h = hits[i];
      if (h.limb == kNoLimb || !is_arm(static_cast<Limb>(h.limb))) continue;
      const size_t arm = static_cast<size_t>(h.limb);
      const glm::vec3 target = a.strike_point(static_cast<Limb>(h.limb), h.event);
      const glm::vec3 normal = a.kit().event(h.event).normal_world;
      a.sample(h.time_s, f);
      const float d = glm::length(f.stick_tip[arm] - target);
      worst = std::max(worst, d);
      INFO("t=" << h.time_s << " " << drum_event_name(h.event) << " limb " << int(h.limb));
      CHECK(d < 0.01f);
      const double dt = std::min(0.008, neighbour_gap(hits, i) / 4.0);
      a.sample(h.time_s - dt, f);
      const glm::vec3 before = f.stick_tip[arm];
      a.sample(h.time_s + dt, f);
      const glm::vec3 after = f.stick_tip[arm];
      // Moving towards the strike point just before, away just after.
      CHECK(glm::length(before - target) > d + 0.0005f);
      CHECK(glm::length(after - target) > d + 0.0005f);
      // Coming down onto the surface, not up from under it (counted: a floor below).
      below_before += glm::dot(before - target, normal) < 0.0f;
      ++notes;
      ++in_song;
    }
    songs_with_hands += in_song > 0;
  }
  std::printf("hand-played notes checked: %d in %d songs, worst tip distance %.3f mm; %d arrive from below the surface plane\n",
              notes, songs_with_hands, worst * 1000.0f, below_before);
  CHECK(below_before < notes / 200);
  CHECK(notes > 10000);
}

TEST_CASE("every kick note: the beater tip reaches the kick head") {
  if (!have_songs()) return;
  int kicks = 0;
  Frame f;
  for (const auto& [name, a] : songs().plans) {
    INFO(name);
    const glm::vec3 head = a.kit().event(DrumEvent::Bass).hit_world;
    const auto& hits = a.hits();
    for (size_t i = 0; i < hits.size(); ++i) {
      if (hits[i].event != DrumEvent::Bass) continue;
      a.sample(hits[i].time_s, f);
      INFO("t=" << hits[i].time_s);
      CHECK(glm::length(f.kick_beater_tip - head) < 0.005f);
      const double gap = neighbour_gap(hits, i);
      if (gap > 0.3) {  // with time to swing, the beater is well away in between
        a.sample(hits[i].time_s - 0.6 * a.poses().data.timing.before_s, f);
        CHECK(glm::length(f.kick_beater_tip - head) > 0.03f);
      }
      ++kicks;
    }
  }
  CHECK(kicks > 3000);
}

void check_collisions(const Songs& all) {
  Frame f;
  float worst_arm = 1.0f, worst_stick = 1.0f;
  for (const auto& [name, a] : all.plans) {
    INFO(name);
    float arm = 1.0f, stick = 1.0f;
    double at_arm = 0.0, at_stick = 0.0;
    for (double t = 0.0; t <= a.duration_s(); t += 1.0 / 240.0) {
      a.sample(t, f);
      const Clearance c = clearance(f.nodes, a.poses().skeleton.dims);
      if (c.arm_arm_m < arm) arm = c.arm_arm_m, at_arm = t;
      if (c.stick_stick_m < stick) stick = c.stick_stick_m, at_stick = t;
    }
    INFO("closest arms " << arm * 1000.0f << " mm at " << at_arm << " s, sticks " << stick * 1000.0f << " mm at " << at_stick << " s");
    CHECK(arm > 0.0f);
    CHECK(stick > 0.0f);
    CHECK(a.report().collisions.empty());
    worst_arm = std::min(worst_arm, arm);
    worst_stick = std::min(worst_stick, stick);
  }
  std::printf("closest approach over all songs: arms %.1f mm, sticks %.1f mm\n", worst_arm * 1000.0f, worst_stick * 1000.0f);
}

TEST_CASE("no frame where sticks or arms pass through each other (sampled at 240 Hz)") {
  if (!have_songs()) return;
  check_collisions(songs());
}

TEST_CASE("no frame where sticks or arms pass through each other: left-handed kit") {
  if (!have_songs()) return;
  check_collisions(plan_all("left_handed"));
}

TEST_CASE("no frame where sticks or arms pass through each other: open-handed kit") {
  if (!have_songs()) return;
  check_collisions(plan_all("open_handed"));
}
