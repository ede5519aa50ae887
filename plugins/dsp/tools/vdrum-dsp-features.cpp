// vdrum-dsp-features [--feature-version N] IN OUT.f32: the detector's front-end frames of a
// sound file, as raw little-endian float32, BandFrontend::feature_count_for(N) values per hop, in the
// order the plugin computes them. The training script learns on exactly these numbers.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "audio_file.hpp"
#include "vdrum/dsp/band_frontend.hpp"

int main(int argc, char** argv) {
  int version = vdrum::dsp::BandFrontend::kFeatureVersion;
  if (argc == 5 && std::strcmp(argv[1], "--feature-version") == 0) {
    version = std::atoi(argv[2]);
    argv += 2;
    argc -= 2;
  }
  if (argc != 3 || !vdrum::dsp::BandFrontend::supports_feature_version(version)) {
    std::fprintf(stderr, "usage: vdrum-dsp-features [--feature-version 1|2|3] IN OUT.f32\n");
    return 2;
  }
  try {
    const auto audio = vdrum::dsp::tools::read_audio_file(argv[1]);
    vdrum::dsp::BandFrontend fe;
    fe.init(audio.sample_rate, version);
    std::FILE* out = std::fopen(argv[2], "wb");
    if (!out) throw std::runtime_error(std::string(argv[2]) + ": cannot write");
    const size_t ch = std::min<size_t>(2, audio.channels.size());
    size_t frames = 0;
    for (size_t i = 0; i < audio.frames(); ++i) {
      float x = 0.f;
      for (size_t c = 0; c < ch; ++c) x += audio.channels[c][i];
      if (fe.push(x / float(ch))) {
        std::fwrite(fe.features(), sizeof(float), size_t(fe.feature_count()), out);
        ++frames;
      }
    }
    std::fclose(out);
    std::printf("%zu frames %d bands hop %u rate %.0f\n", frames, fe.feature_count(), fe.hop_frames(),
                audio.sample_rate);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vdrum-dsp-features: %s\n", e.what());
    return 1;
  }
  return 0;
}
