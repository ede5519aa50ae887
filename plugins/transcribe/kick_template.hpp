#pragma once
// Offline, a song's kicks are one drum struck again and again, while the bass and low piano notes
// that the offline model takes for kicks on a mix differ from it and from each other. A kick the
// model is not sure of, whose low end rises unlike the song's sure kicks', is dropped. The profile
// and the thresholds were chosen on kits no network heard (scripts/train/README.md, "The song's
// own kick").
#include <cstddef>
#include <vector>

#include "song_pass.hpp"

namespace vdrum::transcribe {

inline constexpr int kKickGroup = 0;  // the kicks' group in dsp::kDrumGroups
inline constexpr double kKickWindowS = 4096.0 / 44100.0;  // before and after the onset
// 40 log-spaced bands from 30 Hz to 12 kHz; the profile is the first 16 (30 to 330 Hz).
inline constexpr double kKickBandsLowHz = 30.0, kKickBandsTopHz = 12000.0;
inline constexpr int kKickBands = 40, kKickProfileBands = 16;
inline constexpr float kKickSureStrength = 1.5f;  // the template's kicks; never dropped
inline constexpr float kKickMinSimilarity = 0.5f;  // cosine to the template
inline constexpr size_t kKickMinCount = 8;         // fewer kicks in the song: all kept
inline constexpr size_t kKickMinSure = 4;          // fewer sure ones: every kick makes the template

using KickProfile = std::vector<float>;  // kKickProfileBands values, unit length (or all 0)

// The rise of the low end at an onset: log10 of each band's power in the window after onset_s
// minus in the window before it (Hann windows of kKickWindowS; a fall counts 0), of unit length.
class KickProfiler {
 public:
  explicit KickProfiler(double sample_rate);
  ~KickProfiler();
  KickProfiler(const KickProfiler&) = delete;
  KickProfiler& operator=(const KickProfiler&) = delete;

  KickProfile profile(const std::vector<float>& mono, double onset_s);

 private:
  void band_log_power(const std::vector<float>& mono, long start, float* out);

  double rate_;
  size_t window_;
  std::vector<float> hann_;
  std::vector<int> band_of_bin_;  // -1: outside the profile's bands
  float* in_ = nullptr;
  void* out_ = nullptr;
  void* plan_ = nullptr;
};

// The element-wise median of the profiles, of unit length.
KickProfile kick_template(const std::vector<KickProfile>& profiles);

// Drops from `notes` the kicks (kKickGroup) below kKickSureStrength whose profile's cosine to the
// song's template is below kKickMinSimilarity; the template is the median of the sure kicks'
// profiles. Keeps the order of the rest; returns how many it dropped.
size_t drop_unlike_kicks(std::vector<Candidate>& notes, const std::vector<float>& mono, double sample_rate);

}  // namespace vdrum::transcribe
