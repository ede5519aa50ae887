// vdrum-dsp-run IN OUT.tsv [--model FILE] [--block N] [--set SYMBOL VALUE]... [--raw] [--floor F]
// Runs PercussionDetector over a sound file and writes time_s<TAB>note<TAB>velocity, the
// times with the reported latency subtracted (--raw keeps them as the plugin emits them).
// Prints the real-time factor. A development driver; users have vdrum-transcribe.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
#include <string>
#include <vector>

#include "audio_file.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

using namespace vdrum::dsp;

static int param_index(const std::string& symbol) {
  for (int i = 0; i < kGlobalParamCount; ++i)
    if (kGlobalParams[i].symbol == symbol) return i;
  for (int c = 0; c < kDrumClassCount; ++c) {
    if ("enable_" + std::string(kDrumClasses[c].symbol) == symbol) return enable_index(c);
    if ("note_" + std::string(kDrumClasses[c].symbol) == symbol) return note_index(c);
  }
  return -1;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: vdrum-dsp-run IN OUT.tsv [--model FILE] [--block N] [--set SYMBOL VALUE]... [--raw] [--floor F]\n");
    return 2;
  }
  try {
    PercussionDetector det;
    uint32_t block = 256;
    bool raw = false;
    std::vector<std::pair<int, float>> sets;
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--model" && i + 1 < argc) det.load_model(argv[++i]);
      else if (a == "--block" && i + 1 < argc) block = uint32_t(std::max(1, std::atoi(argv[++i])));
      else if (a == "--raw") raw = true;
      else if (a == "--floor" && i + 1 < argc) det.set_candidate_floor(float(std::atof(argv[++i])));
      else if (a == "--set" && i + 2 < argc) {
        const int idx = param_index(argv[i + 1]);
        if (idx < 0) throw std::runtime_error(std::string("unknown parameter ") + argv[i + 1]);
        sets.emplace_back(idx, float(std::atof(argv[i + 2])));
        i += 2;
      } else throw std::runtime_error("bad argument " + a);
    }
    const auto audio = vdrum::dsp::tools::read_audio_file(argv[1]);
    det.init(audio.sample_rate);
    for (auto [idx, v] : sets) det.set_param(idx, v);
    std::FILE* out = std::fopen(argv[2], "w");
    if (!out) throw std::runtime_error(std::string(argv[2]) + ": cannot write");
    const uint32_t ch = uint32_t(std::min<size_t>(2, audio.channels.size()));
    std::vector<DrumHit> hits(1024);
    const double latency = raw ? 0.0 : det.latency_frames();
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    for (size_t pos = 0; pos < audio.frames(); pos += block) {
      const uint32_t n = uint32_t(std::min<size_t>(block, audio.frames() - pos));
      const float* in[2] = {audio.channels[0].data() + pos, audio.channels[ch - 1].data() + pos};
      const uint32_t got = det.process(in, ch, n, hits.data(), uint32_t(hits.size()));
      for (uint32_t h = 0; h < got; ++h)
        std::fprintf(out, "%.6f\t%d\t%d\t%.4f\n", (double(pos + hits[h].frame) - latency) / audio.sample_rate,
                     hits[h].note, hits[h].velocity, double(hits[h].strength));
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu_secs = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    std::fclose(out);
    const double audio_s = double(audio.frames()) / audio.sample_rate;
    std::printf("realtime_factor %.1f cpu_realtime_factor %.1f latency_frames %u dropped %llu\n",
                audio_s / std::max(secs, 1e-9), audio_s / std::max(cpu_secs, 1e-9), det.latency_frames(),
                (unsigned long long)det.dropped_hits());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vdrum-dsp-run: %s\n", e.what());
    return 1;
  }
  return 0;
}
