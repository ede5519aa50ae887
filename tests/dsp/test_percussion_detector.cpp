// PercussionDetector behaviour: block-size independence, latency, bad input, silence,
// sample rates and parameters, on synthetic drums (baseline) and with the shipped model.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "audio_file.hpp"
#include "detector_run.hpp"
#include "synth_drums.hpp"
#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/kick_profile.hpp"
#include "vdrum/dsp/onset_network.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

using namespace vdrum::dsp;
using vdrum::dsp::test::AbsHit;
using vdrum::dsp::test::check_any_block_size;
using vdrum::dsp::test::edited_model;
using vdrum::dsp::test::mono_of;
using vdrum::dsp::test::PlacedHit;
using vdrum::dsp::test::run;
using vdrum::dsp::test::run_fixed;

namespace {

bool model_available() {
  std::FILE* f = std::fopen(VDRUM_DETECTOR_MODEL_PATH, "rb");
  if (f) std::fclose(f);
  return f != nullptr;
}

// The engines to hold to the same behaviour: the band-flux baseline (no model), the plugin's
// model and the offline model, those that are shipped.
std::vector<std::string> engines() {
  std::vector<std::string> out{""};
  for (const char* path : {VDRUM_DETECTOR_MODEL_PATH, VDRUM_DETECTOR_OFFLINE_MODEL_PATH})
    if (*path) out.push_back(path);
  return out;
}

// Each placed hit of a class must be matched by a hit of that class within tol frames
// of frame + latency; returns the fraction matched, and counts hits of other classes.
struct Match {
  double recall;
  size_t extra;
};
Match match(const std::vector<PlacedHit>& ref, const std::vector<AbsHit>& est, uint32_t latency, int64_t tol) {
  std::vector<bool> used(est.size(), false);
  size_t found = 0;
  for (const auto& r : ref) {
    for (size_t i = 0; i < est.size(); ++i) {
      if (used[i] || est[i].drum != r.drum) continue;
      if (std::llabs(est[i].frame - int64_t(latency) - r.frame) <= tol) {
        used[i] = true;
        ++found;
        break;
      }
    }
  }
  size_t extra = 0;
  for (bool u : used) extra += !u;
  return {ref.empty() ? 1.0 : double(found) / double(ref.size()), extra};
}

}  // namespace

// The decision waits for the onset hop, the look-ahead and the peak picker's frame; the notes
// leave as soon as it is made, so the latency is that less the onset's place in its hop.
static uint32_t expected_latency(uint32_t hops, double onset_offset_hops, uint32_t hop) {
  return hops * hop - uint32_t(std::lround(onset_offset_hops * hop));
}

TEST_CASE("latency: four hops less the onset's place in its hop, under 512 frames at 44.1 kHz, scaled with the rate", "[dsp]") {
  PercussionDetector det;
  det.init(44100);
  CHECK(det.latency_frames() == expected_latency(4, 0.5, 128));  // the baseline places onsets mid-hop
  det.init(96000);
  CHECK(det.latency_frames() == expected_latency(4, 0.5, 279));
  CHECK_THROWS_AS(det.init(8000), std::runtime_error);
  CHECK_THROWS_AS(det.init(400000), std::runtime_error);
  if (model_available()) {  // the plugin's model keeps the live budget
    OnsetNetwork net;
    net.load(VDRUM_DETECTOR_MODEL_PATH);
    // The onset's hop, the look-ahead and the picker's frame (a peak needs the frame after it).
    const uint32_t hops = uint32_t(net.lookahead_frames()) + (net.picker() == OnsetNetwork::Picker::Peak ? 2 : 1);
    const uint32_t hop = BandFrontend::hop_frames_for(44100, net.feature_version());
    det.load_model(VDRUM_DETECTOR_MODEL_PATH);
    det.init(44100);
    CHECK(det.latency_frames() == expected_latency(hops, net.onset_offset_hops(), hop));
    CHECK(det.latency_frames() <= 512);
    // It fills the budget: one more frame of look-ahead would pass it.
    CHECK(expected_latency(hops + 1, net.onset_offset_hops(), hop) > 512);
    det.init(48000);
    CHECK(det.latency_frames() == expected_latency(hops, net.onset_offset_hops(), BandFrontend::hop_frames_for(48000, net.feature_version())));
  }
}

TEST_CASE("notes leave at the end of the hop that decides them: no frame of latency is waited for nothing", "[dsp]") {
  for (const std::string& model : engines()) {
    for (double rate : {44100.0, 48000.0}) {
      CAPTURE(model, rate);
      const auto ref = test::simple_beat(rate, 120, 2, int64_t(0.5 * rate));
      PercussionDetector det;
      det.load_model(model);
      det.init(rate);
      const auto hits = run_fixed(det, test::render(ref, rate, int64_t(5 * rate)), 1);
      REQUIRE_FALSE(hits.empty());
      const int64_t hop = int64_t(det.hop_frames());
      int feature_version = BandFrontend::kFeatureVersion;
      if (!model.empty()) {
        OnsetNetwork net;
        net.load(model);
        feature_version = net.feature_version();
      }
      CHECK(hop == int64_t(BandFrontend::hop_frames_for(rate, feature_version)));
      for (const AbsHit& h : hits) CHECK(h.frame % hop == 0);
    }
  }
}

TEST_CASE("the offline model's look-ahead is in its latency: onset hop + look-ahead + the peak picker's hop", "[dsp]") {
  const std::string offline = VDRUM_DETECTOR_OFFLINE_MODEL_PATH;
  if (offline.empty()) return;
  OnsetNetwork net;
  net.load(offline);
  PercussionDetector det;
  det.load_model(offline);
  det.init(44100);
  const uint32_t hops = uint32_t(net.lookahead_frames() + 2);
  CHECK(det.latency_frames() == expected_latency(hops, net.onset_offset_hops(), 128));
  CHECK(det.latency_frames() > 512);
  det.init(96000);
  CHECK(det.latency_frames() == expected_latency(hops, net.onset_offset_hops(), 279));
  for (double rate : {22050.0, 44100.0, 48000.0, 88200.0, 96000.0, 176400.0, 192000.0}) {
    CAPTURE(rate);
    det.init(rate);
    CHECK(det.latency_frames() <= PercussionDetector::max_latency_frames(rate));  // the latency port's maximum holds
    // Its kick template's window after a kick has been heard when the note is decided.
    CHECK(det.latency_frames() >= uint32_t(std::lround(kRenderKickWindowS * rate)));
  }
}

TEST_CASE("the hop follows the active model's front end: a live model on feature version 3 beside a render model on 128 frames", "[dsp]") {
  const std::string offline = VDRUM_DETECTOR_OFFLINE_MODEL_PATH;
  if (offline.empty() || !model_available()) return;
  // The plugin's live network read on feature version 3 (the same 48 bands, a 120-frame hop).
  const std::string short_hop_path = edited_model(VDRUM_DETECTOR_MODEL_PATH, "vdrum_short_hop_model.txt", [](std::string& text) {
    const size_t at = text.find("\nfeature_version 1\n");
    REQUIRE(at != std::string::npos);
    text.replace(at, 19, "\nfeature_version 3\n");
  });
  OnsetNetwork live_net, render_net;
  live_net.load(short_hop_path);
  render_net.load(offline);
  REQUIRE(live_net.feature_version() == BandFrontend::kShortHopFeatureVersion);
  PercussionDetector det;
  det.load_model(short_hop_path);
  det.load_render_model(offline);
  det.init(44100);
  const auto audio = test::render(test::simple_beat(44100, 120, 4, 22050), 44100, 44100 * 4);
  const int lookahead = static_cast<int>(Param::Lookahead);
  for (float mode : {0.f, 1.f, 0.f}) {
    CAPTURE(mode);
    det.set_param(lookahead, mode);
    const OnsetNetwork& net = mode > 0.5f ? render_net : live_net;
    const uint32_t hop = BandFrontend::hop_frames_for(44100, net.feature_version());
    CHECK(det.hop_frames() == hop);
    const uint32_t hops = uint32_t(net.lookahead_frames()) + (net.picker() == OnsetNetwork::Picker::Peak ? 2 : 1);
    CHECK(det.latency_frames() == expected_latency(hops, net.onset_offset_hops(), hop));
    det.reset();
    const auto hits = run(det, audio, [] { return 333; });
    REQUIRE_FALSE(hits.empty());
    for (const AbsHit& h : hits) CHECK(h.frame % int64_t(hop) == 0);
  }
  CHECK(live_net.lookahead_frames() + 1 < render_net.lookahead_frames());  // two latencies, two hops
}

TEST_CASE("the rise picker decides a hop sooner than the peak picker, on the same hits", "[dsp]") {
  const std::string offline = VDRUM_DETECTOR_OFFLINE_MODEL_PATH;
  if (offline.empty()) return;
  // The same model with "picker rise" after its min_rise_db line (in place of its own picker line).
  const std::string rise_path = edited_model(offline, "vdrum_rise_picker_model.txt", [](std::string& text) {
    if (const size_t at = text.find("\npicker "); at != std::string::npos) text.erase(at, text.find('\n', at + 1) - at);
    const size_t gate = text.find("\nmin_rise_db ");
    REQUIRE(gate != std::string::npos);
    text.insert(text.find('\n', gate + 1) + 1, "picker rise\n");
  });
  OnsetNetwork peak_net, rise_net;
  peak_net.load(offline);
  rise_net.load(rise_path);
  REQUIRE(peak_net.picker() == OnsetNetwork::Picker::Peak);
  REQUIRE(rise_net.picker() == OnsetNetwork::Picker::Rise);
  PercussionDetector peak, rise;
  peak.load_model(offline);
  rise.load_model(rise_path);
  peak.init(44100);
  rise.init(44100);
  const int64_t hop = int64_t(BandFrontend::hop_frames_for(44100));
  CHECK(rise.latency_frames() + hop == peak.latency_frames());
  const auto ref = test::simple_beat(44100, 120, 4, 22050);
  const auto audio = test::render(ref, 44100, 44100 * 10);
  const auto by_peak = run_fixed(peak, audio, 256), by_rise = run_fixed(rise, audio, 256);
  const Match mp = match(ref, by_peak, peak.latency_frames(), 441), mr = match(ref, by_rise, rise.latency_frames(), 441);
  CHECK(mp.recall >= 0.8);  // 0.90 measured: synthetic drums, not a kit the model knows
  CHECK(mr.recall >= mp.recall - 0.05);
  CHECK(mr.extra <= mp.extra + 2);
  // Once each latency is compensated, every hit of one is a hit of the other within two hops.
  auto onsets = [](std::vector<AbsHit> hits, uint32_t latency) {
    for (AbsHit& h : hits) h.frame -= int64_t(latency);
    std::sort(hits.begin(), hits.end(), [](const AbsHit& a, const AbsHit& b) { return std::tie(a.drum, a.frame) < std::tie(b.drum, b.frame); });
    return hits;
  };
  const auto p = onsets(by_peak, peak.latency_frames()), r = onsets(by_rise, rise.latency_frames());
  REQUIRE(r.size() == p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    CHECK(r[i].drum == p[i].drum);
    CHECK(std::llabs(r[i].frame - p[i].frame) <= 2 * hop);
  }
  std::filesystem::remove(rise_path);
}

TEST_CASE("silence, DC and a quiet hum give no hits", "[dsp]") {
  for (const std::string& model : engines()) {
    CAPTURE(model);
    PercussionDetector det;
    det.load_model(model);
    det.init(44100);
    std::vector<float> silence(44100 * 3, 0.f);
    CHECK(run_fixed(det, silence, 256).empty());
    std::vector<float> dc(44100 * 3, 0.25f);
    for (auto& h : run_fixed(det, dc, 256)) CHECK(h.frame < 4410 + det.latency_frames());  // only the step at the start
    det.reset();
    std::vector<float> hum(44100 * 3);
    for (size_t i = 0; i < hum.size(); ++i) hum[i] = 0.2f * float(std::sin(2 * M_PI * 220.0 * double(i) / 44100.0));
    auto hits = run_fixed(det, hum, 256);
    for (auto& h : hits) CHECK(h.frame < 44100 / 5);  // only its start may sound like a hit
  }
}

TEST_CASE("hits do not depend on the block size", "[dsp]") {
  for (const std::string& model : engines()) {
    CAPTURE(model);
    const auto ref = test::simple_beat(44100, 120, 4, 3000);
    const auto audio = test::render(ref, 44100, 44100 * 9);
    PercussionDetector det;
    det.load_model(model);
    det.init(44100);
    const auto base = run_fixed(det, audio, 256);
    REQUIRE(base.size() > 20);
    check_any_block_size(det, audio, base, 7);
  }
}

TEST_CASE("baseline finds kick, snare and hi-hat of a synthetic beat at the reported latency", "[dsp]") {
  for (double rate : {22050.0, 44100.0, 48000.0, 96000.0, 192000.0}) {
    CAPTURE(rate);
    const auto ref = test::simple_beat(rate, 100, 4, int64_t(0.5 * rate));
    const auto audio = test::render(ref, rate, int64_t(11 * rate));
    PercussionDetector det;
    det.init(rate);
    const auto hits = run_fixed(det, audio, 256);
    const int64_t tol = int64_t(0.010 * rate);
    const auto m = match(ref, hits, det.latency_frames(), tol);
    CHECK(m.recall >= 0.9);
    // The band baseline hears the kick's click and the hat's noise as snare too: a loose
    // floor on extra hits; the learnt model's test below is strict.
    CHECK(m.extra <= ref.size() * 3 / 4);
  }
}

TEST_CASE("NaN and Inf neither poison the state nor make notes", "[dsp]") {
  for (const std::string& model : engines()) {
    CAPTURE(model);
    const double rate = 44100;
    const auto ref = test::simple_beat(rate, 120, 2, int64_t(2.0 * rate));
    auto audio = test::render(ref, rate, int64_t(7 * rate));
    PercussionDetector clean_det, bad_det;
    clean_det.load_model(model);
    bad_det.load_model(model);
    clean_det.init(rate);
    bad_det.init(rate);
    const auto clean = run_fixed(clean_det, audio, 128);
    // Garbage in the first second (silence otherwise): no hits, and afterwards the same hits.
    for (size_t i = 1000; i < 40000; i += 3) {
      audio[i] = std::numeric_limits<float>::quiet_NaN();
      audio[i + 1] = std::numeric_limits<float>::infinity();
      audio[i + 2] = -std::numeric_limits<float>::infinity();
    }
    const auto dirty = run_fixed(bad_det, audio, 128);
    CHECK(dirty == clean);
    REQUIRE_FALSE(clean.empty());
  }
}

TEST_CASE("parameters: enable, note, gain, gate and minimum interval", "[dsp]") {
  const double rate = 44100;
  const auto ref = test::simple_beat(rate, 100, 2, int64_t(0.5 * rate));
  const auto audio = test::render(ref, rate, int64_t(6 * rate));
  PercussionDetector det;
  det.init(rate);
  auto count = [](const std::vector<AbsHit>& h, DrumClass c) {
    return std::count_if(h.begin(), h.end(), [c](const AbsHit& x) { return x.drum == c; });
  };
  const auto all = run_fixed(det, audio, 256);
  REQUIRE(count(all, DrumClass::Kick) >= 3);

  det.set_param(enable_index(int(DrumClass::Kick)), 0.f);
  det.set_param(note_index(int(DrumClass::Snare)), 40.f);
  det.reset();
  const auto no_kick = run_fixed(det, audio, 256);
  CHECK(count(no_kick, DrumClass::Kick) == 0);
  CHECK(count(no_kick, DrumClass::Snare) == count(all, DrumClass::Snare));
  for (auto& h : no_kick)
    if (h.drum == DrumClass::Snare) CHECK(h.note == 40);
  det.set_param(enable_index(int(DrumClass::Kick)), 1.f);

  // -24 dB input with a -20 dB gate: everything is below the gate.
  det.set_param(static_cast<int>(Param::InputGainDb), -24.f);
  det.set_param(static_cast<int>(Param::SilenceGateDb), -20.f);
  det.reset();
  CHECK(run_fixed(det, audio, 256).empty());
  det.set_param(static_cast<int>(Param::InputGainDb), 0.f);
  det.set_param(static_cast<int>(Param::SilenceGateDb), -60.f);

  // Hi-hats every 0.3 s; a 200 ms minimum interval keeps all of them, but not two at 0.1 s.
  det.set_param(static_cast<int>(Param::MinIntervalMs), 200.f);
  det.reset();
  const auto spaced = run_fixed(det, audio, 256);
  int64_t last = -1000000;
  for (auto& h : spaced)
    if (h.drum == DrumClass::HiHatClosed) {
      CHECK(h.frame - last >= int64_t(0.2 * rate) - 1);
      last = h.frame;
    }

  // Out-of-range and non-finite values are clamped or replaced by the default.
  det.set_param(static_cast<int>(Param::Sensitivity), 5.f);
  CHECK(det.param(static_cast<int>(Param::Sensitivity)) == 1.f);
  det.set_param(static_cast<int>(Param::Sensitivity), std::numeric_limits<float>::quiet_NaN());
  CHECK(det.param(static_cast<int>(Param::Sensitivity)) == 0.5f);
}

// With every engine: the rise picker (the plugin's model) names a hit up to a hop before its
// energy is in the bands, and must still read the hit's level, not the silence before it.
TEST_CASE("velocity follows how hard the drum was hit", "[dsp]") {
  const double rate = 44100;
  std::vector<PlacedHit> ref;
  for (int i = 0; i < 8; ++i) ref.push_back({int64_t((0.5 + 0.5 * i) * rate), DrumClass::Kick, i % 2 ? 0.9f : 0.15f});
  const auto audio = test::render(ref, rate, int64_t(5 * rate));
  for (const std::string& model : engines()) {
    CAPTURE(model);
    PercussionDetector det;
    det.load_model(model);
    det.init(rate);
    const auto hits = run_fixed(det, audio, 256);
    std::vector<int> loud, soft;
    for (auto& h : hits)
      if (h.drum == DrumClass::Kick) {
        const int64_t idx = std::lround(double(h.frame - det.latency_frames() - int64_t(0.5 * rate)) / (0.5 * rate));
        (idx % 2 ? loud : soft).push_back(h.velocity);
      }
    REQUIRE(loud.size() >= 3);
    REQUIRE(soft.size() >= 3);
    CHECK(*std::min_element(loud.begin(), loud.end()) > *std::max_element(soft.begin(), soft.end()));
    CHECK(*std::min_element(loud.begin(), loud.end()) >= 64);
  }
}

TEST_CASE("a candidate floor reports the peak picker's weaker peaks with their strength, its hits among them", "[dsp]") {
  const auto ref = test::simple_beat(44100, 120, 4, 3000);
  const auto audio = test::render(ref, 44100, 44100 * 9);
  for (const std::string& model : engines()) {
    CAPTURE(model);
    auto strengths_at = [&](float floor, std::vector<AbsHit>& hits) {
      PercussionDetector det;
      det.load_model(model);
      det.init(44100);
      det.set_param(int(Param::MinIntervalMs), param_info(int(Param::MinIntervalMs)).min);
      det.set_candidate_floor(floor);
      std::vector<DrumHit> buf(512);
      std::vector<float> strength;
      for (size_t pos = 0; pos < audio.size(); pos += 256) {
        const uint32_t n = uint32_t(std::min<size_t>(256, audio.size() - pos));
        const float* in[2] = {audio.data() + pos, audio.data() + pos};
        const uint32_t got = det.process(in, 2, n, buf.data(), uint32_t(buf.size()));
        for (uint32_t i = 0; i < got; ++i) {
          hits.push_back({int64_t(pos + buf[i].frame), buf[i].drum, buf[i].note, buf[i].velocity});
          strength.push_back(buf[i].strength);
        }
      }
      return std::make_pair(det.reports_candidates(), strength);
    };
    std::vector<AbsHit> hits, candidates;
    const auto [reports, hit_strength] = strengths_at(1.f, hits);
    const auto [reports_too, candidate_strength] = strengths_at(0.5f, candidates);
    REQUIRE(hits.size() > 20);
    CHECK(reports == reports_too);
    for (float s : hit_strength) CHECK(s >= 1.f);
    if (!reports) {  // the baseline and the rise picker: hits only, whatever the floor
      CHECK(candidates == hits);
      continue;
    }
    CHECK(candidates.size() > hits.size());
    size_t weak = 0;
    for (float s : candidate_strength) {
      CHECK(s >= 0.5f - 1e-6f);
      weak += s < 1.f;
    }
    CHECK(weak == candidates.size() - hits.size());
    for (const AbsHit& h : hits) CHECK(std::find(candidates.begin(), candidates.end(), h) != candidates.end());
  }
}

TEST_CASE("Render's second opinion: the live model beside it only adds weak peaks that it hears too", "[dsp]") {
  const std::string live = VDRUM_DETECTOR_MODEL_PATH, offline = VDRUM_DETECTOR_OFFLINE_MODEL_PATH;
  if (live.empty() || offline.empty()) return;
  const auto file = tools::read_audio_file(std::string(VDRUM_DSP_TEST_DATA) + "/pattern_colombo.flac");
  const std::vector<float> audio = mono_of(file);
  const double rate = file.sample_rate;
  uint32_t render_latency = 0;
  auto render_hits = [&](bool second_opinion, uint32_t block) {
    PercussionDetector det;
    det.load_model(live);
    det.load_render_model(offline);
    det.init(rate);
    det.set_param(int(Param::Lookahead), 1.f);
    det.set_second_opinion(second_opinion);
    render_latency = det.latency_frames();
    return run_fixed(det, audio, block);
  };
  PercussionDetector live_alone;
  live_alone.load_model(live);
  live_alone.init(rate);
  const std::vector<AbsHit> heard_live = run_fixed(live_alone, audio, 256);
  const std::vector<AbsHit> alone = render_hits(false, 256), confirmed = render_hits(true, 256);
  REQUIRE(alone.size() > 20);
  // Every hit of the render model alone is there; what is added lies near a live hit of its group.
  for (const AbsHit& h : alone) CHECK(std::find(confirmed.begin(), confirmed.end(), h) != confirmed.end());
  size_t added = 0;
  for (const AbsHit& h : confirmed) {
    if (std::find(alone.begin(), alone.end(), h) != alone.end()) continue;
    ++added;
    const int64_t onset = h.frame - int64_t(render_latency);
    CHECK(std::any_of(heard_live.begin(), heard_live.end(), [&](const AbsHit& l) {
      const int64_t live_onset = l.frame - int64_t(live_alone.latency_frames());
      return group_of(l.drum) == group_of(h.drum) && std::llabs(live_onset - onset) <= int64_t(0.03 * rate) + 1;
    }));
  }
  CHECK(added > 0);  // the pattern's weak peaks: some are confirmed
  // Any block size: the live model has decided the 30 ms after a peak before Render decides it.
  for (const uint32_t block : {1u, 1000u, 8192u}) CHECK(render_hits(true, block) == confirmed);
}

TEST_CASE("a detector that takes the short window of another hearing the same input finds the same hits", "[dsp]") {
  const std::string live = VDRUM_DETECTOR_MODEL_PATH, offline = VDRUM_DETECTOR_OFFLINE_MODEL_PATH;
  if (live.empty() || offline.empty()) return;
  const auto file = tools::read_audio_file(std::string(VDRUM_DSP_TEST_DATA) + "/pattern_colombo.flac");
  const std::vector<float> audio = mono_of(file);
  const double rate = file.sample_rate;
  auto render = [&](PercussionDetector& det, bool second_opinion) {
    det.load_model(live);
    det.load_render_model(offline);
    det.init(rate);
    det.set_param(int(Param::Lookahead), 1.f);
    det.set_second_opinion(second_opinion);
  };
  // As vdrum-transcribe runs them: the live model first in each block, the render model after it.
  PercussionDetector source, taker, alone;
  source.load_model(live);
  source.init(rate);
  render(taker, false);
  render(alone, false);
  taker.share_front_end_of(&source);
  std::vector<AbsHit> taken, computed;
  std::vector<DrumHit> hits(512);
  uint32_t seed = 3;
  for (size_t pos = 0; pos < audio.size();) {
    seed = seed * 1664525u + 1013904223u;
    const auto n = uint32_t(std::min<size_t>(1 + (seed >> 8) % 4096, audio.size() - pos));
    const float* in[2] = {audio.data() + pos, audio.data() + pos};
    source.process(in, 2, n, hits.data(), uint32_t(hits.size()));
    for (auto [det, out] : {std::pair{&taker, &taken}, std::pair{&alone, &computed}}) {
      const uint32_t got = det->process(in, 2, n, hits.data(), uint32_t(hits.size()));
      for (uint32_t i = 0; i < got; ++i) out->push_back({int64_t(pos + hits[i].frame), hits[i].drum, hits[i].note, hits[i].velocity});
    }
    pos += n;
  }
  REQUIRE(computed.size() > 20);
  CHECK(taken == computed);
  CHECK(taker.short_windows_taken() > audio.size() / taker.hop_frames() * 9 / 10);
  CHECK(alone.short_windows_taken() == 0);
  // Render takes its second opinion's.
  PercussionDetector confirmed;
  render(confirmed, true);
  run_fixed(confirmed, audio, 256);
  CHECK(confirmed.short_windows_taken() > audio.size() / confirmed.hop_frames() * 9 / 10);
}

TEST_CASE("Render's second opinion runs the confirming model where one is loaded", "[dsp]") {
  const std::string live = VDRUM_DETECTOR_MODEL_PATH, offline = VDRUM_DETECTOR_OFFLINE_MODEL_PATH;
  if (live.empty() || offline.empty()) return;
  const auto file = tools::read_audio_file(std::string(VDRUM_DSP_TEST_DATA) + "/pattern_colombo.flac");
  const std::vector<float> audio = mono_of(file);
  auto render_hits = [&](const std::string& confirm, bool second_opinion) {
    PercussionDetector det;
    det.load_model(live);
    det.load_render_model(offline);
    det.load_confirm_model(confirm);
    det.init(file.sample_rate);
    det.set_param(int(Param::Lookahead), 1.f);
    det.set_second_opinion(second_opinion);
    return run_fixed(det, audio, 512);
  };
  // A model that names nothing: no threshold is reached, and no rise is steep enough.
  const std::string deaf = edited_model(live, "vdrum_deaf_model.txt", [](std::string& text) {
    for (const char* key : {"\nthresholds_drum_bus ", "\nthresholds_full_mix "}) {
      const size_t at = text.find(key);
      REQUIRE(at != std::string::npos);
      text.replace(at + 1, text.find('\n', at + 1) - at - 1, std::string(key + 1) + "0.999999 0.999999 0.999999 0.999999 0.999999");
    }
    const size_t at = text.find("\nmin_rise_db ");
    REQUIRE(at != std::string::npos);
    text.replace(at + 1, text.find('\n', at + 1) - at - 1, "min_rise_db 60 60 60 60 60 60 60 60 60 60");
  });
  const auto by_live = render_hits("", true), alone = render_hits("", false);
  REQUIRE(by_live != alone);  // the live model confirms some weak peaks
  CHECK(render_hits(live, true) == by_live);  // the same model under its own name: the same notes
  CHECK(render_hits(deaf, true) == alone);    // a model that hears nothing confirms nothing
  PercussionDetector det;
  CHECK_THROWS_WITH(det.load_confirm_model(std::string(VDRUM_DSP_TEST_DATA) + "/no_such_model.txt"),
                    Catch::Contains("no_such_model.txt"));
}

TEST_CASE("the kick's low-passed rise gate drops kicks only, and more the higher it is", "[dsp]") {
  const std::string live = VDRUM_DETECTOR_MODEL_PATH;
  if (live.empty()) return;
  const auto ref = test::simple_beat(44100, 120, 4, 3000);
  auto audio = test::render(ref, 44100, 44100 * 9);
  // A held bass note under the beat: the low end the gate's reference hears is never silence.
  for (size_t i = 0; i < audio.size(); ++i) audio[i] += 0.02f * float(std::sin(2.0 * M_PI * 80.0 * double(i) / 44100.0));
  auto hits_with = [&](const std::string& kick_gate_db, bool lowpass) {
    const std::string model = edited_model(live, "vdrum_kick_gate_model.txt", [&](std::string& text) {
      const size_t at = text.find("\nmin_rise_db ");
      REQUIRE(at != std::string::npos);
      const size_t first = at + std::string("\nmin_rise_db ").size();
      text.replace(first, text.find(' ', first) - first, kick_gate_db);
      const size_t had = text.find("\nkick_rise_lowpass_ms ");
      if (had != std::string::npos) text.erase(had + 1, text.find('\n', had + 1) - had);
      if (lowpass) {
        const size_t w = text.find("\nclass_weights ");
        REQUIRE(w != std::string::npos);
        text.insert(text.find('\n', w + 1) + 1, "kick_rise_lowpass_ms 30\n");
      }
    });
    PercussionDetector det;
    det.load_model(model);
    det.init(44100);
    return run_fixed(det, audio, 256);
  };
  auto split = [](const std::vector<AbsHit>& hits) {
    std::vector<AbsHit> kicks, others;
    for (const AbsHit& h : hits) (h.drum == DrumClass::Kick ? kicks : others).push_back(h);
    return std::pair{kicks, others};
  };
  const auto [ungated, others] = split(hits_with("-100", false));
  const auto [low, low_others] = split(hits_with("3", true));
  const auto [high, high_others] = split(hits_with("60", true));
  REQUIRE(ungated.size() >= 10);
  CHECK(low_others == others);  // the other drums' hits do not move
  CHECK(high_others == others);
  CHECK(low.size() >= ungated.size() / 2);  // a beat's kicks rise well over 3 dB
  for (const AbsHit& h : low) CHECK(std::find(ungated.begin(), ungated.end(), h) != ungated.end());
  INFO(ungated.size() << " kicks ungated, " << low.size() << " at 3 dB, " << high.size() << " at 60 dB");
  CHECK(high.empty());  // over the bass note no kick rises by 60 dB
}

TEST_CASE("a group's hit is named after its class weights: the same hits, other names", "[dsp]") {
  const auto ref = test::simple_beat(44100, 120, 4, 3000);
  const auto audio = test::render(ref, 44100, 44100 * 9);
  for (const char* path : {VDRUM_DETECTOR_MODEL_PATH, VDRUM_DETECTOR_OFFLINE_MODEL_PATH}) {
    if (!*path) continue;
    CAPTURE(path);
    auto hits_with = [&](const std::string& weights) {
      const std::string model = edited_model(path, "weighed_model.txt", [&](std::string& text) {
        const size_t at = text.find("\nclass_weights ");
        REQUIRE(at != std::string::npos);  // the shipped models have theirs
        text.replace(at + 1, text.find('\n', at + 1) - at - 1, "class_weights " + weights);
      });
      PercussionDetector det;
      det.load_model(model);
      det.init(44100);
      return run_fixed(det, audio, 256);
    };
    const auto closed = hits_with("1 1 1 0.01 0.01 1 1 1 1 1"), open = hits_with("1 1 1 100 0.01 1 1 1 1 1");
    auto hats = [](const std::vector<AbsHit>& hits, std::optional<DrumClass> only) {
      std::vector<int64_t> frames;
      for (const AbsHit& h : hits)
        if (group_of(h.drum) == 2 && (!only || h.drum == *only)) frames.push_back(h.frame);
      return frames;
    };
    const size_t all = hats(closed, std::nullopt).size();
    REQUIRE(all >= 10);
    CHECK(hats(open, std::nullopt) == hats(closed, std::nullopt));  // the same hits
    // The beat's hi-hats are closed ones: weighed down, the other two names are gone; the open
    // one weighed up by a hundred takes a share of them.
    CHECK(hats(closed, DrumClass::HiHatClosed).size() == all);
    CHECK(hats(open, DrumClass::HiHatOpen).size() >= all / 4);
  }
}
