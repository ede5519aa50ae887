// The automatic camera: beat estimation from onsets, cuts on phrases, on onsets and on crashes.
#include <catch2/catch.hpp>

#include <algorithm>

#include "vdrum/render/director.hpp"

using namespace vdrum;
using vdrum::render::CameraDirector;

namespace {

// A rock beat: 8th-note hi-hats, kick on 1 and 3, snare on 2 and 4.
std::vector<anim::PlannedHit> rock_beat(double bpm, double seconds) {
  std::vector<anim::PlannedHit> hits;
  const double beat = 60.0 / bpm;
  for (int i = 0; i * beat / 2 < seconds; ++i) {
    const double t = 0.5 + i * beat / 2;
    hits.push_back({t, DrumEvent::HiHatClosed, 1, 0.7f});
    if (i % 4 == 0) hits.push_back({t, DrumEvent::Bass, 3, 0.9f});
    if (i % 4 == 2) hits.push_back({t, DrumEvent::Snare, 0, 0.9f});
  }
  return hits;
}

std::vector<double> onsets(const std::vector<anim::PlannedHit>& hits) {
  std::vector<double> t;
  for (const auto& h : hits)
    if (t.empty() || h.time_s - t.back() > 0.01) t.push_back(h.time_s);
  return t;
}

std::vector<double> accents(const std::vector<anim::PlannedHit>& hits) {
  std::vector<double> t;
  for (const auto& h : hits)
    if (h.event == DrumEvent::Bass || h.event == DrumEvent::Snare) t.push_back(h.time_s);
  return t;
}

double beat_of(const std::vector<anim::PlannedHit>& hits) { return CameraDirector::estimate_beat_s(onsets(hits), accents(hits)); }

}  // namespace

TEST_CASE("the beat period is estimated from the onsets", "[director]") {
  CHECK(beat_of(rock_beat(120, 30)) == Approx(0.5).margin(0.02));
  CHECK(beat_of(rock_beat(90, 30)) == Approx(60.0 / 90).margin(0.02));
  CHECK(beat_of(rock_beat(150, 30)) == Approx(0.4).margin(0.02));
  CHECK(beat_of(rock_beat(75, 30)) == Approx(0.8).margin(0.02));
  CHECK(CameraDirector::estimate_beat_s({1.0, 2.0}) == 0.5);  // too few: the default
}

TEST_CASE("cuts fall on phrases (4 bars), on onsets, with a new framing each time", "[director]") {
  const auto hits = rock_beat(120, 64);
  const CameraDirector d(hits, {0, 0.8f, 0.4f}, 65.0);
  const auto& shots = d.shots();
  CHECK(d.phrase_s() == Approx(8.0).margin(0.4));
  REQUIRE(shots.size() >= 6);
  const auto t = onsets(hits);
  for (size_t i = 1; i < shots.size(); ++i) {
    CHECK(shots[i].start_s - shots[i - 1].start_s == Approx(8.0).margin(0.5));
    CHECK(std::any_of(t.begin(), t.end(), [&](double x) { return std::abs(x - shots[i].start_s) < 1e-9; }));
    CHECK((shots[i].preset != shots[i - 1].preset || shots[i].variant != shots[i - 1].variant));
  }
  // The camera really changes at a cut and moves smoothly within a shot.
  const double cut = shots[1].start_s;
  const render::Camera before = d.at(cut - 0.001), after = d.at(cut + 0.001);
  CHECK(glm::length(before.eye - after.eye) > 0.3f);
  CHECK(glm::length(d.at(cut + 0.5).eye - d.at(cut + 0.5 + 1.0 / 30).eye) < 0.02f);
}

TEST_CASE("a crash late in a phrase cuts early", "[director]") {
  auto hits = rock_beat(120, 64);
  hits.push_back({13.5, DrumEvent::Crash, 1, 1.0f});
  std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  const CameraDirector d(hits, {0, 0.8f, 0.4f}, 65.0);
  const auto& s = d.shots();
  CHECK(std::any_of(s.begin(), s.end(), [](const render::Shot& x) { return std::abs(x.start_s - 13.5) < 1e-9; }));
}

TEST_CASE("a fixed camera never cuts", "[director]") {
  const CameraDirector d(render::CameraPreset::Side, {0, 0.8f, 0.4f});
  CHECK(d.shots().size() == 1);
  CHECK(glm::length(d.at(0.0).eye - d.at(100.0).eye) == Approx(0.0f));
}
