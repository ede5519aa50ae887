// vdrum-transcribe's kick template: the low end's onset profile against a slow DFT, the median
// template, and which kicks of a song it drops.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "kick_template.hpp"

using namespace vdrum;
using namespace vdrum::transcribe;

namespace {
constexpr double kRate = 44100.0;
constexpr double kPi = 3.14159265358979323846;

// A kick: a sine falling from 150 to 50 Hz, decaying in 80 ms, with a click.
void add_kick(std::vector<float>& x, double t, float gain) {
  const auto at = size_t(t * kRate);
  double phase = 0;
  for (size_t n = 0; n < size_t(0.4 * kRate) && at + n < x.size(); ++n) {
    const double s = double(n) / kRate;
    phase += 2 * kPi * (50.0 + 100.0 * std::exp(-s / 0.03)) / kRate;
    x[at + n] += gain * float(std::exp(-s / 0.08) * std::sin(phase) + (n < 40 ? 0.3 : 0.0));
  }
}
// A bass or piano note an octave or so above the kick: f0 and its octave, held for 0.4 s.
void add_bass(std::vector<float>& x, double t, double f0, float gain) {
  const auto at = size_t(t * kRate);
  for (size_t n = 0; n < size_t(0.4 * kRate) && at + n < x.size(); ++n) {
    const double s = double(n) / kRate;
    double v = 0;
    for (int h = 1; h <= 2; ++h) v += std::sin(2 * kPi * f0 * h * s) / h;
    x[at + n] += gain * float(std::min(1.0, s / 0.005) * v);
  }
}
Candidate note(double t, int group, float strength) {
  Candidate c;
  c.note.time_s = t;
  c.note.note = group == 0 ? 36 : 38;
  c.group = group;
  c.drum_class = group;
  c.strength = strength;
  return c;
}
// The profile the slow way: a DFT bin by bin, the bands by their edges.
KickProfile slow_profile(const std::vector<float>& x, double t) {
  const auto w = size_t(std::lround(kKickWindowS * kRate));
  auto bands = [&](long start) {
    std::vector<double> power(kKickProfileBands, 0.0);
    for (size_t k = 0; k <= w / 2; ++k) {
      const double hz = double(k) * kRate / double(w);
      int band = -1;
      for (int b = 0; b < kKickProfileBands; ++b) {
        const double lo = kKickBandsLowHz * std::pow(kKickBandsTopHz / kKickBandsLowHz, double(b) / kKickBands);
        const double hi = kKickBandsLowHz * std::pow(kKickBandsTopHz / kKickBandsLowHz, double(b + 1) / kKickBands);
        if (hz >= lo && hz < hi) band = b;
      }
      if (band < 0) continue;
      std::complex<double> sum = 0;
      for (size_t n = 0; n < w; ++n) {
        const long at = std::max(0L, start) + long(n);
        const double v = size_t(at) < x.size() ? x[size_t(at)] : 0.0;
        const double hann = 0.5 - 0.5 * std::cos(2 * kPi * double(n) / double(w - 1));
        sum += v * hann * std::polar(1.0, -2 * kPi * double(k) * double(n) / double(w));
      }
      power[size_t(band)] += std::norm(sum);
    }
    return power;
  };
  const long at = long(t * kRate);
  const auto after = bands(at), before = bands(at - long(w));
  KickProfile p(kKickProfileBands);
  double norm = 0;
  for (int b = 0; b < kKickProfileBands; ++b) {
    p[size_t(b)] = float(std::max(0.0, std::log10(1e-10 + after[size_t(b)]) - std::log10(1e-10 + before[size_t(b)])));
    norm += double(p[size_t(b)]) * p[size_t(b)];
  }
  for (float& v : p) v = float(v / (std::sqrt(norm) + 1e-9));
  return p;
}
}  // namespace

TEST_CASE("kick template: the onset profile is the slow DFT's", "[transcribe]") {
  std::vector<float> x(size_t(3 * kRate), 0.f);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 1e-3f);
  for (float& v : x) v = noise(rng);
  add_kick(x, 1.0, 0.8f);
  add_bass(x, 2.0, 73.4, 0.5f);
  KickProfiler profiler(kRate);
  for (const double t : {1.0, 2.0, 0.01}) {
    const KickProfile fast = profiler.profile(x, t), slow = slow_profile(x, t);
    REQUIRE(fast.size() == size_t(kKickProfileBands));
    for (size_t b = 0; b < fast.size(); ++b) CHECK(fast[b] == Approx(slow[b]).margin(1e-4));
  }
  // A kick's rise is in the low bands, and it has unit length.
  const KickProfile kick = profiler.profile(x, 1.0);
  double norm = 0;
  for (float v : kick) norm += double(v) * v;
  CHECK(norm == Approx(1.0).margin(1e-4));
  // In silence nothing rises.
  const std::vector<float> silence(size_t(kRate), 0.f);
  for (float v : profiler.profile(silence, 0.5)) CHECK(v == 0.f);
}

TEST_CASE("kick template: the element-wise median, of unit length", "[transcribe]") {
  KickProfile a(kKickProfileBands, 0.f), b = a, c = a, d = a;
  a[0] = 1.f;
  b[0] = 3.f;
  c[0] = 2.f;
  c[1] = 4.f;
  const KickProfile odd = kick_template({a, b, c});  // medians 2 and 0
  CHECK(odd[0] == Approx(1.f));
  CHECK(odd[1] == 0.f);
  d[0] = 10.f;
  d[1] = 4.f;
  const KickProfile even = kick_template({a, b, c, d});  // medians 2.5 and 2
  CHECK(even[0] == Approx(2.5 / std::sqrt(2.5 * 2.5 + 4.0)).margin(1e-5));
  CHECK(even[1] == Approx(2.0 / std::sqrt(2.5 * 2.5 + 4.0)).margin(1e-5));
}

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
