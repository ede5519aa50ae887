#pragma once
// Live decides 9 ms into a hit, before a kick's low end has its level in the front end's bands;
// the input's first swing of the low end, through a low-pass, already ranks how hard the kick
// was struck. Chosen on kits no network heard: scripts/train/README.md, "Live velocities from
// the input's peaks" and "Live's kicks from the input's low-passed peak".
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace vdrum::dsp {

inline constexpr double kKickPeakLowpassHz = 300.0;
inline constexpr double kKickPeakFromS = -0.003, kKickPeakToS = 0.009;  // around the onset
inline constexpr double kKickPeakWarmupS = 0.020;                       // the filter runs this long before

// A second-order Butterworth low-pass (bilinear, prewarped, as scipy's butter) and the loudest
// output over a span of frames. No allocation: it runs in the audio callback.
class LowpassPeak {
 public:
  void init(double sample_rate, double cutoff_hz) {
    const double k = std::tan(M_PI * std::min(cutoff_hz, 0.45 * sample_rate) / sample_rate), q = std::sqrt(0.5);
    const double norm = 1.0 / (1.0 + k / q + k * k);
    b0_ = k * k * norm;
    a1_ = 2.0 * (k * k - 1.0) * norm;
    a2_ = (1.0 - k / q + k * k) * norm;
  }

  // The loudest |output| in dB over frames [from, to), the filter started at rest at from - warmup.
  // sample(i): the input at frame i (0 before the first frame and past the last heard).
  template <typename Sample>
  float peak_db(const Sample& sample, int64_t from, int64_t to, int64_t warmup) const {
    double x1 = 0, x2 = 0, y1 = 0, y2 = 0, peak = 0;
    for (int64_t i = from - warmup; i < to; ++i) {
      const double x = sample(i);
      const double y = b0_ * (x + 2.0 * x1 + x2) - a1_ * y1 - a2_ * y2;
      x2 = x1;
      x1 = x;
      y2 = y1;
      y1 = y;
      if (i >= from) peak = std::max(peak, std::abs(y));
    }
    return float(20.0 * std::log10(peak + 1e-9));
  }

 private:
  double b0_ = 0, a1_ = 0, a2_ = 0;
};

}  // namespace vdrum::dsp
