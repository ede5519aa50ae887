#include "vdrum/media/audio_file.hpp"

#include <cmath>
#include <stdexcept>

#include <sndfile.h>

namespace vdrum::media {
namespace {
struct File {
  SNDFILE* f = nullptr;
  SF_INFO info{};
  explicit File(const std::string& path) {
    f = sf_open(path.c_str(), SFM_READ, &info);
    if (!f) throw std::runtime_error(path + ": cannot read audio: " + sf_strerror(nullptr));
    if (info.frames <= 0 || info.samplerate <= 0 || info.channels <= 0) {
      sf_close(f);
      throw std::runtime_error(path + ": cannot read audio: the file holds no samples");
    }
  }
  ~File() { sf_close(f); }
};
}  // namespace

AudioInfo probe_audio(const std::string& path) {
  File f(path);
  return {f.info.samplerate, f.info.channels, static_cast<int64_t>(f.info.frames)};
}

AudioClip load_stereo(const std::string& path, int rate_hz) {
  File f(path);
  const int ch = f.info.channels;
  std::vector<float> raw(static_cast<size_t>(f.info.frames) * ch);
  const sf_count_t got = sf_readf_float(f.f, raw.data(), f.info.frames);
  std::vector<float> st(static_cast<size_t>(got) * 2);
  for (sf_count_t i = 0; i < got; ++i) {
    const float l = raw[static_cast<size_t>(i) * ch];
    const float r = ch > 1 ? raw[static_cast<size_t>(i) * ch + 1] : l;
    st[static_cast<size_t>(i) * 2] = std::isfinite(l) ? l : 0.0f;
    st[static_cast<size_t>(i) * 2 + 1] = std::isfinite(r) ? r : 0.0f;
  }
  AudioClip clip;
  clip.rate_hz = rate_hz;
  if (rate_hz == f.info.samplerate || got < 2) {
    clip.stereo = std::move(st);
    return clip;
  }
  const double step = static_cast<double>(f.info.samplerate) / rate_hz;
  const auto out_frames = static_cast<size_t>(static_cast<double>(got) / step);
  clip.stereo.resize(out_frames * 2);
  for (size_t i = 0; i < out_frames; ++i) {
    const double x = static_cast<double>(i) * step;
    const auto a = static_cast<size_t>(x);
    const size_t b = std::min(a + 1, static_cast<size_t>(got) - 1);
    const auto u = static_cast<float>(x - static_cast<double>(a));
    for (int c = 0; c < 2; ++c) clip.stereo[i * 2 + c] = st[a * 2 + c] * (1 - u) + st[b * 2 + c] * u;
  }
  return clip;
}

}  // namespace vdrum::media
