#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "vdrum/dsp/lowpass_peak.hpp"

using vdrum::dsp::LowpassPeak;

namespace {
// The peak (dB) of a unit sine at hz through the low-pass at 300 Hz, once the filter has settled.
float sine_peak_db(double hz, double rate) {
  LowpassPeak lp;
  lp.init(rate, 300.0);
  const auto sine = [&](int64_t i) { return i < 0 ? 0.f : float(std::sin(2 * M_PI * hz * double(i) / rate)); };
  const auto settled = int64_t(0.2 * rate);
  return lp.peak_db(sine, settled, settled + int64_t(rate / hz) + 2, settled);
}
}  // namespace

TEST_CASE("the kick's low-pass is a second-order Butterworth at 300 Hz at every rate", "[dsp][velocity]") {
  for (const double rate : {22050.0, 44100.0, 48000.0, 96000.0, 192000.0}) {
    CAPTURE(rate);
    CHECK(sine_peak_db(30.0, rate) == Approx(0.0).margin(0.05));
    CHECK(sine_peak_db(300.0, rate) == Approx(-3.01).margin(0.05));
    // 12 dB an octave far above the cutoff: |H| = 1 / sqrt(1 + (f / fc)^4) as the analogue
    // prototype, which the prewarped bilinear design follows well below Nyquist.
    CHECK(sine_peak_db(3000.0, rate) == Approx(-10.0 * std::log10(1.0 + 1e4)).margin(rate < 40000 ? 2.0 : 0.5));
  }
}

TEST_CASE("the low-passed peak reads only its span, from a filter at rest", "[dsp][velocity]") {
  LowpassPeak lp;
  lp.init(44100.0, 300.0);
  std::vector<float> x(4410, 0.f);
  for (int i = 1000; i < 1100; ++i) x[size_t(i)] = 0.5f * float(std::sin(2 * M_PI * 50.0 * (i - 1000) / 44100.0));
  const auto sample = [&](int64_t i) { return i >= 0 && i < int64_t(x.size()) ? x[size_t(i)] : 0.f; };
  CHECK(lp.peak_db(sample, 0, 900, 0) < -150.f);              // silence before the swing
  const float swing = lp.peak_db(sample, 990, 1400, 882);
  CHECK(swing < 20.f * std::log10(0.5f));                     // a low-pass adds no level
  CHECK(swing > 20.f * std::log10(0.5f) - 12.f);              // ...and keeps most of a 50 Hz swing
  CHECK(lp.peak_db(sample, 990, 1400, 882) == swing);         // no state carried between calls
  x[1050] = 1000.f;                                           // a click the low-pass smooths out
  CHECK(lp.peak_db(sample, 990, 1400, 882) < 20.f * std::log10(1000.f) - 20.f);
}
