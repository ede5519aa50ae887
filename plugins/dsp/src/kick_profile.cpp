#include "vdrum/dsp/kick_profile.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "fftw_planner.hpp"

namespace vdrum::dsp {

namespace {
constexpr double kPi = 3.14159265358979323846;

void normalise(KickProfile& p) {
  const double norm = std::sqrt(std::inner_product(p.begin(), p.end(), p.begin(), 0.0));
  for (float& v : p) v = float(v / (norm + 1e-9));
}
}  // namespace

KickProfiler::~KickProfiler() { release(); }

void KickProfiler::release() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  if (plan_) fftwf_destroy_plan(static_cast<fftwf_plan>(plan_));
  fftwf_free(in_);
  fftwf_free(out_);
  plan_ = nullptr;
  in_ = nullptr;
  out_ = nullptr;
  window_ = 0;
}

void KickProfiler::init(double sample_rate, double window_s) {
  release();
  window_ = size_t(std::lround(window_s * sample_rate));
  if (window_ < 2) throw std::runtime_error("KickProfiler: window too short");
  hann_.resize(window_);
  for (size_t n = 0; n < window_; ++n) hann_[n] = float(0.5 - 0.5 * std::cos(2.0 * kPi * double(n) / double(window_ - 1)));
  band_of_bin_.assign(window_ / 2 + 1, -1);
  const double ratio = kKickBandsTopHz / kKickBandsLowHz;
  for (size_t k = 0; k < band_of_bin_.size(); ++k) {
    const double hz = double(k) * sample_rate / double(window_);
    if (hz < kKickBandsLowHz) continue;
    // Band b holds low * ratio^(b/40) <= hz < low * ratio^((b+1)/40).
    const int b = int(std::floor(std::log(hz / kKickBandsLowHz) / std::log(ratio) * kKickBands + 1e-12));
    if (b < kKickProfileBands) band_of_bin_[k] = b;
  }
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  in_ = fftwf_alloc_real(window_);
  out_ = fftwf_alloc_complex(band_of_bin_.size());
  if (!in_ || !out_) throw std::runtime_error("KickProfiler: out of memory");
  plan_ = fftwf_plan_dft_r2c_1d(int(window_), in_, static_cast<fftwf_complex*>(out_), FFTW_ESTIMATE);
  if (!plan_) throw std::runtime_error("KickProfiler: FFTW plan failed");
}

void KickProfiler::band_log_power(std::array<float, kKickProfileBands>& out) {
  fftwf_execute(static_cast<fftwf_plan>(plan_));
  const auto* spectrum = static_cast<const fftwf_complex*>(out_);
  double power[kKickProfileBands] = {};
  for (size_t k = 0; k < band_of_bin_.size(); ++k)
    if (band_of_bin_[k] >= 0) power[band_of_bin_[k]] += double(spectrum[k][0]) * spectrum[k][0] + double(spectrum[k][1]) * spectrum[k][1];
  for (int b = 0; b < kKickProfileBands; ++b) out[size_t(b)] = float(std::log10(1e-10 + power[b]));
}

KickProfile KickProfiler::rise(const std::array<float, kKickProfileBands>& after, const std::array<float, kKickProfileBands>& before) {
  KickProfile p{};
  for (size_t b = 0; b < p.size(); ++b) p[b] = std::max(0.f, after[b] - before[b]);
  normalise(p);
  return p;
}

KickProfile median_profile(const KickProfile* profiles, size_t count, float* scratch) {
  KickProfile t{};
  if (count == 0) return t;
  for (size_t b = 0; b < t.size(); ++b) {
    for (size_t i = 0; i < count; ++i) scratch[i] = profiles[i][b];
    float* mid = scratch + count / 2;
    std::nth_element(scratch, mid, scratch + count);
    // Even: the mean of the middle two, the lower being the largest below the upper.
    t[b] = count % 2 ? *mid : 0.5f * (*std::max_element(scratch, mid) + *mid);
  }
  normalise(t);
  return t;
}

float cosine(const KickProfile& a, const KickProfile& b) { return std::inner_product(a.begin(), a.end(), b.begin(), 0.f); }

void KickTemplate::add_sure(const KickProfile& profile) {
  sure_[next_] = profile;
  next_ = (next_ + 1) % kCapacity;
  count_ = std::min(count_ + 1, kCapacity);
  if (ready()) template_ = median_profile(sure_.data(), count_, scratch_.data());
}

}  // namespace vdrum::dsp
