#include "vdrum/dsp/band_frontend.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace vdrum::dsp {
namespace {
// FFTW's planner is not thread-safe; hosts may init several instances at once.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}
double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }
uint32_t next_pow2(uint32_t v) {
  uint32_t p = 1;
  while (p < v) p <<= 1;
  return p;
}
}  // namespace

BandFrontend::BandFrontend() = default;

BandFrontend::~BandFrontend() {
  std::lock_guard<std::mutex> lock(planner_mutex());
  if (plan_) fftwf_destroy_plan(static_cast<fftwf_plan>(plan_));
  fftwf_free(fft_in_);
  fftwf_free(fft_out_);
}

void BandFrontend::init(double sample_rate) {
  if (!(sample_rate >= 8000.0 && sample_rate <= 768000.0))
    throw std::runtime_error("BandFrontend: unsupported sample rate");
  const double scale = sample_rate / 44100.0;
  hop_ = hop_frames_for(sample_rate);
  window_ = std::max<uint32_t>(hop_, uint32_t(std::lround(kWindowAt44k * scale)));
  fft_size_ = next_pow2(2 * window_);  // zero-padded: smoother bands at the low end
  const uint32_t ring_size = next_pow2(window_);
  ring_.assign(ring_size, 0.f);
  ring_mask_ = ring_size - 1;

  window_fn_.resize(window_);
  double window_sum = 0.0;
  for (uint32_t i = 0; i < window_; ++i) {
    window_fn_[i] = float(0.5 - 0.5 * std::cos(2.0 * M_PI * (i + 0.5) / window_));
    window_sum += window_fn_[i];
  }
  // A full-scale sine gives a peak bin power of about 1 at every rate and window.
  power_norm_ = float(4.0 / (window_sum * window_sum));

  {
    std::lock_guard<std::mutex> lock(planner_mutex());
    if (plan_) fftwf_destroy_plan(static_cast<fftwf_plan>(plan_));
    fftwf_free(fft_in_);
    fftwf_free(fft_out_);
    fft_in_ = fftwf_alloc_real(fft_size_);
    fft_out_ = fftwf_alloc_complex(fft_size_ / 2 + 1);
    if (!fft_in_ || !fft_out_) throw std::runtime_error("BandFrontend: out of memory");
    plan_ = fftwf_plan_dft_r2c_1d(int(fft_size_), fft_in_, static_cast<fftwf_complex*>(fft_out_), FFTW_ESTIMATE);
    if (!plan_) throw std::runtime_error("BandFrontend: FFTW plan failed");
  }
  std::fill(fft_in_, fft_in_ + fft_size_, 0.f);

  // Triangular bands on the mel scale; each covers at least its nearest bin.
  const double bin_hz = sample_rate / fft_size_;
  const uint32_t bins = fft_size_ / 2 + 1;
  const double mel_lo = hz_to_mel(kLowestHz), mel_hi = hz_to_mel(kHighestHz);
  std::vector<double> edge(kBandCount + 2);
  for (int i = 0; i < kBandCount + 2; ++i) edge[i] = mel_to_hz(mel_lo + (mel_hi - mel_lo) * i / (kBandCount + 1));
  centre_hz_.assign(kBandCount, 0.0);
  band_first_bin_.assign(kBandCount, 0);
  band_weight_offset_.assign(kBandCount, 0);
  band_weight_count_.assign(kBandCount, 0);
  band_weights_.clear();
  for (int b = 0; b < kBandCount; ++b) {
    const double lo = edge[b], c = edge[b + 1], hi = edge[b + 2];
    centre_hz_[b] = c;
    band_weight_offset_[b] = uint32_t(band_weights_.size());
    if (c >= sample_rate / 2) continue;  // above Nyquist: stays at the floor
    std::vector<float> w;
    uint32_t first = 0;
    double sum = 0.0;
    for (uint32_t k = 1; k < bins; ++k) {
      const double f = k * bin_hz;
      double v = 0.0;
      if (f > lo && f <= c) v = (f - lo) / (c - lo);
      else if (f > c && f < hi) v = (hi - f) / (hi - c);
      if (v <= 0.0) continue;
      if (w.empty()) first = k;
      w.resize(k - first + 1, 0.f);
      w[k - first] = float(v);
      sum += v;
    }
    if (w.empty()) {
      first = std::min<uint32_t>(bins - 1, uint32_t(std::lround(c / bin_hz)));
      w.assign(1, 1.f);
      sum = 1.0;
    }
    for (float& v : w) v = float(v / sum);  // mean power in the band
    band_first_bin_[b] = first;
    band_weight_count_[b] = uint32_t(w.size());
    band_weights_.insert(band_weights_.end(), w.begin(), w.end());
  }
  bands_db_.assign(kBandCount, kFloorDb);
  reset();
}

uint32_t BandFrontend::hop_frames_for(double sample_rate) {
  return std::max<uint32_t>(1, uint32_t(std::lround(kHopAt44k * (sample_rate / 44100.0))));
}

void BandFrontend::reset() {
  std::fill(ring_.begin(), ring_.end(), 0.f);
  std::fill(bands_db_.begin(), bands_db_.end(), kFloorDb);
  level_db_ = kFloorDb;
  pos_ = 0;
  filled_ = 0;
}

void BandFrontend::compute_frame() {
  // The last window_ samples, oldest first, windowed; the rest of the FFT input stays 0.
  const uint32_t ring_size = ring_mask_ + 1;
  uint32_t idx = (pos_ + ring_size - window_) & ring_mask_;
  double sum_sq = 0.0;
  for (uint32_t i = 0; i < window_; ++i) {
    const float x = ring_[idx];
    sum_sq += double(x) * x;
    fft_in_[i] = x * window_fn_[i];
    idx = (idx + 1) & ring_mask_;
  }
  level_db_ = std::max(kFloorDb, float(10.0 * std::log10(sum_sq / window_ + 1e-30)));
  auto* out = static_cast<fftwf_complex*>(fft_out_);
  fftwf_execute_dft_r2c(static_cast<fftwf_plan>(plan_), fft_in_, out);
  for (int b = 0; b < kBandCount; ++b) {
    const uint32_t count = band_weight_count_[b];
    if (count == 0) {
      bands_db_[b] = kFloorDb;
      continue;
    }
    const float* w = band_weights_.data() + band_weight_offset_[b];
    const uint32_t first = band_first_bin_[b];
    float p = 0.f;
    for (uint32_t k = 0; k < count; ++k) {
      const float re = out[first + k][0], im = out[first + k][1];
      p += w[k] * (re * re + im * im);
    }
    bands_db_[b] = std::max(kFloorDb, 10.f * std::log10(p * power_norm_ + 1e-12f));
  }
}

}  // namespace vdrum::dsp
