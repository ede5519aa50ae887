// The kick profile against a slow DFT, the median template, and the detector's causal template
// of the sure kicks heard so far.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "synth_kick.hpp"
#include "vdrum/dsp/kick_profile.hpp"

using namespace vdrum::dsp;
using vdrum::test::add_bass;
using vdrum::test::add_kick;
using vdrum::test::kPi;
using vdrum::test::kRate;

namespace {
// The profile the slow way: a DFT bin by bin, the bands by their edges.
KickProfile slow_profile(const std::vector<float>& x, double t, double window_s) {
  const auto w = size_t(std::lround(window_s * kRate));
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
  KickProfile p{};
  double norm = 0;
  for (int b = 0; b < kKickProfileBands; ++b) {
    p[size_t(b)] = float(std::max(0.0, std::log10(1e-10 + after[size_t(b)]) - std::log10(1e-10 + before[size_t(b)])));
    norm += double(p[size_t(b)]) * p[size_t(b)];
  }
  for (float& v : p) v = float(v / (std::sqrt(norm) + 1e-9));
  return p;
}
}  // namespace

TEST_CASE("kick template: the onset profile is the slow DFT's", "[dsp]") {
  std::vector<float> x(size_t(3 * kRate), 0.f);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 1e-3f);
  for (float& v : x) v = noise(rng);
  add_kick(x, 1.0, 0.8f);
  add_bass(x, 2.0, 73.4, 0.5f);
  auto sample = [&](int64_t i) { return size_t(i) < x.size() ? x[size_t(i)] : 0.f; };
  KickProfiler profiler;
  for (const double window_s : {4096.0 / kRate, kRenderKickWindowS}) {  // vdrum-transcribe's and Render's
    profiler.init(kRate, window_s);
    REQUIRE(profiler.window_frames() == size_t(std::lround(window_s * kRate)));
    for (const double t : {1.0, 2.0, 0.01}) {
      const KickProfile fast = profiler.profile(sample, int64_t(t * kRate)), slow = slow_profile(x, t, window_s);
      for (size_t b = 0; b < fast.size(); ++b) CHECK(fast[b] == Approx(slow[b]).margin(1e-4));
    }
  }
  // A kick's rise is in the low bands, and it has unit length.
  const KickProfile kick = profiler.profile(sample, int64_t(kRate));
  double norm = 0;
  for (float v : kick) norm += double(v) * v;
  CHECK(norm == Approx(1.0).margin(1e-4));
  // In silence nothing rises.
  for (float v : profiler.profile([](int64_t) { return 0.f; }, int64_t(kRate / 2))) CHECK(v == 0.f);
}

TEST_CASE("kick template: the element-wise median, of unit length", "[dsp]") {
  KickProfile a{}, b = a, c = a, d = a;
  float scratch[4];
  a[0] = 1.f;
  b[0] = 3.f;
  c[0] = 2.f;
  c[1] = 4.f;
  const KickProfile abc[] = {a, b, c};
  const KickProfile odd = median_profile(abc, 3, scratch);  // medians 2 and 0
  CHECK(odd[0] == Approx(1.f));
  CHECK(odd[1] == 0.f);
  d[0] = 10.f;
  d[1] = 4.f;
  const KickProfile abcd[] = {a, b, c, d};
  const KickProfile even = median_profile(abcd, 4, scratch);  // medians 2.5 and 2
  CHECK(even[0] == Approx(2.5 / std::sqrt(2.5 * 2.5 + 4.0)).margin(1e-5));
  CHECK(even[1] == Approx(2.0 / std::sqrt(2.5 * 2.5 + 4.0)).margin(1e-5));
}


TEST_CASE("kick template: the causal one holds the last sure kicks, and judges once four are heard", "[dsp]") {
  std::vector<float> x(size_t(40 * kRate), 0.f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.01f, 0.01f);
  for (float& v : x) v = noise(rng);
  for (int i = 0; i < 36; ++i) add_kick(x, 1.0 + i, 0.5f);
  add_bass(x, 37.5, 196.0, 0.4f);
  auto sample = [&](int64_t i) { return size_t(i) < x.size() ? x[size_t(i)] : 0.f; };
  KickProfiler profiler;
  profiler.init(kRate, kRenderKickWindowS);
  const KickProfile bass = profiler.profile(sample, int64_t(37.5 * kRate));
  KickTemplate tpl;
  for (size_t i = 0; i < KickTemplate::kMinSure; ++i) {
    CHECK_FALSE(tpl.ready());
    tpl.add_sure(profiler.profile(sample, int64_t((1.0 + double(i)) * kRate)));
  }
  REQUIRE(tpl.ready());
  CHECK(tpl.similarity(bass) < kRenderKickMinSimilarity);
  CHECK(tpl.similarity(profiler.profile(sample, int64_t(5.0 * kRate))) > 0.9f);
  // A ring: after kCapacity bass notes taken for sure kicks, the kicks are what is unlike.
  for (size_t i = 0; i < KickTemplate::kCapacity; ++i) tpl.add_sure(bass);
  CHECK(tpl.similarity(bass) > 0.99f);
  CHECK(tpl.similarity(profiler.profile(sample, int64_t(5.0 * kRate))) < kRenderKickMinSimilarity);
  tpl.reset();
  CHECK_FALSE(tpl.ready());
}
