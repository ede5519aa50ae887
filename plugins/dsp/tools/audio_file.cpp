#include "audio_file.hpp"

#include <sndfile.h>

#include <stdexcept>

namespace vdrum::dsp::tools {

AudioFile read_audio_file(const std::string& path) {
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (!f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
  if (info.channels < 1 || info.frames < 0) {
    sf_close(f);
    throw std::runtime_error(path + ": no audio channels");
  }
  std::vector<float> interleaved(size_t(info.frames) * info.channels);
  const sf_count_t got = sf_readf_float(f, interleaved.data(), info.frames);
  sf_close(f);
  AudioFile a;
  a.sample_rate = info.samplerate;
  a.channels.assign(info.channels, std::vector<float>(size_t(got)));
  for (sf_count_t i = 0; i < got; ++i)
    for (int c = 0; c < info.channels; ++c) a.channels[c][i] = interleaved[size_t(i) * info.channels + c];
  return a;
}

}  // namespace vdrum::dsp::tools
