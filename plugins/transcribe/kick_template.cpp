#include "kick_template.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vdrum::transcribe {

namespace {
constexpr double kPi = 3.14159265358979323846;

void normalise(KickProfile& p) {
  const double norm = std::sqrt(std::inner_product(p.begin(), p.end(), p.begin(), 0.0));
  for (float& v : p) v = float(v / (norm + 1e-9));
}
}  // namespace

KickProfiler::KickProfiler(double sample_rate)
    : rate_(sample_rate), window_(size_t(std::lround(kKickWindowS * sample_rate))) {
  hann_.resize(window_);
  for (size_t n = 0; n < window_; ++n) hann_[n] = float(0.5 - 0.5 * std::cos(2.0 * kPi * double(n) / double(window_ - 1)));
  const size_t bins = window_ / 2 + 1;
  band_of_bin_.assign(bins, -1);
  const double ratio = kKickBandsTopHz / kKickBandsLowHz;
  for (size_t k = 0; k < bins; ++k) {
    const double hz = double(k) * rate_ / double(window_);
    if (hz < kKickBandsLowHz) continue;
    // Band b holds low * ratio^(b/40) <= hz < low * ratio^((b+1)/40).
    const int b = int(std::floor(std::log(hz / kKickBandsLowHz) / std::log(ratio) * kKickBands + 1e-12));
    if (b < kKickProfileBands) band_of_bin_[k] = b;
  }
  in_ = fftwf_alloc_real(window_);
  out_ = fftwf_alloc_complex(bins);
  plan_ = fftwf_plan_dft_r2c_1d(int(window_), in_, static_cast<fftwf_complex*>(out_), FFTW_ESTIMATE);
}

KickProfiler::~KickProfiler() {
  if (plan_) fftwf_destroy_plan(static_cast<fftwf_plan>(plan_));
  fftwf_free(in_);
  fftwf_free(out_);
}

void KickProfiler::band_log_power(const std::vector<float>& mono, long start, float* out) {
  start = std::max(0L, start);
  for (size_t n = 0; n < window_; ++n) {
    const size_t at = size_t(start) + n;
    in_[n] = at < mono.size() ? mono[at] * hann_[n] : 0.f;
  }
  fftwf_execute(static_cast<fftwf_plan>(plan_));
  const auto* spectrum = static_cast<const fftwf_complex*>(out_);
  double power[kKickProfileBands] = {};
  for (size_t k = 0; k < band_of_bin_.size(); ++k)
    if (band_of_bin_[k] >= 0) power[band_of_bin_[k]] += double(spectrum[k][0]) * spectrum[k][0] + double(spectrum[k][1]) * spectrum[k][1];
  for (int b = 0; b < kKickProfileBands; ++b) out[b] = float(std::log10(1e-10 + power[b]));
}

KickProfile KickProfiler::profile(const std::vector<float>& mono, double onset_s) {
  const long at = long(onset_s * rate_);
  float after[kKickProfileBands], before[kKickProfileBands];
  band_log_power(mono, at, after);
  band_log_power(mono, at - long(window_), before);
  KickProfile p(kKickProfileBands);
  for (int b = 0; b < kKickProfileBands; ++b) p[size_t(b)] = std::max(0.f, after[b] - before[b]);
  normalise(p);
  return p;
}

KickProfile kick_template(const std::vector<KickProfile>& profiles) {
  KickProfile t(kKickProfileBands, 0.f);
  if (profiles.empty()) return t;
  std::vector<float> column(profiles.size());
  for (size_t b = 0; b < t.size(); ++b) {
    for (size_t i = 0; i < profiles.size(); ++i) column[i] = profiles[i][b];
    std::sort(column.begin(), column.end());
    const size_t n = column.size();
    t[b] = n % 2 ? column[n / 2] : 0.5f * (column[n / 2 - 1] + column[n / 2]);
  }
  normalise(t);
  return t;
}

size_t drop_unlike_kicks(std::vector<Candidate>& notes, const std::vector<float>& mono, double sample_rate) {
  std::vector<size_t> kicks;
  for (size_t i = 0; i < notes.size(); ++i)
    if (notes[i].group == kKickGroup) kicks.push_back(i);
  if (kicks.size() < kKickMinCount) return 0;
  KickProfiler profiler(sample_rate);
  std::vector<KickProfile> profiles, sure;
  for (const size_t i : kicks) {
    profiles.push_back(profiler.profile(mono, notes[i].note.time_s));
    if (notes[i].strength >= kKickSureStrength) sure.push_back(profiles.back());
  }
  const KickProfile tpl = kick_template(sure.size() >= kKickMinSure ? sure : profiles);
  std::vector<bool> drop(notes.size(), false);
  size_t dropped = 0;
  for (size_t k = 0; k < kicks.size(); ++k) {
    const float cosine = std::inner_product(tpl.begin(), tpl.end(), profiles[k].begin(), 0.f);
    if (notes[kicks[k]].strength < kKickSureStrength && cosine < kKickMinSimilarity) {
      drop[kicks[k]] = true;
      ++dropped;
    }
  }
  size_t kept = 0;
  for (size_t i = 0; i < notes.size(); ++i)
    if (!drop[i]) notes[kept++] = notes[i];
  notes.resize(kept);
  return dropped;
}

}  // namespace vdrum::transcribe
