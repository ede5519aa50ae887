// network_step_bench [--portable] [IN.flac]: where the detector's time goes, stage by stage, with no host
// and no file decoding in the figures. For each shipped model: the front end's time per hop
// (BandFrontend::push over the audio) and the network's per step (OnsetNetwork::step over the
// features the front end made, then step_two two frames at a time, as the detector runs it),
// each the best of 7 runs, in microseconds, and as a multiple of real time at the file's rate.
// Without a file: a synthetic beat (tests/dsp/synth_drums.hpp), 60 s at 44.1 kHz. Also prints a
// checksum of the activations, so that two builds can be shown to compute the same thing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "audio_file.hpp"
#include "synth_drums.hpp"
#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/onset_network.hpp"

using namespace vdrum::dsp;

namespace {
constexpr int kRuns = 7;

template <typename F>
double best_seconds(F&& run) {
  double best = 1e30;
  for (int r = 0; r < kRuns; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<float> mono;
    double rate = 44100.0;
    if (argc > 1 && std::string(argv[1]) == "--portable") {  // step_two() without its AVX2 kernel
      OnsetNetwork::use_portable_kernels(true);
      --argc;
      ++argv;
    }
    if (argc > 1) {
      const auto audio = tools::read_audio_file(argv[1]);
      rate = audio.sample_rate;
      mono.assign(audio.frames(), 0.f);
      for (const auto& ch : audio.channels)
        for (size_t i = 0; i < mono.size(); ++i) mono[i] += ch[i] / float(audio.channels.size());
    } else {
      const auto frames = int64_t(60 * rate);
      mono = test::render(test::simple_beat(rate, 120.0, 30, int64_t(0.1 * rate)), rate, frames);
    }
    const double seconds = double(mono.size()) / rate;
    std::printf("%.1f s of audio at %.0f Hz, best of %d runs\n", seconds, rate, kRuns);
    std::printf("%-24s %5s %10s %9s %10s %9s %10s %9s %12s\n", "model", "hop", "front us", "front x", "net us", "net x", "twos us",
                "twos x", "checksum");
    for (const char* path : {VDRUM_DETECTOR_MODEL_PATH, VDRUM_DETECTOR_CONFIRM_MODEL_PATH, VDRUM_DETECTOR_OFFLINE_MODEL_PATH}) {
      if (std::string(path).empty()) continue;
      OnsetNetwork net;
      net.load(path);
      BandFrontend frontend;
      frontend.init(rate, net.feature_version());
      const int width = frontend.feature_count();
      std::vector<float> features;
      const double front_s = best_seconds([&] {
        features.clear();
        frontend.reset();
        for (const float x : mono)
          if (frontend.push(x)) features.insert(features.end(), frontend.features(), frontend.features() + width);
      });
      const size_t hops = features.size() / size_t(width);
      std::vector<float> out(hops * kDrumClassCount);
      const double net_s = best_seconds([&] {
        net.reset();
        for (size_t h = 0; h < hops; ++h) net.step(features.data() + h * size_t(width), out.data() + h * kDrumClassCount);
      });
      double checksum = 0.0;
      for (size_t i = 0; i < out.size(); ++i) checksum += double(out[i]) * double(1 + i % 7);
      std::vector<float> out_two(out.size());
      const double two_s = best_seconds([&] {
        net.reset();
        size_t h = 0;
        for (; h + 2 <= hops; h += 2)
          net.step_two(features.data() + h * size_t(width), features.data() + (h + 1) * size_t(width), out_two.data() + h * kDrumClassCount,
                       out_two.data() + (h + 1) * kDrumClassCount);
        for (; h < hops; ++h) net.step(features.data() + h * size_t(width), out_two.data() + h * kDrumClassCount);
      });
      if (out_two != out) throw std::runtime_error(std::string(path) + ": step_two() differs from step()");
      const std::string name = std::string(path).substr(std::string(path).find_last_of('/') + 1);
      std::printf("%-24s %5d %10.2f %9.0f %10.2f %9.0f %10.2f %9.0f %12.6f\n", name.c_str(), int(frontend.hop_frames()),
                  1e6 * front_s / double(hops), seconds / front_s, 1e6 * net_s / double(hops), seconds / net_s, 1e6 * two_s / double(hops),
                  seconds / two_s, checksum);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "network_step_bench: %s\n", e.what());
    return 1;
  }
}
