// The shipped model on a rendered drum pattern (a dev kit, Colombo acoustic): a
// deterministic floor on kick, snare and hi-hat F at 50 ms, and the timing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "audio_file.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

using namespace vdrum::dsp;

namespace {
int group_of_note(int note) {
  switch (note) {
    case 35: case 36: return 0;
    case 37: case 38: case 40: return 1;
    case 42: case 44: case 46: return 2;
    default: return -1;
  }
}
// Greedy one-to-one matching within window_s; returns matches.
int matches(const std::vector<double>& ref, const std::vector<double>& est, double window_s, std::vector<double>* offsets) {
  std::vector<bool> used(est.size(), false);
  int m = 0;
  for (double r : ref) {
    int best = -1;
    for (size_t i = 0; i < est.size(); ++i)
      if (!used[i] && std::abs(est[i] - r) <= window_s && (best < 0 || std::abs(est[i] - r) < std::abs(est[best] - r))) best = int(i);
    if (best >= 0) {
      used[best] = true;
      ++m;
      if (offsets) offsets->push_back(est[best] - r);
    }
  }
  return m;
}
}  // namespace

TEST_CASE("shipped model: kick, snare and hi-hat of a rendered pattern, on time", "[dsp][model]") {
  const std::string model = VDRUM_DETECTOR_MODEL_PATH;
  if (model.empty()) {
    WARN("no model shipped yet");
    return;
  }
  const std::string base = std::string(VDRUM_DSP_TEST_DATA) + "/pattern_colombo";
  const auto audio = tools::read_audio_file(base + ".flac");
  std::vector<std::vector<double>> ref(3), est(3);
  std::ifstream tsv(base + ".tsv");
  for (std::string line; std::getline(tsv, line);) {
    std::istringstream s(line);
    double t;
    int note;
    s >> t >> note;
    const int g = group_of_note(note);
    if (g >= 0 && (ref[g].empty() || t - ref[g].back() > 0.015)) ref[g].push_back(t);
  }
  PercussionDetector det;
  det.load_model(model);
  det.init(audio.sample_rate);
  std::vector<DrumHit> hits(256);
  for (size_t pos = 0; pos < audio.frames(); pos += 256) {
    const uint32_t n = uint32_t(std::min<size_t>(256, audio.frames() - pos));
    const float* in[1] = {audio.channels[0].data() + pos};
    const uint32_t got = det.process(in, 1, n, hits.data(), uint32_t(hits.size()));
    for (uint32_t i = 0; i < got; ++i) {
      const int g = group_of_note(hits[i].note);
      if (g >= 0) est[g].push_back((double(pos + hits[i].frame) - det.latency_frames()) / audio.sample_rate);
    }
  }
  std::vector<double> offsets;
  for (int g = 0; g < 3; ++g) {
    CAPTURE(g, ref[g].size(), est[g].size());
    const int m = matches(ref[g], est[g], 0.05, &offsets);
    const double f = 2.0 * m / double(ref[g].size() + est[g].size());
    // Measured with the shipped model: kick 0.63, snare >= 0.9, hi-hat 0.61 (the model
    // doubles some kicks and hats on this kit). A floor against regressions, not a goal.
    CHECK(f >= (g == 1 ? 0.85 : 0.55));
  }
  std::sort(offsets.begin(), offsets.end());
  REQUIRE_FALSE(offsets.empty());
  CHECK(std::abs(offsets[offsets.size() / 2]) < 0.005);
}
