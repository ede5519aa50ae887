#pragma once
// A kick and a bass note, the two things a kick template must tell apart (the DSP's and
// vdrum-transcribe's tests).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace vdrum::test {
inline constexpr double kRate = 44100.0;
inline constexpr double kPi = 3.14159265358979323846;

// A kick: a sine falling from 150 to 50 Hz, decaying in 80 ms, with a click.
inline void add_kick(std::vector<float>& x, double t, float gain) {
  const auto at = size_t(t * kRate);
  double phase = 0;
  for (size_t n = 0; n < size_t(0.4 * kRate) && at + n < x.size(); ++n) {
    const double s = double(n) / kRate;
    phase += 2 * kPi * (50.0 + 100.0 * std::exp(-s / 0.03)) / kRate;
    x[at + n] += gain * float(std::exp(-s / 0.08) * std::sin(phase) + (n < 40 ? 0.3 : 0.0));
  }
}
// A bass or piano note an octave or so above the kick: f0 and its octave, held for 0.4 s.
inline void add_bass(std::vector<float>& x, double t, double f0, float gain) {
  const auto at = size_t(t * kRate);
  for (size_t n = 0; n < size_t(0.4 * kRate) && at + n < x.size(); ++n) {
    const double s = double(n) / kRate;
    double v = 0;
    for (int h = 1; h <= 2; ++h) v += std::sin(2 * kPi * f0 * h * s) / h;
    x[at + n] += gain * float(std::min(1.0, s / 0.005) * v);
  }
}
}  // namespace vdrum::test
