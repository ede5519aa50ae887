#include <catch2/catch.hpp>

#include <string>

#include "vdrum/dsp/onset_network.hpp"

using vdrum::dsp::OnsetNetwork;

namespace {
// A model file's header, up to its velocity bands.
std::string model_head(int lookahead, int version = 1, int feature_version = 1, int bands = 48) {
  return "vdrum-onset-net " + std::to_string(version) + "\nfeature_version " + std::to_string(feature_version) + "\nbands " +
         std::to_string(bands) + "\nclasses 10\nlookahead " + std::to_string(lookahead) +
         "\nfloor_db -80\nonset_offset_hops 0.5\n"
         "thresholds_drum_bus 0.5 0.5 0.5 0.5 0.5\nthresholds_full_mix 0.5 0.5 0.5 0.5 0.5\n"
         "velocity_bands 0 1 2 31 32 47 32 47 32 47 0 12 0 12 0 10 25 47 25 47\n";
}
}  // namespace

TEST_CASE("model parser gives clear errors", "[dsp]") {
  OnsetNetwork net;
  CHECK_THROWS_WITH(net.parse("", "m"), Catch::Contains("m: line 1: unexpected end of file"));
  CHECK_THROWS_WITH(net.parse("something else", "m"), Catch::Contains("expected 'vdrum-onset-net'"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 7", "m"), Catch::Contains("unsupported format version"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 1\nfeature_version 1\nbands 12", "m"), Catch::Contains("line 3: band count"));
  CHECK_THROWS_AS(net.load("/nonexistent/model.txt"), std::runtime_error);
  CHECK_THROWS_WITH(net.load(VDRUM_DSP_TEST_DATA), Catch::Contains("not a file"));
  // Numbers are decimal, whatever the locale; a leading plus is allowed, a hexadecimal float is not.
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net +1\nfeature_version 1e0\nbands 12", "m"), Catch::Contains("line 3: band count"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 0x1", "m"), Catch::Contains("not a finite number: '0x1'"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 1e999", "m"), Catch::Contains("not a finite number: '1e999'"));
  const std::string head = model_head(2);
  CHECK_THROWS_WITH(net.parse(head + "min_rise_db 0 0 0 0 0 0 0 0 0 99\n", "m"), Catch::Contains("line 11: min_rise_db must be in -100..60"));
  // A weight must be a finite float: 1e300 is a finite double and would be an infinite weight.
  CHECK_THROWS_WITH(net.parse(head + "min_rise_db 0 0 0 0 0 0 0 0 0 1e300\n", "m"), Catch::Contains("line 11: not a finite float"));
  CHECK_THROWS_WITH(net.parse(head + "min_rise_db 0 0 0\nnorm_mean", "m"), Catch::Contains("not a finite number: 'norm_mean'"));
  CHECK_THROWS_WITH(net.parse(head + "min_rise 0\n", "m"), Catch::Contains("expected 'norm_mean', got 'min_rise'"));
  CHECK_THROWS_WITH(net.parse(head + "picker top\n", "m"), Catch::Contains("line 11: picker must be 'peak' or 'rise', got 'top'"));
  CHECK_THROWS_WITH(net.parse(head + "picker rise\nclass_weights 1 1 1 1 1 1 1 1 1 0\n", "m"),
                    Catch::Contains("line 12: class_weights must be in 0.01..100"));
  CHECK_THROWS_WITH(net.parse(head + "class_weights 1 1 1 500 1 1 1 1 1 1\n", "m"), Catch::Contains("class_weights must be in 0.01..100"));
  CHECK_THROWS_WITH(net.parse(head + "class_weights 1 1\nnorm_mean", "m"), Catch::Contains("not a finite number: 'norm_mean'"));
  CHECK_FALSE(net.loaded());
}

#include <cmath>
#include <fstream>

#include "vdrum/dsp/band_frontend.hpp"

namespace {
// The model's C++ activations against torch's on the example stored with it.
void check_against_torch(const std::string& model, const std::string& example) {
  OnsetNetwork net;
  net.load(model);
  std::ifstream f(std::string(VDRUM_DSP_TEST_DATA) + "/" + example);
  REQUIRE(f);
  int frames = 0;
  f >> frames;
  REQUIRE(frames > 10);
  const int kBands = net.input_count();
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
}  // namespace

TEST_CASE("C++ inference of the shipped model matches torch on a stored example", "[dsp]") {
  if (std::string(VDRUM_DETECTOR_MODEL_PATH).empty()) {
    WARN("no model shipped yet");
    return;
  }
  check_against_torch(VDRUM_DETECTOR_MODEL_PATH, "net_example.txt");
}

TEST_CASE("C++ inference of the offline model matches torch on a stored example", "[dsp]") {
  if (std::string(VDRUM_DETECTOR_OFFLINE_MODEL_PATH).empty()) {
    WARN("no offline model shipped yet");
    return;
  }
  check_against_torch(VDRUM_DETECTOR_OFFLINE_MODEL_PATH, "net_example_offline.txt");
  OnsetNetwork net;
  net.load(VDRUM_DETECTOR_OFFLINE_MODEL_PATH);
  CHECK(net.lookahead_frames() > 2);  // what makes it an offline model
}

TEST_CASE("model parser: a look-ahead beyond the limit or the network's reach is refused", "[dsp]") {
  auto model = [](int lookahead, int kernel) {
    std::string m = model_head(lookahead) + "norm_mean";
    for (int i = 0; i < 48; ++i) m += " 0";
    m += "\nnorm_scale";
    for (int i = 0; i < 48; ++i) m += " 1";
    m += "\nlayers 1\nconv 48 10 " + std::to_string(kernel) + " 1 sigmoid\n";
    for (int o = 0; o < 10; ++o) {
      for (int i = 0; i < 48 * kernel; ++i) m += "0 ";
      m += "\n";
    }
    for (int o = 0; o < 10; ++o) m += "0 ";
    return m + "\nend\n";
  };
  OnsetNetwork net;
  CHECK_NOTHROW(net.parse(model(2, 3), "m"));
  CHECK(net.lookahead_frames() == 2);
  CHECK_NOTHROW(net.parse(model(OnsetNetwork::kMaxLookaheadFrames, OnsetNetwork::kMaxLookaheadFrames + 1), "m"));
  CHECK(net.lookahead_frames() == OnsetNetwork::kMaxLookaheadFrames);
  CHECK_THROWS_WITH(net.parse(model(3, 3), "m"), Catch::Contains("lookahead is longer than the network's reach"));
  CHECK_THROWS_WITH(net.parse(model(OnsetNetwork::kMaxLookaheadFrames + 1, 30), "m"), Catch::Contains("line 5: expected an integer in 0.." + std::to_string(OnsetNetwork::kMaxLookaheadFrames)));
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

namespace {
// One network: a single sigmoid layer whose weights follow from `seed`.
std::string member_text(int seed, int kernel = 2, int bands = 48) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<float> w(-0.05f, 0.05f);
  std::string m = "norm_mean";
  for (int i = 0; i < bands; ++i) m += " -40";
  m += "\nnorm_scale";
  for (int i = 0; i < bands; ++i) m += " 0.05";
  m += "\nlayers 1\nconv " + std::to_string(bands) + " 10 " + std::to_string(kernel) + " 1 sigmoid\n";
  for (int o = 0; o < 10; ++o) {
    for (int i = 0; i < bands * kernel; ++i) m += std::to_string(w(rng)) + " ";
    m += "\n";
  }
  for (int o = 0; o < 10; ++o) m += std::to_string(w(rng)) + " ";
  return m + "\n";
}
}  // namespace

TEST_CASE("an ensemble model gives the mean of its networks' activations", "[dsp]") {
  OnsetNetwork a, b, both;
  a.parse(model_head(1) + member_text(1) + "end\n", "a");
  b.parse(model_head(1) + member_text(2) + "end\n", "b");
  both.parse(model_head(1, 2) + "members 2\n" + member_text(1) + member_text(2) + "end\n", "both");
  CHECK(both.member_count() == 2);
  CHECK(a.member_count() == 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> db(-100.f, 0.f);
  std::array<float, 48> x{};
  std::array<float, vdrum::dsp::kDrumClassCount> pa{}, pb{}, pe{};
  float worst = 0.f, spread = 0.f;
  for (int t = 0; t < 200; ++t) {
    for (auto& v : x) v = db(rng);
    a.step(x.data(), pa.data());
    b.step(x.data(), pb.data());
    both.step(x.data(), pe.data());
    for (int c = 0; c < vdrum::dsp::kDrumClassCount; ++c) {
      worst = std::max(worst, std::abs(pe[c] - 0.5f * (pa[c] + pb[c])));
      spread = std::max(spread, std::abs(pa[c] - pb[c]));
    }
  }
  CHECK(worst < 1e-6f);
  CHECK(spread > 0.01f);  // the two networks differ, so the mean is not either one
  both.reset();
  a.reset();
  b.reset();
  both.step(x.data(), pe.data());
  a.step(x.data(), pa.data());
  b.step(x.data(), pb.data());
  CHECK(std::abs(pe[0] - 0.5f * (pa[0] + pb[0])) < 1e-6f);  // reset() starts every member afresh
}

TEST_CASE("model parser: class weights are optional, 1 without them", "[dsp]") {
  OnsetNetwork plain, weighed;
  plain.parse(model_head(1) + member_text(1) + "end\n", "plain");
  weighed.parse(model_head(1) + "picker rise\nclass_weights 1 1 1 1.4 2 1 1 1 1 0.5\n" + member_text(1) + "end\n", "weighed");
  for (int c = 0; c < vdrum::dsp::kDrumClassCount; ++c) CHECK(plain.class_weight(c) == 1.f);
  CHECK(weighed.class_weight(int(vdrum::dsp::DrumClass::HiHatOpen)) == Approx(1.4f));
  CHECK(weighed.class_weight(int(vdrum::dsp::DrumClass::Ride)) == Approx(0.5f));
  CHECK(weighed.picker() == OnsetNetwork::Picker::Rise);
}

TEST_CASE("model parser: the kick's low-passed rise gate is optional, and its span checked", "[dsp]") {
  OnsetNetwork plain, lowpass, net;
  plain.parse(model_head(1) + member_text(1) + "end\n", "plain");
  lowpass.parse(model_head(1) + "class_weights 1 1 1 1 1 1 1 1 1 1\nkick_rise_lowpass_ms 30\n" + member_text(1) + "end\n", "lp");
  CHECK(plain.kick_rise_lowpass_ms() == 0.f);
  CHECK(lowpass.kick_rise_lowpass_ms() == 30.f);
  CHECK_THROWS_WITH(net.parse(model_head(1) + "kick_rise_lowpass_ms 5\n" + member_text(1) + "end\n", "m"),
                    Catch::Contains("kick_rise_lowpass_ms must be in 10..100"));
  CHECK_THROWS_WITH(net.parse(model_head(1) + "kick_rise_lowpass_ms 1e9\n" + member_text(1) + "end\n", "m"),
                    Catch::Contains("kick_rise_lowpass_ms must be in 10..100"));
}

TEST_CASE("model parser: an ensemble's member count is checked", "[dsp]") {
  OnsetNetwork net;
  const std::string one = member_text(1);
  CHECK_THROWS_WITH(net.parse(model_head(1, 2) + one + "end\n", "m"), Catch::Contains("expected 'members', got 'norm_mean'"));
  CHECK_THROWS_WITH(net.parse(model_head(1, 2) + "members 0\n" + one + "end\n", "m"), Catch::Contains("line 11: expected an integer in 1..8"));
  CHECK_THROWS_WITH(net.parse(model_head(1, 2) + "members 9\n" + one + "end\n", "m"), Catch::Contains("expected an integer in 1..8"));
  CHECK_THROWS_WITH(net.parse(model_head(1, 2) + "members 2\n" + one + "end\n", "m"), Catch::Contains("expected 'norm_mean', got 'end'"));
  CHECK_THROWS_WITH(net.parse(model_head(1, 1) + "members 1\n" + one + "end\n", "m"), Catch::Contains("expected 'norm_mean', got 'members'"));
  // A layer bigger than what the file can hold is refused before it is allocated.
  const std::string huge = one.substr(0, one.find("layers")) + "layers 1\nconv 48 4096 64 1 sigmoid\n0 0 0\n";
  CHECK_THROWS_WITH(net.parse(model_head(1) + huge, "m"), Catch::Contains("file too short for the layer's weights"));
  CHECK_FALSE(net.loaded());
  CHECK_NOTHROW(net.parse(model_head(1, 2) + "members 1\n" + one + "end\n", "m"));
  CHECK(net.member_count() == 1);
}

TEST_CASE("reset() gives what a freshly loaded model gives, bit for bit", "[dsp]") {
  OnsetNetwork fresh, used;
  // Kernels 3 and 2: rings of 4 and 2 frames, settled over 3 frames, so the rings do not end
  // where they began.
  const std::string text = model_head(1, 2) + "members 2\n" + member_text(3, 3) + member_text(4) + "end\n";
  fresh.parse(text, "m");
  used.parse(text, "m");
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> db(-100.f, 0.f);
  std::array<float, 48> x{};
  std::array<float, vdrum::dsp::kDrumClassCount> a{}, b{};
  for (int t = 0; t < 37; ++t) {  // leave the rings somewhere else
    for (auto& v : x) v = db(rng);
    used.step(x.data(), b.data());
  }
  used.reset();
  int differing = 0;
  for (int t = 0; t < 50; ++t) {
    for (auto& v : x) v = db(rng);
    fresh.step(x.data(), a.data());
    used.step(x.data(), b.data());
    differing += a != b;
  }
  CHECK(differing == 0);
}

TEST_CASE("model parser: a model of feature version 2 reads the long window's bands too", "[dsp]") {
  using vdrum::dsp::BandFrontend;
  const int wide = BandFrontend::feature_count_for(BandFrontend::kLongWindowFeatureVersion);
  OnsetNetwork net;
  net.parse(model_head(1, 1, 2, wide) + member_text(3, 2, wide) + "end\n", "v2");
  CHECK(net.feature_version() == 2);
  CHECK(net.input_count() == wide);
  // Its output moves with the last input band, which a 48-band network would never read.
  std::vector<float> x(size_t(wide), -40.f);
  std::array<float, vdrum::dsp::kDrumClassCount> quiet{}, loud{};
  net.step(x.data(), quiet.data());
  net.reset();
  x.back() = 0.f;
  net.step(x.data(), loud.data());
  float moved = 0.f;
  for (int c = 0; c < vdrum::dsp::kDrumClassCount; ++c) moved = std::max(moved, std::abs(loud[c] - quiet[c]));
  CHECK(moved > 1e-4f);
  // The band count must be the version's; velocity bands stay among the short window's 48.
  CHECK_THROWS_WITH(net.parse(model_head(1, 1, 2, 48) + member_text(3) + "end\n", "m"), Catch::Contains("line 3: band count"));
  CHECK_THROWS_WITH(net.parse(model_head(1, 1, 1, wide) + member_text(3, 2, wide) + "end\n", "m"), Catch::Contains("line 3: band count"));
  CHECK_THROWS_WITH(net.parse(model_head(1, 1, BandFrontend::kShortHopFeatureVersion + 1, wide), "m"),
                    Catch::Contains("line 2: model was trained on other features"));
  // Version 3 is version 1's bands at a shorter hop: 48 of them.
  CHECK_THROWS_WITH(net.parse(model_head(1, 1, 3, wide) + member_text(3, 2, wide) + "end\n", "m"), Catch::Contains("line 3: band count"));
  net.parse(model_head(1, 1, 3, 48) + member_text(3) + "end\n", "v3");
  CHECK(net.feature_version() == 3);
  std::string head = model_head(1, 1, 2, wide);
  head.replace(head.find("25 47\n"), 6, "25 60\n");
  CHECK_THROWS_WITH(net.parse(head + member_text(3, 2, wide) + "end\n", "m"), Catch::Contains("expected an integer in 25..47"));
}

namespace {
// A member of three layers whose widths take every block size of the convolution (61 = 48 + 8
// + 5 one by one, 40 = 32 + 8) and dilations that reach back several frames.
std::string deep_member_text(int seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<float> w(-0.2f, 0.2f);
  std::string m = "norm_mean";
  for (int i = 0; i < 48; ++i) m += " -40";
  m += "\nnorm_scale";
  for (int i = 0; i < 48; ++i) m += " 0.05";
  m += "\nlayers 3\n";
  const int shapes[3][4] = {{48, 61, 3, 2}, {61, 40, 2, 4}, {40, 10, 1, 1}};
  for (const auto& sh : shapes) {
    m += "conv " + std::to_string(sh[0]) + " " + std::to_string(sh[1]) + " " + std::to_string(sh[2]) + " " + std::to_string(sh[3]) +
         (sh[1] == 10 ? " sigmoid\n" : " relu\n");
    for (int i = 0; i < sh[0] * sh[1] * sh[2]; ++i) m += std::to_string(w(rng)) + " ";
    for (int o = 0; o < sh[1]; ++o) m += std::to_string(w(rng)) + " ";
    m += "\n";
  }
  return m;
}
}  // namespace

TEST_CASE("two steps at once give what two steps give, bit for bit", "[dsp]") {
  // The kernel written for AVX2 (where the CPU has it) and the portable one.
  const bool portable = GENERATE(false, true);
  OnsetNetwork::use_portable_kernels(portable);
  std::vector<std::string> models = {model_head(2, 2) + "members 2\n" + deep_member_text(1) + deep_member_text(2) + "end\n"};
  std::vector<std::string> files;
  if (!std::string(VDRUM_DETECTOR_OFFLINE_MODEL_PATH).empty()) files.push_back(VDRUM_DETECTOR_OFFLINE_MODEL_PATH);
  for (size_t m = 0; m < models.size() + files.size(); ++m) {
    OnsetNetwork one_by_one, in_twos;
    if (m < models.size()) {
      one_by_one.parse(models[m], "deep");
      in_twos.parse(models[m], "deep");
    } else {
      one_by_one.load(files[m - models.size()]);
      in_twos.load(files[m - models.size()]);
    }
    const int bands = one_by_one.input_count();
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> db(-100.f, 0.f);
    constexpr int kFrames = 300;
    std::vector<float> x(size_t(kFrames) * bands);
    for (auto& v : x) v = db(rng);
    std::vector<float> a(size_t(kFrames) * vdrum::dsp::kDrumClassCount), b(a.size());
    constexpr int C = vdrum::dsp::kDrumClassCount;
    for (int t = 0; t < kFrames; ++t) one_by_one.step(x.data() + size_t(t) * bands, a.data() + size_t(t) * C);
    // Twos and ones mixed, as the detector groups frames by block.
    for (int t = 0; t < kFrames;) {
      if (t % 7 != 3 && t + 1 < kFrames) {
        in_twos.step_two(x.data() + size_t(t) * bands, x.data() + size_t(t + 1) * bands, b.data() + size_t(t) * C, b.data() + size_t(t + 1) * C);
        t += 2;
      } else {
        in_twos.step(x.data() + size_t(t) * bands, b.data() + size_t(t) * C);
        ++t;
      }
    }
    CHECK(a == b);
    CHECK(*std::max_element(a.begin(), a.end()) > *std::min_element(a.begin(), a.end()) + 0.05f);  // the outputs vary
  }
  OnsetNetwork::use_portable_kernels(false);
}
