#pragma once
// Reading a sound file (anything libsndfile reads) into planar float channels.
#include <cstdint>
#include <string>
#include <vector>

namespace vdrum::dsp::tools {

struct AudioFile {
  double sample_rate = 0.0;
  std::vector<std::vector<float>> channels;  // 1 or 2, each the same length
  size_t frames() const { return channels.empty() ? 0 : channels[0].size(); }
};

// `count` zero samples, in 2 MB pages where the system allows (Linux's madvise): a long file's
// buffers are tens of MB, and their first touch page by page costs more than decoding them.
std::vector<float> zeroed_samples(size_t count);

// Throws std::runtime_error with a one-line reason: missing file, not audio, no frames,
// a channel count other than 1 or 2, a sample rate outside 22050..192000.
AudioFile read_audio_file(const std::string& path);

}  // namespace vdrum::dsp::tools
