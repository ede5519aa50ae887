#pragma once
// Audio files through libsndfile (WAV, FLAC, Ogg, ...).
#include <cstdint>
#include <string>
#include <vector>

namespace vdrum::media {

struct AudioInfo {
  int rate_hz = 0;
  int channels = 0;
  int64_t frames = 0;
  double duration_s() const { return rate_hz > 0 ? static_cast<double>(frames) / rate_hz : 0.0; }
};

// Throws std::runtime_error "PATH: cannot read audio: REASON" (missing, unreadable, not audio, empty).
AudioInfo probe_audio(const std::string& path);

// The whole file as interleaved stereo float at `rate_hz` (mono is doubled, extra channels are
// dropped, other rates are resampled linearly).
struct AudioClip {
  int rate_hz = 0;
  std::vector<float> stereo;  // L R L R ...
  int64_t frames() const { return static_cast<int64_t>(stereo.size() / 2); }
};
AudioClip load_stereo(const std::string& path, int rate_hz);

}  // namespace vdrum::media
