#include <catch2/catch.hpp>

#include "vdrum/dsp/onset_network.hpp"

using vdrum::dsp::OnsetNetwork;

TEST_CASE("model parser gives clear errors", "[dsp]") {
  OnsetNetwork net;
  CHECK_THROWS_WITH(net.parse("", "m"), Catch::Contains("m: line 1: unexpected end of file"));
  CHECK_THROWS_WITH(net.parse("something else", "m"), Catch::Contains("expected 'vdrum-onset-net'"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 7", "m"), Catch::Contains("unsupported format version"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 1\nfeature_version 1\nbands 12", "m"), Catch::Contains("line 3: band count"));
  CHECK_THROWS_AS(net.load("/nonexistent/model.txt"), std::runtime_error);
  const std::string head =
      "vdrum-onset-net 1\nfeature_version 1\nbands 48\nclasses 10\nlookahead 2\nfloor_db -80\nonset_offset_hops 0.5\n"
      "thresholds_drum_bus 0.5 0.5 0.5 0.5 0.5\nthresholds_full_mix 0.5 0.5 0.5 0.5 0.5\n"
      "velocity_bands 0 1 2 31 32 47 32 47 32 47 0 12 0 12 0 10 25 47 25 47\n";
  CHECK_THROWS_WITH(net.parse(head + "min_rise_db 0 0 0 0 0 0 0 0 0 99\n", "m"), Catch::Contains("line 11: min_rise_db must be in -100..60"));
  CHECK_THROWS_WITH(net.parse(head + "min_rise_db 0 0 0\nnorm_mean", "m"), Catch::Contains("not a finite number: 'norm_mean'"));
  CHECK_THROWS_WITH(net.parse(head + "min_rise 0\n", "m"), Catch::Contains("expected 'norm_mean', got 'min_rise'"));
  CHECK_FALSE(net.loaded());
}

#include <cmath>
#include <fstream>

#include "vdrum/dsp/band_frontend.hpp"

TEST_CASE("C++ inference of the shipped model matches torch on a stored example", "[dsp]") {
  const std::string model = VDRUM_DETECTOR_MODEL_PATH;
  if (model.empty()) {
    WARN("no model shipped yet");
    return;
  }
  OnsetNetwork net;
  net.load(model);
  std::ifstream f(std::string(VDRUM_DSP_TEST_DATA) + "/net_example.txt");
  REQUIRE(f);
  int frames = 0;
  f >> frames;
  REQUIRE(frames > 10);
  constexpr int kBands = vdrum::dsp::BandFrontend::kBandCount;
  std::vector<float> x(size_t(frames) * kBands), want(size_t(frames) * vdrum::dsp::kDrumClassCount);
  for (auto& v : x) f >> v;
  for (auto& v : want) f >> v;
  REQUIRE(f);
  float worst = 0.f, peak = 0.f;
  std::array<float, vdrum::dsp::kDrumClassCount> got{};
  for (int t = 0; t < frames; ++t) {
    net.step(x.data() + size_t(t) * kBands, got.data());
    for (int c = 0; c < vdrum::dsp::kDrumClassCount; ++c) {
      const float w = want[size_t(t) * vdrum::dsp::kDrumClassCount + c];
      worst = std::max(worst, std::abs(got[c] - w));
      peak = std::max(peak, w);
    }
  }
  CHECK(worst < 1e-4f);
  CHECK(peak > 0.5f);  // the example holds real hits, not only silence
}

#include <random>
#include <sstream>

TEST_CASE("model parser survives truncated and corrupted files", "[dsp]") {
  const std::string model = VDRUM_DETECTOR_MODEL_PATH;
  if (model.empty()) return;
  std::ifstream f(model, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  const std::string text = s.str();
  REQUIRE(text.size() > 1000);
  std::mt19937 rng(11);
  int rejected = 0;
  for (int i = 0; i < 60; ++i) {
    std::string bad = text;
    if (i % 2 == 0) {
      bad.resize(std::uniform_int_distribution<size_t>(0, text.size() - 1)(rng));
    } else {
      // Corrupt a few bytes of the header and the first weights.
      for (int k = 0; k < 4; ++k)
        bad[std::uniform_int_distribution<size_t>(0, 3000)(rng)] = char(std::uniform_int_distribution<int>(0, 255)(rng));
    }
    OnsetNetwork net;
    try {
      net.parse(bad, "m");
    } catch (const std::runtime_error& e) {
      ++rejected;
      CHECK(std::string(e.what()).rfind("m: line ", 0) == 0);
    }
  }
  CHECK(rejected >= 30);  // every truncation is an error
}
