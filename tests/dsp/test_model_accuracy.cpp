// The shipped model on rendered drum patterns (a dev kit, Colombo acoustic): a deterministic
// floor on kick, snare and hi-hat F at 50 ms, and the timing.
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
// (time_s with the latency compensated, note) of every hit the detector finds with this model.
std::vector<std::pair<double, int>> detect(const std::string& model, const tools::AudioFile& audio) {
  PercussionDetector det;
  det.load_model(model);
  det.init(audio.sample_rate);
  std::vector<DrumHit> hits(256);
  std::vector<std::pair<double, int>> out;
  for (size_t pos = 0; pos < audio.frames(); pos += 256) {
    const uint32_t n = uint32_t(std::min<size_t>(256, audio.frames() - pos));
    const float* in[1] = {audio.channels[0].data() + pos};
    const uint32_t got = det.process(in, 1, n, hits.data(), uint32_t(hits.size()));
    for (uint32_t i = 0; i < got; ++i)
      out.emplace_back((double(pos + hits[i].frame) - det.latency_frames()) / audio.sample_rate, hits[i].note);
  }
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("shipped model: kick, snare and hi-hat of two rendered patterns, on time", "[dsp][model]") {
  const std::string model = VDRUM_DETECTOR_MODEL_PATH;
  if (model.empty()) {
    WARN("no model shipped yet");
    return;
  }
  // Hits of each group summed over both: the 10 s pattern has 7 snares, where one hit moves F by
  // 0.07; the 23 s groove (render_patterns.py's, its seed 20261224, the first of that seed's
  // Colombo parts without a ride) has 48.
  std::vector<int> matched(3, 0), refs(3, 0), ests(3, 0);
  std::vector<double> offsets;
  for (const char* name : {"pattern_colombo", "groove_colombo"}) {
    const std::string base = std::string(VDRUM_DSP_TEST_DATA) + "/" + name;
    const auto audio = tools::read_audio_file(base + ".flac");
    std::vector<std::vector<double>> ref(3), est(3);
    std::ifstream tsv(base + ".tsv");
    REQUIRE(tsv);
    for (std::string line; std::getline(tsv, line);) {
      std::istringstream s(line);
      double t;
      int note;
      s >> t >> note;
      const int g = group_of_note(note);
      if (g >= 0 && (ref[g].empty() || t - ref[g].back() > 0.015)) ref[g].push_back(t);
    }
    for (const auto& [t, note] : detect(model, audio)) {
      const int g = group_of_note(note);
      if (g >= 0) est[g].push_back(t);
    }
    for (int g = 0; g < 3; ++g) {
      matched[g] += matches(ref[g], est[g], 0.05, &offsets);
      refs[g] += int(ref[g].size());
      ests[g] += int(est[g].size());
    }
  }
  for (int g = 0; g < 3; ++g) {
    CAPTURE(g, refs[g], ests[g], matched[g]);
    const double f = 2.0 * matched[g] / double(refs[g] + ests[g]);
    CAPTURE(f);
    // Measured, both patterns summed: the shipped model (since 2026-12-24) kick 0.84, snare
    // 0.85, hi-hat 0.81; the one before it 0.83, 0.83, 0.82. On the 10 s pattern alone (the
    // test's only material before 2026-12-24) the one before had 0.85, 0.92, 0.75 and today's
    // snare 0.77. A floor against regressions, not a goal.
    CHECK(f >= (g == 0 ? 0.80 : g == 1 ? 0.80 : 0.78));
  }
  std::sort(offsets.begin(), offsets.end());
  REQUIRE_FALSE(offsets.empty());
  CHECK(std::abs(offsets[offsets.size() / 2]) < 0.005);
}

TEST_CASE("the rise gate drops the kicks that add no low end, and nothing else", "[dsp][model]") {
  const std::string model = VDRUM_DETECTOR_MODEL_PATH;
  if (model.empty()) return;
  const auto audio = tools::read_audio_file(std::string(VDRUM_DSP_TEST_DATA) + "/pattern_colombo.flac");
  // The shipped model's own text, with the kick's gate set: off, and absurdly strict.
  std::string text = read_text(model);
  const size_t at = text.find("\nmin_rise_db ");
  REQUIRE(at != std::string::npos);
  const size_t end = text.find('\n', at + 1);
  auto with_kick_gate = [&](const char* kick_db) {
    const std::string path = std::string(VDRUM_DSP_TEST_OUT_DIR) + "/gate_" + kick_db + ".txt";
    std::ofstream(path) << text.substr(0, at) << "\nmin_rise_db " << kick_db << " -100 -100 -100 -100 -100 -100 -100 -100 -100"
                        << text.substr(end);
    return path;
  };
  auto count = [](const std::vector<std::pair<double, int>>& hits, bool kicks) {
    return std::count_if(hits.begin(), hits.end(), [&](const auto& h) { return (h.second == 36) == kicks; });
  };
  const auto off = detect(with_kick_gate("-100"), audio), strict = detect(with_kick_gate("60"), audio);
  CAPTURE(count(off, true), count(strict, true));
  CHECK(count(off, true) >= 12);  // of 16
  // Kicks rarely rise 60 dB over the frames before them: only out of near-silence.
  CHECK(count(strict, true) < count(off, true) / 2);
  CHECK(count(strict, false) == count(off, false));
}
