// vdrum-dsp-features IN OUT.f32: the detector's front-end frames of a sound file, as raw
// little-endian float32, BandFrontend::kBandCount values per hop, in the order the plugin
// computes them. The training script learns on exactly these numbers.
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "audio_file.hpp"
#include "vdrum/dsp/band_frontend.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: vdrum-dsp-features IN OUT.f32\n");
    return 2;
  }
  try {
    const auto audio = vdrum::dsp::tools::read_audio_file(argv[1]);
    vdrum::dsp::BandFrontend fe;
    fe.init(audio.sample_rate);
    std::FILE* out = std::fopen(argv[2], "wb");
    if (!out) throw std::runtime_error(std::string(argv[2]) + ": cannot write");
    const size_t ch = std::min<size_t>(2, audio.channels.size());
    size_t frames = 0;
    for (size_t i = 0; i < audio.frames(); ++i) {
      float x = 0.f;
      for (size_t c = 0; c < ch; ++c) x += audio.channels[c][i];
      if (fe.push(x / float(ch))) {
        std::fwrite(fe.bands_db(), sizeof(float), vdrum::dsp::BandFrontend::kBandCount, out);
        ++frames;
      }
    }
    std::fclose(out);
    std::printf("%zu frames %d bands hop %u rate %.0f\n", frames, vdrum::dsp::BandFrontend::kBandCount, fe.hop_frames(),
                audio.sample_rate);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vdrum-dsp-features: %s\n", e.what());
    return 1;
  }
  return 0;
}
