#include "audio_file.hpp"

#include <sndfile.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace vdrum::dsp::tools {

std::vector<float> zeroed_samples(size_t count) {
  std::vector<float> v;
  v.reserve(count);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Before the first touch: in 2 MB pages, a song's buffer takes a few page faults, not thousands.
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  const auto data = reinterpret_cast<uintptr_t>(v.data());
  const uintptr_t begin = (data + kHuge - 1) & ~(kHuge - 1), end = (data + count * sizeof(float)) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  v.resize(count);
  return v;
}

AudioFile read_audio_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory");
  if (std::filesystem::file_size(path, ec) == 0) throw std::runtime_error(path + ": empty file");
  SF_INFO info{};
  std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> file(sf_open(path.c_str(), SFM_READ, &info), sf_close);
  if (!file) throw std::runtime_error(path + ": not a sound file libsndfile can read (" + sf_strerror(nullptr) + ")");
  if (info.frames <= 0) throw std::runtime_error(path + ": no audio frames");
  if (info.channels < 1 || info.channels > 2)
    throw std::runtime_error(path + ": " + std::to_string(info.channels) + " channels; only mono and stereo are supported");
  if (info.samplerate < 22050 || info.samplerate > 192000)
    throw std::runtime_error(path + ": sample rate " + std::to_string(info.samplerate) + " Hz outside 22050..192000");

  AudioFile audio;
  audio.sample_rate = info.samplerate;
  audio.channels.resize(size_t(info.channels));
  for (auto& ch : audio.channels) ch = zeroed_samples(size_t(info.frames));
  constexpr sf_count_t kChunk = 65536;
  std::vector<float> interleaved(size_t(kChunk * info.channels));
  sf_count_t done = 0;
  while (done < info.frames) {
    const sf_count_t got = sf_readf_float(file.get(), interleaved.data(), std::min(kChunk, info.frames - done));
    if (got <= 0) break;
    for (sf_count_t f = 0; f < got; ++f)
      for (int c = 0; c < info.channels; ++c)
        audio.channels[size_t(c)][size_t(done + f)] = interleaved[size_t(f * info.channels + c)];
    done += got;
  }
  if (done == 0) throw std::runtime_error(path + ": no audio frames could be decoded");
  for (auto& ch : audio.channels) ch.resize(size_t(done));  // a truncated file: keep what decoded
  return audio;
}

}  // namespace vdrum::dsp::tools
