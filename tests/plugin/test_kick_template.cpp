// vdrum-transcribe's kick template: which kicks of a song it drops (the profile and the median:
// tests/dsp/test_kick_profile.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "kick_template.hpp"
#include "synth_kick.hpp"

using namespace vdrum;
using namespace vdrum::transcribe;
using vdrum::test::add_bass;
using vdrum::test::add_kick;
using vdrum::test::kRate;

namespace {
Candidate note(double t, int group, float strength) {
  Candidate c;
  c.note.time_s = t;
  c.note.note = group == 0 ? 36 : 38;
  c.group = group;
  c.drum_class = group;
  c.strength = strength;
  return c;
}
}  // namespace

TEST_CASE("kick template: unsure kicks unlike the song's are dropped, sure ones and the rest stay", "[transcribe]") {
  std::vector<float> x(size_t(22 * kRate), 0.f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> noise(-0.01f, 0.01f);  // what a mix holds between notes
  for (float& v : x) v = noise(rng);
  std::vector<Candidate> notes;
  for (int i = 0; i < 16; ++i) {  // the song's kicks, every second, some unsure
    const double t = 1.0 + i;
    add_kick(x, t, 0.5f + 0.03f * float(i % 5));
    notes.push_back(note(t, 0, i % 4 == 0 ? 1.1f : 2.f));
  }
  const double bass_s[] = {1.5, 3.5, 5.5, 7.5, 9.5};  // bass notes heard as kicks
  const double f0_hz[] = {174.6, 196.0, 220.0, 185.0, 207.7};
  for (int i = 0; i < 5; ++i) {
    add_bass(x, bass_s[i], f0_hz[i], 0.4f);
    notes.push_back(note(bass_s[i], 0, i == 4 ? 1.8f : 1.2f));  // the last one the model is sure of
  }
  add_bass(x, 11.5, 196.0, 0.4f);
  notes.push_back(note(11.5, 1, 1.1f));  // a snare there: not a kick, not touched
  std::stable_sort(notes.begin(), notes.end(), [](const Candidate& a, const Candidate& b) { return a.note.time_s < b.note.time_s; });
  const size_t before = notes.size();

  std::vector<Candidate> kept = notes;
  REQUIRE(drop_unlike_kicks(kept, x, kRate) == 4);
  CHECK(kept.size() == before - 4);
  auto has = [&](double t, int group) {
    return std::any_of(kept.begin(), kept.end(), [&](const Candidate& c) { return c.group == group && std::abs(c.note.time_s - t) < 1e-9; });
  };
  for (int i = 0; i < 16; ++i) CHECK(has(1.0 + i, 0));
  for (int i = 0; i < 4; ++i) CHECK_FALSE(has(bass_s[i], 0));
  CHECK(has(9.5, 0));
  CHECK(has(11.5, 1));
  CHECK(std::is_sorted(kept.begin(), kept.end(), [](const Candidate& a, const Candidate& b) { return a.note.time_s < b.note.time_s; }));

  // A song of fewer than kKickMinCount kicks keeps them all.
  std::vector<Candidate> few;
  for (const Candidate& c : notes)
    if (c.group != 0 || c.note.time_s < 5.0) few.push_back(c);
  REQUIRE(std::count_if(few.begin(), few.end(), [](const Candidate& c) { return c.group == 0; }) < long(kKickMinCount));
  const size_t few_size = few.size();
  CHECK(drop_unlike_kicks(few, x, kRate) == 0);
  CHECK(few.size() == few_size);
}
