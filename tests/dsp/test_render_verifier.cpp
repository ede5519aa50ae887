// Render's note verifier inside the detector: the notes it keeps are those the same network keeps
// over the whole recording's frames (a slow, obvious implementation), at any block size and rate;
// the notes wait for the frames it hears, and only in Render; and the files it refuses.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "audio_file.hpp"
#include "detector_run.hpp"
#include "synth_drums.hpp"
#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/hit_network.hpp"
#include "vdrum/dsp/note_verifier.hpp"
#include "vdrum/dsp/onset_network.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

using namespace vdrum::dsp;
using vdrum::dsp::test::AbsHit;
using vdrum::dsp::test::check_any_block_size;
using vdrum::dsp::test::mono_of;
using vdrum::dsp::test::run_fixed;

namespace {
constexpr int kBands = BandFrontend::kBandCount;
constexpr int kSnareGroup = 1;

// A verifier of one layer whose outputs ignore the frames: sigmoid(bias) per group. bins: "N a1 b1 ...".
std::string constant_verifier_text(const std::string& bins, const std::array<float, kGroupCount>& bias) {
  std::istringstream in(bins);
  int n_bins = 0;
  in >> n_bins;
  const int inputs = n_bins * kBands;
  std::ostringstream t;
  t << "vdrum-note-verifier 1\nbins " << bins << "\nbands " << kBands << "\nfloor_db -120\ngroups " << kGroupCount << "\nnorm_mean";
  for (int i = 0; i < inputs; ++i) t << " 0";
  t << "\nnorm_scale";
  for (int i = 0; i < inputs; ++i) t << " 1";
  t << "\nlayers 1\ndense " << inputs << " " << kGroupCount << " sigmoid\n";
  for (int i = 0; i < inputs * kGroupCount; ++i) t << "0 ";
  t << "\n";
  for (const float b : bias) t << b << ' ';
  t << "\nend\n";
  return t.str();
}

std::string written(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

// Hears no snare (sigmoid(-6) = 0.0025) and every other group (0.9975), from the onset's frame
// to `last` frames after it.
std::string deaf_to_snares(int last) {
  return written("vdrum_verifier_no_snare_" + std::to_string(last) + ".txt",
                 constant_verifier_text("1 0 " + std::to_string(last), {6.f, -6.f, 6.f, 6.f, 6.f}));
}

std::vector<AbsHit> without_group(const std::vector<AbsHit>& hits, int group) {
  std::vector<AbsHit> out;
  for (const AbsHit& h : hits)
    if (group_of(h.drum) != group) out.push_back(h);
  return out;
}

// The same hits, each `frames` later.
std::vector<AbsHit> later(std::vector<AbsHit> hits, int64_t frames) {
  for (AbsHit& h : hits) h.frame += frames;
  return hits;
}

void make_render(PercussionDetector& det, const std::string& verifier, double rate) {
  det.load_model(VDRUM_DETECTOR_MODEL_PATH);
  det.load_render_model(VDRUM_DETECTOR_OFFLINE_MODEL_PATH);
  det.load_note_verifier(verifier);
  det.init(rate);
  det.set_param(int(Param::Lookahead), 1.f);
}

bool models_available() { return *VDRUM_DETECTOR_MODEL_PATH && *VDRUM_DETECTOR_OFFLINE_MODEL_PATH; }
}  // namespace

TEST_CASE("Render's note verifier: the notes it keeps are those it keeps over the whole recording's frames, at any block size", "[dsp]") {
  const std::string verifier_path = VDRUM_NOTE_VERIFIER_PATH;
  if (!models_available() || verifier_path.empty()) return;
  const auto file = vdrum::dsp::tools::read_audio_file(std::string(VDRUM_DSP_TEST_DATA) + "/pattern_colombo.flac");
  const std::vector<float> audio = mono_of(file);
  PercussionDetector det;
  make_render(det, verifier_path, file.sample_rate);
  det.set_note_verifier(false);
  const auto all = run_fixed(det, audio, 256);
  const uint32_t latency_alone = det.latency_frames();
  det.set_note_verifier(true);
  const uint32_t latency = det.latency_frames();
  // The notes wait for the last frame the verifier hears: 96 hops after the onset's.
  HitNetwork verifier(kNoteVerifierFormat);
  verifier.load(verifier_path);
  const auto hop = int64_t(det.hop_frames());
  CHECK(int64_t(latency) - int64_t(latency_alone) == (verifier.reach().second - (latency_alone + hop - 1) / hop) * hop);
  CHECK(latency <= PercussionDetector::max_latency_frames(file.sample_rate));
  const auto kept = run_fixed(det, audio, 256);
  INFO(all.size() << " notes, " << kept.size() << " kept");
  REQUIRE(kept.size() < all.size());
  CHECK(det.unheard_notes() == all.size() - kept.size());

  // The slow way: the front end over the whole recording, the network at each note's onset frame.
  BandFrontend fe;
  fe.init(file.sample_rate, BandFrontend::kFeatureVersion);
  std::vector<float> frames;
  for (const float x : audio)
    if (fe.push(x)) frames.insert(frames.end(), fe.bands_db(), fe.bands_db() + kBands);
  std::vector<AbsHit> expected;
  for (const AbsHit& h : all) {
    const int64_t onset_frame = (h.frame - int64_t(latency_alone)) / hop;
    const auto p = verifier.run(frames.data(), frames.size() / kBands, onset_frame);
    if (p[size_t(group_of(h.drum))] >= kNoteVerifierThreshold) expected.push_back(h);
  }
  CHECK(kept == later(expected, int64_t(latency) - int64_t(latency_alone)));

  check_any_block_size(det, audio, kept, 11);
}

TEST_CASE("Render's note verifier: one that hears no snare drops every snare and delays nothing else, Render only", "[dsp]") {
  if (!models_available()) return;
  for (const double rate : {44100.0, 96000.0}) {
    CAPTURE(rate);
    const auto audio = test::render(test::simple_beat(rate, 120, 4, int64_t(0.1 * rate)), rate, int64_t(9 * rate));
    PercussionDetector plain;
    plain.load_model(VDRUM_DETECTOR_MODEL_PATH);
    plain.load_render_model(VDRUM_DETECTOR_OFFLINE_MODEL_PATH);
    plain.init(rate);
    const auto live = run_fixed(plain, audio, 256);
    plain.set_param(int(Param::Lookahead), 1.f);
    const auto rendered = run_fixed(plain, audio, 256);
    REQUIRE(!without_group(rendered, kSnareGroup).empty());
    REQUIRE(without_group(rendered, kSnareGroup).size() < rendered.size());

    // Bins within the frames Render has heard when it decides: no wait.
    PercussionDetector det;
    make_render(det, deaf_to_snares(4), rate);
    CHECK(det.latency_frames() == plain.latency_frames());
    CHECK(run_fixed(det, audio, 333) == without_group(rendered, kSnareGroup));
    // Bins to 60 frames after the onset's: the notes wait for them.
    PercussionDetector waiting;
    make_render(waiting, deaf_to_snares(60), rate);
    const int64_t hop = int64_t(waiting.hop_frames());
    CHECK(int64_t(waiting.latency_frames()) == int64_t(plain.latency_frames()) + (60 - (plain.latency_frames() + hop - 1) / hop) * hop);
    CHECK(run_fixed(waiting, audio, 333) == later(without_group(rendered, kSnareGroup), waiting.latency_frames() - plain.latency_frames()));
    waiting.set_note_verifier(false);
    CHECK(waiting.latency_frames() == plain.latency_frames());
    CHECK(run_fixed(waiting, audio, 333) == rendered);
    // Live's notes are Live's.
    waiting.set_note_verifier(true);
    waiting.set_param(int(Param::Lookahead), 0.f);
    CHECK(run_fixed(waiting, audio, 333) == live);
  }
}

TEST_CASE("Render's note verifier: files it cannot run are refused with their name", "[dsp]") {
  PercussionDetector det;
  const std::array<float, kGroupCount> keep{6.f, 6.f, 6.f, 6.f, 6.f};
  const auto bins = [](int first, int last) { return "2 " + std::to_string(first) + " 0 0 " + std::to_string(last); };
  CHECK_NOTHROW(det.load_note_verifier(written("vdrum_nv_reach_ok.txt", constant_verifier_text(bins(-8, 100), keep))));
  CHECK_THROWS_WITH(det.load_note_verifier(written("vdrum_nv_ahead.txt", constant_verifier_text(bins(-8, 101), keep))),
                    Catch::Contains("vdrum_nv_ahead.txt") && Catch::Contains("reach further than the detector keeps"));
  CHECK_THROWS_WITH(det.load_note_verifier(written("vdrum_nv_behind.txt", constant_verifier_text(bins(-40, 100), keep))),
                    Catch::Contains("reach further than the detector keeps"));
  CHECK_THROWS_WITH(det.load_note_verifier(written("vdrum_nv_magic.txt", "vdrum-metal-namer 1\n")),
                    Catch::Contains("vdrum_nv_magic.txt") && Catch::Contains("line 1"));
  CHECK_THROWS_WITH(det.load_note_verifier(std::string(VDRUM_DSP_TEST_DATA) + "/no_such_verifier.txt"),
                    Catch::Contains("no_such_verifier.txt"));
}
