#pragma once
// A kick drum is one drum struck again and again, while the bass and low piano notes that a model
// takes for kicks on a mix differ from it and from each other. The profile of an onset is how its
// low end rises; a kick the model is unsure of, whose profile is unlike the sure kicks', is another
// instrument's. vdrum-transcribe compares with the whole song's sure kicks; the detector, when its
// latency holds the window after an onset (Render), with the sure kicks it has heard so far.
// Chosen on kits no network heard: scripts/train/README.md, "The song's own kick" and "Render's
// own kick".
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vdrum::dsp {

// 40 log-spaced bands from 30 Hz to 12 kHz; the profile is the first 16 (30 to 330 Hz).
inline constexpr double kKickBandsLowHz = 30.0, kKickBandsTopHz = 12000.0;
inline constexpr int kKickBands = 40, kKickProfileBands = 16;
inline constexpr float kKickSureStrength = 1.5f;  // a kick this strong is the drum: never dropped
// The detector's template (Render): windows of 70 ms before and after the onset (the one after
// must be heard before the note is due, and Render's latency is 73 ms), and the cosine to the sure
// kicks so far below which an unsure kick is dropped.
inline constexpr double kRenderKickWindowS = 3072.0 / 44100.0;
inline constexpr float kRenderKickMinSimilarity = 0.6f;

using KickProfile = std::array<float, kKickProfileBands>;  // unit length, or all 0

// The rise of the low end at an onset: log10 of each band's power in the window from the onset
// less in the window before it (Hann windows; a fall counts 0), of unit length. init() allocates;
// profile() does not (it runs in the audio callback).
class KickProfiler {
 public:
  KickProfiler() = default;
  ~KickProfiler();
  KickProfiler(const KickProfiler&) = delete;
  KickProfiler& operator=(const KickProfiler&) = delete;

  void init(double sample_rate, double window_s);
  size_t window_frames() const { return window_; }

  // sample(i): the mono signal at frame i (>= 0), 0 past its end. A window that would start before
  // frame 0 starts at 0.
  template <typename Sample>
  KickProfile profile(const Sample& sample, int64_t onset_frame) {
    std::array<float, kKickProfileBands> after{}, before{};
    load_window(sample, onset_frame);
    band_log_power(after);
    load_window(sample, onset_frame - int64_t(window_));
    band_log_power(before);
    return rise(after, before);
  }

 private:
  template <typename Sample>
  void load_window(const Sample& sample, int64_t start) {
    if (start < 0) start = 0;
    for (size_t n = 0; n < window_; ++n) in_[n] = sample(start + int64_t(n)) * hann_[n];
  }
  void band_log_power(std::array<float, kKickProfileBands>& out);
  static KickProfile rise(const std::array<float, kKickProfileBands>& after, const std::array<float, kKickProfileBands>& before);
  void release();

  size_t window_ = 0;
  std::vector<float> hann_;
  std::vector<int> band_of_bin_;  // -1: outside the profile's bands
  float* in_ = nullptr;
  void* out_ = nullptr;
  void* plan_ = nullptr;
};

// The element-wise median of count profiles (the mean of the middle two where count is even), of
// unit length; scratch holds count floats. All 0 for none.
KickProfile median_profile(const KickProfile* profiles, size_t count, float* scratch);

float cosine(const KickProfile& a, const KickProfile& b);  // of unit-length profiles

// The template of the last kCapacity sure kicks heard, for a detector that cannot wait for the song.
class KickTemplate {
 public:
  static constexpr size_t kCapacity = 32;
  static constexpr size_t kMinSure = 4;  // fewer sure kicks heard: no template, no kick dropped

  void reset() { count_ = next_ = 0; }
  void add_sure(const KickProfile& profile);
  bool ready() const { return count_ >= kMinSure; }
  float similarity(const KickProfile& profile) const { return cosine(template_, profile); }  // needs ready()

 private:
  std::array<KickProfile, kCapacity> sure_{};
  std::array<float, kCapacity> scratch_{};
  KickProfile template_{};
  size_t count_ = 0, next_ = 0;
};

}  // namespace vdrum::dsp
