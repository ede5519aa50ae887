#include "vdrum/dsp/band_frontend.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "fftw_planner.hpp"

namespace vdrum::dsp {
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {
double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }
uint32_t next_pow2(uint32_t v) {
  uint32_t p = 1;
  while (p < v) p <<= 1;
  return p;
}
// Windowed-sinc low-pass (Blackman) for decimating to low_rate: flat to the long window's top
// band (1 kHz), and down by over 70 dB from low_rate - 1 kHz, whatever would alias onto the bands.
std::vector<float> design_lowpass(double rate, double low_rate) {
  const double transition_hz = low_rate - 2.0 * BandFrontend::kLongWindowHighestHz;
  const int taps = int(std::ceil(5.5 * rate / transition_hz)) | 1;
  const double cutoff = 0.5 * low_rate / rate;  // cycles per sample
  const int mid = taps / 2;
  std::vector<double> h(static_cast<size_t>(taps));
  double sum = 0.0;
  for (int k = 0; k < taps; ++k) {
    const double t = k - mid;
    const double sinc = t == 0 ? 2.0 * cutoff : std::sin(2.0 * M_PI * cutoff * t) / (M_PI * t);
    const double x = 2.0 * M_PI * k / (taps - 1);
    h[size_t(k)] = sinc * (0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2.0 * x));
    sum += h[size_t(k)];
  }
  std::vector<float> out(static_cast<size_t>(taps));
  for (int k = 0; k < taps; ++k) out[size_t(k)] = float(h[size_t(k)] / sum);  // unit gain at DC
  return out;
}
void multiply(const float* __restrict a, const float* __restrict b, float* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = a[i] * b[i];
}

// Samples start.. of the ring, `first` of them before it wraps to 0, `count` in all: four
// running sums in double, so the loop vectorises.
double sum_of_squares(const float* __restrict ring, uint32_t start, uint32_t first, uint32_t count) {
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  auto add = [&](const float* __restrict x, size_t n) {
    size_t i = 0;
    for (; i + 4 <= n; i += 4)
      for (int j = 0; j < 4; ++j) acc[j] += double(x[i + j]) * x[i + j];
    for (; i < n; ++i) acc[0] += double(x[i]) * x[i];
  };
  add(ring + start, first);
  add(ring, count - first);
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}
}  // namespace

BandFrontend::BandFrontend() = default;

BandFrontend::~BandFrontend() { free_windows(); }

void BandFrontend::free_windows() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  for (Window& w : windows_) {
    if (w.plan) fftwf_destroy_plan(static_cast<fftwf_plan>(w.plan));
    fftwf_free(w.fft_in);
    fftwf_free(w.fft_out);
    w.plan = nullptr;
    w.fft_in = nullptr;
    w.fft_out = nullptr;
  }
}

void BandFrontend::init(double sample_rate, int feature_version) {
  if (!(sample_rate >= 8000.0 && sample_rate <= 768000.0))
    throw std::runtime_error("BandFrontend: unsupported sample rate");
  if (!supports_feature_version(feature_version)) throw std::runtime_error("BandFrontend: unknown feature version");
  feature_version_ = feature_version;
  window_count_ = feature_version == kLongWindowFeatureVersion ? 2 : 1;
  const double scale = sample_rate / 44100.0;
  hop_ = hop_frames_for(sample_rate, feature_version);
  free_windows();
  decimation_ = 0;
  lowpass_.assign(1, 1.f);
  if (window_count_ == 2) {
    decimation_ = long_window_decimation_for(sample_rate);
    if (decimation_ > 1) lowpass_ = design_lowpass(sample_rate, sample_rate / decimation_);
  }
  for (int wi = 0; wi < window_count_; ++wi) {
    Window& w = windows_[wi];
    w.length = std::max<uint32_t>(hop_, uint32_t(std::lround(kWindowAt44k * scale)));
    w.rate = sample_rate;
    if (wi == 1) {
      w.rate = sample_rate / decimation_;
      w.length = std::max<uint32_t>(1, uint32_t(std::lround(double(w.length) * kLongWindowFactor / decimation_)));
    }
    w.fft_size = next_pow2(2 * w.length);  // zero-padded: smoother bands at the low end
    w.shape.resize(w.length);
    double window_sum = 0.0;
    for (uint32_t i = 0; i < w.length; ++i) {
      w.shape[i] = float(0.5 - 0.5 * std::cos(2.0 * M_PI * (i + 0.5) / w.length));
      window_sum += w.shape[i];
    }
    // A full-scale sine gives a peak bin power of about 1 at every rate and window.
    w.power_norm = float(4.0 / (window_sum * window_sum));
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    w.fft_in = fftwf_alloc_real(w.fft_size);
    w.fft_out = fftwf_alloc_complex(w.fft_size / 2 + 1);
    if (!w.fft_in || !w.fft_out) throw std::runtime_error("BandFrontend: out of memory");
    w.plan = fftwf_plan_dft_r2c_1d(int(w.fft_size), w.fft_in, static_cast<fftwf_complex*>(w.fft_out), FFTW_ESTIMATE);
    if (!w.plan) throw std::runtime_error("BandFrontend: FFTW plan failed");
    std::fill(w.fft_in, w.fft_in + w.fft_size, 0.f);
    w.power.assign(w.fft_size / 2 + 1, 0.f);
  }
  const uint32_t ring_size = next_pow2(std::max<uint32_t>(windows_[0].length, uint32_t(lowpass_.size())));
  ring_.assign(ring_size, 0.f);
  ring_mask_ = ring_size - 1;
  const uint32_t low_size = window_count_ == 2 ? next_pow2(windows_[1].length) : 1;
  low_ring_.assign(low_size, 0.f);
  low_mask_ = low_size - 1;

  centre_hz_.clear();
  band_window_.clear();
  band_first_bin_.clear();
  band_weight_offset_.clear();
  band_weight_count_.clear();
  band_weights_.clear();
  add_bands(kBandCount, kLowestHz, kHighestHz, 0);
  if (window_count_ == 2) add_bands(kLongWindowBandCount, kLowestHz, kLongWindowHighestHz, 1);
  features_db_.assign(centre_hz_.size(), kFloorDb);
  short_frames_.assign(kShortFrameHistory, ShortFrame{});
  frames_ = 0;
  pushed_ = 0;
  input_hash_ = kHashBasis;
  short_windows_taken_ = 0;
  reset();
}

void BandFrontend::add_bands(int count, double lo_hz, double hi_hz, int wi) {
  // Triangular bands on the mel scale; each covers at least its nearest bin.
  const uint32_t fft_size = windows_[wi].fft_size;
  const double sample_rate = windows_[wi].rate;
  const double bin_hz = sample_rate / fft_size;
  const uint32_t bins = fft_size / 2 + 1;
  const double mel_lo = hz_to_mel(lo_hz), mel_hi = hz_to_mel(hi_hz);
  std::vector<double> edge(count + 2);
  for (int i = 0; i < count + 2; ++i) edge[i] = mel_to_hz(mel_lo + (mel_hi - mel_lo) * i / (count + 1));
  for (int b = 0; b < count; ++b) {
    const double lo = edge[b], c = edge[b + 1], hi = edge[b + 2];
    centre_hz_.push_back(c);
    band_window_.push_back(uint8_t(wi));
    band_weight_offset_.push_back(uint32_t(band_weights_.size()));
    band_first_bin_.push_back(0);
    band_weight_count_.push_back(0);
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
    band_first_bin_.back() = first;
    band_weight_count_.back() = uint32_t(w.size());
    band_weights_.insert(band_weights_.end(), w.begin(), w.end());
  }
}

uint32_t BandFrontend::hop_frames_for(double sample_rate, int feature_version) {
  const double hop_at_44k = feature_version == kShortHopFeatureVersion ? kShortHopAt44k : kHopAt44k;
  return std::max<uint32_t>(1, uint32_t(std::lround(hop_at_44k * (sample_rate / 44100.0))));
}

uint32_t BandFrontend::long_window_decimation_for(double sample_rate) {
  uint32_t d = 1;
  while (sample_rate / (2 * d) >= kLongWindowMinRateHz) d *= 2;
  return d;
}

void BandFrontend::reset() {
  std::fill(ring_.begin(), ring_.end(), 0.f);
  std::fill(low_ring_.begin(), low_ring_.end(), 0.f);
  low_pos_ = 0;
  phase_ = 0;
  std::fill(features_db_.begin(), features_db_.end(), kFloorDb);
  level_db_ = kFloorDb;
  pos_ = 0;
  filled_ = 0;
  since_reset_ = 0;
}

const BandFrontend::ShortFrame* BandFrontend::short_frame_ending_at(uint64_t end, uint64_t hash, const Window& window) const {
  const Window& mine = windows_[0];
  if (frames_ == 0 || mine.length != window.length || mine.fft_size != window.fft_size || mine.rate != window.rate) return nullptr;
  const ShortFrame& last = short_frames_[(frames_ - 1) % kShortFrameHistory];
  if (end > last.end || (last.end - end) % hop_ != 0) return nullptr;
  const uint64_t back = (last.end - end) / hop_;
  if (back >= std::min<uint64_t>(frames_, kShortFrameHistory)) return nullptr;
  const ShortFrame& f = short_frames_[(frames_ - 1 - back) % kShortFrameHistory];
  return f.end == end && f.input_hash == hash && f.whole ? &f : nullptr;
}

void BandFrontend::decimate() {
  phase_ = 0;
  // The FIR is symmetric: the newest `taps` input samples, in either order.
  const uint32_t taps = uint32_t(lowpass_.size()), ring_size = ring_mask_ + 1;
  const uint32_t start = (pos_ + ring_size - taps) & ring_mask_, first = std::min(taps, ring_size - start);
  const float* h = lowpass_.data();
  float y = 0.f;
  for (uint32_t k = 0; k < first; ++k) y += h[k] * ring_[start + k];
  for (uint32_t k = first; k < taps; ++k) y += h[k] * ring_[k - first];
  low_ring_[low_pos_] = y;
  low_pos_ = (low_pos_ + 1) & low_mask_;
}

void BandFrontend::compute_frame(const BandFrontend* donor) {
  const bool whole = since_reset_ >= windows_[0].length;
  const ShortFrame* taken = donor && whole ? donor->short_frame_ending_at(pushed_, input_hash_, windows_[0]) : nullptr;
  if (taken) {
    std::copy(taken->bands_db.begin(), taken->bands_db.end(), features_db_.begin());
    level_db_ = taken->level_db;
    ++short_windows_taken_;
  }
  // Each window: its last `length` samples, oldest first, windowed; the rest of the FFT input stays 0.
  // The ring is read as its two contiguous pieces, so the products vectorise.
  for (int wi = taken ? 1 : 0; wi < window_count_; ++wi) {
    Window& w = windows_[wi];
    const float* __restrict ring = (wi == 0 ? ring_ : low_ring_).data();
    const uint32_t size = (wi == 0 ? ring_mask_ : low_mask_) + 1;
    const uint32_t start = ((wi == 0 ? pos_ : low_pos_) + size - w.length) & (size - 1);
    const uint32_t first = std::min(w.length, size - start);
    const float* __restrict shape = w.shape.data();
    float* __restrict in = w.fft_in;
    multiply(ring + start, shape, in, first);
    multiply(ring, shape + first, in + first, w.length - first);
    if (wi == 0) level_db_ = std::max(kFloorDb, float(10.0 * std::log10(sum_of_squares(ring, start, first, w.length) / w.length + 1e-30)));
    fftwf_execute_dft_r2c(static_cast<fftwf_plan>(w.plan), w.fft_in, static_cast<fftwf_complex*>(w.fft_out));
    // Each bin's power once: neighbouring bands share their bins.
    const auto* out = static_cast<const fftwf_complex*>(w.fft_out);
    float* __restrict power = w.power.data();
    for (size_t k = 0; k < w.power.size(); ++k) power[k] = out[k][0] * out[k][0] + out[k][1] * out[k][1];
  }
  for (size_t b = taken ? kBandCount : 0; b < features_db_.size(); ++b) {
    const uint32_t count = band_weight_count_[b];
    if (count == 0) {
      features_db_[b] = kFloorDb;
      continue;
    }
    const Window& win = windows_[band_window_[b]];
    const float* power = win.power.data() + band_first_bin_[b];
    const float* w = band_weights_.data() + band_weight_offset_[b];
    float p = 0.f;
    for (uint32_t k = 0; k < count; ++k) p += w[k] * power[k];
    features_db_[b] = std::max(kFloorDb, 10.f * std::log10(p * win.power_norm + 1e-12f));
  }
  ShortFrame& kept = short_frames_[frames_ % kShortFrameHistory];
  kept.end = pushed_;
  kept.input_hash = input_hash_;
  kept.whole = whole;
  kept.level_db = level_db_;
  std::copy(features_db_.begin(), features_db_.begin() + kBandCount, kept.bands_db.begin());
  ++frames_;
}

}  // namespace vdrum::dsp
