#pragma once
// Reads a whole sound file (anything libsndfile reads) as planar float channels.
#include <string>
#include <vector>

namespace vdrum::dsp::tools {

struct AudioFile {
  double sample_rate = 0.0;
  std::vector<std::vector<float>> channels;
  size_t frames() const { return channels.empty() ? 0 : channels[0].size(); }
};

// Throws std::runtime_error with a one-line message.
AudioFile read_audio_file(const std::string& path);

}  // namespace vdrum::dsp::tools
