// vdrum-transcribe, the built executable, run as a user runs it.
#include <sndfile.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "audio_file.hpp"
#include "detector_run.hpp"
#include "hit_network_frames.hpp"
#include "metal_naming.hpp"
#include "note_verification.hpp"
#include "test_material.hpp"
#include "vdrum/dsp/parameters.hpp"
#include "vdrum/gm_drums.hpp"
#include "vdrum/smf.hpp"

#ifndef VDRUM_TRANSCRIBE_EXE
#error "VDRUM_TRANSCRIBE_EXE must name the built vdrum-transcribe"
#endif

namespace fs = std::filesystem;
using namespace vdrum;
using namespace vdrum::test;

namespace {

struct Run {
  int exit_code;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

fs::path scratch() {
  const fs::path dir = fs::path(VDRUM_TEST_MATERIAL_DIR) / "cli";
  fs::create_directories(dir);
  return dir;
}

Run run_cli(const std::string& args) {
  // Files of this process's own: CTest runs the test cases of this file in parallel processes.
  static int calls = 0;
  const std::string tag = std::to_string(getpid()) + "." + std::to_string(++calls);
  const fs::path out = scratch() / ("stdout." + tag + ".txt"), err = scratch() / ("stderr." + tag + ".txt");
  const std::string cmd = std::string("'") + VDRUM_TRANSCRIBE_EXE + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  fs::remove(out);
  fs::remove(err);
  return r;
}

size_t lines(const std::string& s) { return size_t(std::count(s.begin(), s.end(), '\n')); }

// The notes vdrum-transcribe writes for a file of the material with these flags.
std::vector<NoteEvent> notes_of_cli(const std::string& file, const std::string& flags) {
  const fs::path out = scratch() / ("notes." + std::to_string(getpid()) + ".tsv");
  const Run r = run_cli("'" + material(file) + "' -q --tsv " + flags + " -o '" + out.string() + "'");
  REQUIRE(r.exit_code == 0);
  auto notes = transcribe::read_drum_notes(out.string());
  fs::remove(out);
  return notes;
}

bool has_note(const std::vector<NoteEvent>& notes, const NoteEvent& e) {
  return std::any_of(notes.begin(), notes.end(), [&](const NoteEvent& w) {
    return w.note == e.note && w.velocity == e.velocity && std::abs(w.time_s - e.time_s) < 1e-6;
  });
}

std::optional<ScoreClass> score_class_of(uint8_t note) {
  const GmPercussionSound* sound = gm_percussion_sound(note);
  return sound ? sound->score_class : std::nullopt;
}

void write_wav(const fs::path& path, int channels, int frames) {
  SF_INFO info{};
  info.samplerate = 44100;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  REQUIRE(f);
  std::vector<float> zeros(size_t(channels * frames), 0.f);
  sf_writef_float(f, zeros.data(), frames);
  sf_close(f);
}

// A failing run: non-zero exit, one line on stderr naming the problem, no output file.
void check_refused(const std::string& args, const fs::path& output, const std::string& mentions) {
  fs::remove(output);
  const Run r = run_cli(args + " -o '" + output.string() + "'");
  INFO(args << "\nstderr: " << r.err);
  CHECK(r.exit_code != 0);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find(mentions) != std::string::npos);
  CHECK_FALSE(fs::exists(output));
}

}  // namespace

TEST_CASE("transcribe: bad input gets one line of error, a non-zero exit and no output", "[transcribe]") {
  const fs::path dir = scratch(), out = dir / "refused.mid";
  check_refused("'" + (dir / "missing.wav").string() + "'", out, "no such file");
  { std::ofstream(dir / "text.wav") << "this is not audio\n"; }
  check_refused("'" + (dir / "text.wav").string() + "'", out, "not a sound file");
  { std::ofstream(dir / "empty.wav"); }
  check_refused("'" + (dir / "empty.wav").string() + "'", out, "empty");
  write_wav(dir / "noframes.wav", 2, 0);
  check_refused("'" + (dir / "noframes.wav").string() + "'", out, "no audio frames");
  write_wav(dir / "six.wav", 6, 1000);
  check_refused("'" + (dir / "six.wav").string() + "'", out, "channels");
  const std::string good = "'" + material("FluidR3_drums_44100.wav") + "'";
  check_refused(good + " --param sensitivity=7", out, "sensitivity");
  check_refused(good + " --param sensitivity=abc", out, "sensitivity");
  check_refused(good + " --param no_such=1", out, "no_such");
  check_refused(good + " --param channel=2.5", out, "whole number");
  check_refused(good + " --preset nope", out, "nope");
  check_refused(good + " --format 7", out, "format");
  const Run no_output = run_cli(good);
  CHECK(no_output.exit_code != 0);
  CHECK(lines(no_output.err) == 1);
}

TEST_CASE("transcribe: the rendered pattern becomes a MIDI file of drum notes on channel 10", "[transcribe][accuracy]") {
  for (int format : {0, 1}) {
    const fs::path out = scratch() / ("pattern" + std::to_string(format) + ".mid");
    fs::remove(out);
    const Run r = run_cli("'" + material("FluidR3_drums_44100.wav") + "' -q --format " + std::to_string(format) +
                             " -o '" + out.string() + "'");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const MidiSong song = read_smf(out.string());
    CHECK(song.format == format);
    CHECK(song.track_count == format + 1);
    REQUIRE(!song.notes.empty());
    for (const NoteEvent& e : song.notes) {
      CHECK(e.channel == kGmDrumChannel);
      CHECK(e.duration_s == Approx(0.05).margin(0.002));  // note_length's default
    }
    const TranscriptionScore s = score_at(song.notes);
    INFO(s.report());
    CHECK(s.any.f() >= 0.85);  // floors as in the plugin's pattern test
    CHECK(s.f3() >= 0.60);
    CHECK(std::abs(s.median_offset_s()) <= 0.005);
  }
}

namespace {
// The median velocity of the notes of class `cls` matched (within 30 ms, the nearest) to the
// pattern's hits of that class struck at `velocity`.
int median_velocity_of_hits(const std::vector<NoteEvent>& notes, ScoreClass cls, uint8_t velocity) {
  std::vector<NoteEvent> hits;
  for (const NoteEvent& r : pattern_truth())
    if (score_class_of(r.note) == cls) hits.push_back(r);
  std::vector<int> matched;
  for (const NoteEvent& e : notes) {
    if (score_class_of(e.note) != cls || hits.empty()) continue;
    const auto nearest = std::min_element(hits.begin(), hits.end(), [&](const NoteEvent& a, const NoteEvent& b) {
      return std::abs(a.time_s - e.time_s) < std::abs(b.time_s - e.time_s);
    });
    if (std::abs(nearest->time_s - e.time_s) <= 0.03 && nearest->velocity == velocity) matched.push_back(e.velocity);
  }
  REQUIRE(matched.size() >= 5);
  std::nth_element(matched.begin(), matched.begin() + long(matched.size() / 2), matched.end());
  return matched[matched.size() / 2];
}
}  // namespace

// The pattern strikes its first kick of a bar at 120 and the others at 100, and its hi-hats on
// the beat at 95 and between at 75. Render reads a kick's level once its low end has sounded;
// Live, which decides 9 ms into it, from the input's low-passed peak (until 2026-12-24 both read
// the bands' first 9 ms, and the kicks at 120 came out softer than those at 100 on five of these
// six files).
TEST_CASE("transcribe: a note's velocity follows how hard its drum was hit", "[transcribe][accuracy]") {
  for (const char* file : {"FluidR3_drums_44100.wav", "TimGM6mb_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_mix_44100.wav",
                           "FluidR3_drums_48000.wav", "TimGM6mb_mix_48000.wav"}) {
    CAPTURE(file);
    for (const char* flags : {"", "--no-song-pass", "--live"}) {
      CAPTURE(flags);
      const auto notes = notes_of_cli(file, flags);
      CHECK(median_velocity_of_hits(notes, ScoreClass::KD, 120) > median_velocity_of_hits(notes, ScoreClass::KD, 100));
      CHECK(median_velocity_of_hits(notes, ScoreClass::HH, 95) > median_velocity_of_hits(notes, ScoreClass::HH, 75));
    }
  }
}

TEST_CASE("transcribe: a long file shows progress on stderr, and -q silences it", "[transcribe]") {
  const fs::path long_wav = scratch() / "long.wav", out = scratch() / "long.mid";
  const auto audio = pattern_audio().channels;  // about 27 s, three times over
  SF_INFO info{};
  info.samplerate = 44100;
  info.channels = 2;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(long_wav.c_str(), SFM_WRITE, &info);
  REQUIRE(f);
  std::vector<float> frame(2);
  for (int copy = 0; copy < 3; ++copy)
    for (size_t i = 0; i < audio[0].size(); ++i) {
      frame = {audio[0][i], audio[1][i]};
      sf_writef_float(f, frame.data(), 1);
    }
  sf_close(f);
  const Run r = run_cli("'" + long_wav.string() + "' -o '" + out.string() + "'");
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("100%") != std::string::npos);
  CHECK(lines(r.err) >= 5);
  const Run quiet = run_cli("'" + long_wav.string() + "' -q -o '" + out.string() + "'");
  REQUIRE(quiet.exit_code == 0);
  CHECK(quiet.err.empty());
}

TEST_CASE("transcribe: TSV output, parameters and the plugin agree, live and render", "[transcribe]") {
  for (const bool live : {true, false}) {
    CAPTURE(live);
    const fs::path out = scratch() / "pattern.tsv";
    // --no-song-pass: each hit decided alone, as the plugin decides it.
    const Run r = run_cli("'" + material("FluidR3_drums_44100.wav") + "' -q " + (live ? "--live " : "--no-song-pass ") +
                          "--tsv --preset full_mix --param note_kick=35 -o '" + out.string() + "'");
    REQUIRE(r.exit_code == 0);
    const auto notes = transcribe::read_drum_notes(out.string());
    REQUIRE(!notes.empty());
    bool kick35 = false;
    for (const auto& e : notes) {
      CHECK(e.note != 36);
      kick35 |= e.note == 35;
    }
    CHECK(kick35);

    // The same engine and model in the plugin, with the same settings, gives the same notes:
    // vdrum-transcribe's default is the plugin with its look-ahead set to Render, and a song pass.
    Lv2TestHost host(44100.0);
    host.apply_preset("Full mix");
    host.set_control("note_kick", 35.f);
    host.set_control("lookahead", live ? 0.f : 1.f);
    auto audio = pattern_audio().channels;
    for (auto& ch : audio) ch.resize(ch.size() + 44100, 0.f);
    const auto plugin_notes = notes_of(host.run(audio, fixed_blocks(333)), 44100.0);
    REQUIRE(plugin_notes.size() == notes.size());
    for (size_t i = 0; i < notes.size(); ++i) {
      CHECK(plugin_notes[i].note == notes[i].note);
      CHECK(plugin_notes[i].time_s == Approx(notes[i].time_s).margin(1e-5));
    }
  }
}

TEST_CASE("transcribe: the song pass's repetition and second opinion only add notes, and --live has none", "[transcribe]") {
  size_t added = 0;
  for (const char* file : {"FluidR3_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_mix_44100.wav"}) {
    CAPTURE(file);
    const auto alone = notes_of_cli(file, "--no-song-pass --no-kick-template --metal-namer off --note-verifier off"),
               with_song = notes_of_cli(file, "--no-kick-template --metal-namer off --note-verifier off");
    REQUIRE(!alone.empty());
    CHECK(with_song.size() >= alone.size());
    for (const auto& e : alone) CHECK(has_note(with_song, e));
    added += with_song.size() - alone.size();
    CHECK(notes_of_cli(file, "--live --no-song-pass").size() == notes_of_cli(file, "--live").size());
  }
  // The offline model has weak peaks on the pattern, which repeats and which the live model hears
  // too: some become notes (on these dev kits they cost F3 0.01 to 0.04, measured 2026-12-22;
  // on the held-out songs and kits they gain, scripts/train/README.md).
  CHECK(added > 0);
}

TEST_CASE("transcribe: the kick template only drops kicks, the accompaniment's on a mix", "[transcribe]") {
  // With the song pass, the whole song's sure kicks judge; without it (the plugin's Render), the
  // sure kicks heard so far.
  const std::string mode = GENERATE(std::string(""), std::string("--no-song-pass"));
  CAPTURE(mode);
  size_t dropped = 0;
  for (const char* file : {"FluidR3_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_mix_44100.wav"}) {
    CAPTURE(file);
    const auto all = notes_of_cli(file, mode + " --no-kick-template --note-verifier off"),
               kept = notes_of_cli(file, mode + " --note-verifier off");
    for (const auto& e : kept) CHECK(has_note(all, e));
    for (const auto& e : all)
      if (!has_note(kept, e)) CHECK(score_class_of(e.note) == ScoreClass::KD);
    dropped += all.size() - kept.size();
    // What it drops is not a kick of the pattern: kick recall stays, precision does not fall.
    const ClassScore before = score_at(all).per_class[size_t(ScoreClass::KD)], after = score_at(kept).per_class[size_t(ScoreClass::KD)];
    CHECK(after.recall() == before.recall());
    CHECK(after.precision() >= before.precision());
  }
  // FluidR3's mix: the accompaniment's low notes and toms are heard as kicks (measured 2026-12-22:
  // the song pass drops 6, kick precision 0.63 -> 0.74; without it 8 go, 0.67 -> 0.84).
  CHECK(dropped > 0);
}

// By default the metal namer adds cymbals on hi-hat notes where it hears one, drops the cymbal
// notes it hears as hi-hats, names the others, and names each closed or open hi-hat again: the
// kicks, snares, toms and pedal hi-hats are the detector's notes, and its hi-hats stay hi-hats.
TEST_CASE("transcribe: by default the metal namer moves no hi-hat, and names the pattern's ride better", "[transcribe][accuracy]") {
  auto as_hi_hat = [](NoteEvent e) {  // closed and open alike
    if (e.note == 46) e.note = 42;
    return e;
  };
  double ride_gain = 0;
  for (const char* file : {"FluidR3_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_drums_44100.wav", "TimGM6mb_mix_44100.wav"}) {
    CAPTURE(file);
    const auto off = notes_of_cli(file, "--metal-namer off --note-verifier off"), named = notes_of_cli(file, "--note-verifier off");
    REQUIRE(!off.empty());
    std::vector<NoteEvent> named_hats;
    for (const auto& e : named) named_hats.push_back(as_hi_hat(e));
    for (const auto& e : off)
      if (score_class_of(e.note) != ScoreClass::CY) CHECK(has_note(named_hats, as_hi_hat(e)));
    std::vector<NoteEvent> off_hats;
    for (const auto& e : off) off_hats.push_back(as_hi_hat(e));
    for (const auto& e : named)
      if (score_class_of(e.note) != ScoreClass::CY) CHECK(has_note(off_hats, as_hi_hat(e)));
    // Measured 2026-12-25 on these dev kits (whose pieces the namer's training kits are made of),
    // ride F 0.607 -> 0.898, 0.554 -> 0.846, 0.710 -> 0.957, 0.792 -> 0.930; cymbal F up by 0.15
    // to 0.23.
    const TranscriptionScore before = score_at(off), after = score_at(named);
    INFO(before.report() << "\n" << after.report());
    CHECK(after.per_class[size_t(ScoreClass::CY)].f() >= before.per_class[size_t(ScoreClass::CY)].f() + 0.1);
    ride_gain += after.per_sound[size_t(DetectedSound::Ride)].f() - before.per_sound[size_t(DetectedSound::Ride)].f();
    // Closed hi-hat F 0.809 -> 0.903, 0.795 -> 0.818, 0.909 -> 0.926, 0.877 -> 0.877.
    CHECK(after.per_sound[size_t(DetectedSound::HiHatClosed)].f() >= before.per_sound[size_t(DetectedSound::HiHatClosed)].f());
  }
  CHECK(ride_gain >= 0.6);
}

TEST_CASE("transcribe: --metal-namer all renames only hi-hats and cymbals, and names the pattern's ride a ride", "[transcribe][accuracy]") {
  auto is_metal = [](const NoteEvent& e) {
    const auto c = score_class_of(e.note);
    return c == ScoreClass::HH || c == ScoreClass::CY;
  };
  for (const char* file : {"FluidR3_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_drums_44100.wav", "TimGM6mb_mix_44100.wav"}) {
    CAPTURE(file);
    const auto plain = notes_of_cli(file, "--metal-namer off --note-verifier off"),
               named = notes_of_cli(file, "--metal-namer all --note-verifier off");
    size_t plain_metals = 0, named_metals = 0;
    for (const auto& e : plain) {
      if (is_metal(e)) ++plain_metals;
      else CHECK(has_note(named, e));
    }
    for (const auto& e : named) {
      if (is_metal(e)) ++named_metals;
      else CHECK(has_note(plain, e));
    }
    CHECK(named_metals <= plain_metals);  // renamed, or merged with a note of the group it moved to
    // The pattern keeps time on a ride for three bars. On these dev kits (whose pieces the namer's
    // training kits are made of) the namer hears it: ride F 0.61 -> 0.90, 0.55 -> 0.85, 0.71 ->
    // 0.96, 0.79 -> 0.93, cymbal F up by 0.15 to 0.23 (measured 2026-12-25).
    const TranscriptionScore before = score_at(plain), after = score_at(named);
    INFO(before.report() << "\n" << after.report());
    CHECK(after.per_sound[size_t(DetectedSound::Ride)].f() >= before.per_sound[size_t(DetectedSound::Ride)].f() + 0.1);
    CHECK(after.per_class[size_t(ScoreClass::CY)].f() >= before.per_class[size_t(ScoreClass::CY)].f() + 0.1);
  }
  const Run moved = run_cli("'" + material("FluidR3_drums_44100.wav") + "' --metal-namer all --tsv -o '" + (scratch() / "namer.tsv").string() + "'");
  CHECK(moved.exit_code == 0);
  CHECK(moved.err.find("the metal namer moved ") != std::string::npos);
  // A live note cannot wait 280 ms; Render's (--no-song-pass) are named as they are decided, the
  // hi-hats kept where they are.
  const std::string out = " --tsv -o '" + (scratch() / "namer.tsv").string() + "'";
  const Run live = run_cli("'" + material("FluidR3_drums_44100.wav") + "' --metal-namer keep-hi-hats --live" + out);
  CHECK(live.exit_code != 0);
  CHECK(live.err.find("--metal-namer waits 280 ms after each note: not with --live") != std::string::npos);
  const Run all = run_cli("'" + material("FluidR3_drums_44100.wav") + "' --metal-namer all --no-song-pass" + out);
  CHECK(all.exit_code != 0);
  CHECK(all.err.find("--metal-namer all names the song pass's notes: not with --no-song-pass") != std::string::npos);
  CHECK(run_cli("'" + material("FluidR3_drums_44100.wav") + "' --metal-namer keep-hi-hats --no-song-pass" + out).exit_code == 0);
}

// Render (--no-song-pass, the plugin's) names and verifies each note as it is decided, from the
// bands it keeps: the notes the song pass's namer and verifier give over the whole recording's
// frames, applied to Render's own notes (the slow, obvious way).
TEST_CASE("transcribe: Render's metal namer and note verifier give the whole recording's naming and verifying of its notes", "[transcribe]") {
  for (const char* file : {"FluidR3_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_mix_44100.wav"}) {
    CAPTURE(file);
    const auto plain = notes_of_cli(file, "--no-song-pass --metal-namer off --note-verifier off"),
               heard = notes_of_cli(file, "--no-song-pass");
    const auto audio = dsp::tools::read_audio_file(material(file));
    const std::vector<float> frames = transcribe::hit_network_frames(dsp::test::mono_of(audio), audio.sample_rate);
    std::vector<transcribe::Candidate> notes;
    std::array<uint8_t, dsp::kDrumClassCount> class_notes{};
    std::array<bool, dsp::kDrumClassCount> enabled{};
    for (int c = 0; c < dsp::kDrumClassCount; ++c) {
      class_notes[size_t(c)] = dsp::kDrumClasses[size_t(c)].default_note;
      enabled[size_t(c)] = true;
    }
    for (const NoteEvent& e : plain)
      for (int c = 0; c < dsp::kDrumClassCount; ++c)
        if (class_notes[size_t(c)] == e.note) notes.push_back({e, dsp::group_of(dsp::DrumClass(c)), c, 1.f});
    REQUIRE(notes.size() == plain.size());
    transcribe::MetalNamer namer;
    namer.load(VDRUM_METAL_NAMER_PATH);
    transcribe::NoteVerifier verifier;
    verifier.load(VDRUM_NOTE_VERIFIER_PATH);
    const double min_interval_s = dsp::param_info(int(dsp::Param::MinIntervalMs)).def / 1000.0;
    const transcribe::MetalNaming named =
        transcribe::name_metals(notes, transcribe::MetalNamerUse::KeepHiHats, namer, frames, audio.sample_rate, class_notes, enabled, min_interval_s);
    CHECK(named.renamed + named.added + named.dropped > 0);
    CHECK(transcribe::verify_notes(notes, verifier, frames, audio.sample_rate) > 0);
    REQUIRE(heard.size() == notes.size());
    for (size_t i = 0; i < notes.size(); ++i) {
      INFO(i << ": " << heard[i].time_s << " " << int(heard[i].note) << " against " << notes[i].note.time_s << " " << int(notes[i].note.note));
      CHECK(heard[i].time_s == notes[i].note.time_s);
      CHECK(heard[i].note == notes[i].note.note);
      CHECK(heard[i].velocity == notes[i].note.velocity);
    }
  }
}

// Last, by default, the note verifier drops the notes it does not hear: it adds and renames none.
TEST_CASE("transcribe: the note verifier only drops notes, and the pattern's F3 and F5 rise", "[transcribe][accuracy]") {
  double f3_gain = 0;
  for (const char* file : {"FluidR3_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_drums_44100.wav", "TimGM6mb_mix_44100.wav"}) {
    CAPTURE(file);
    const auto all = notes_of_cli(file, "--note-verifier off"), heard = notes_of_cli(file, "");
    REQUIRE(!all.empty());
    CHECK(heard.size() < all.size());
    for (const auto& e : heard) CHECK(has_note(all, e));
    // Measured 2026-12-25 on these dev kits (whose pieces the verifier's training kits are made
    // of): F3 0.916 -> 0.962, 0.830 -> 0.925, 0.918 -> 0.979, 0.905 -> 0.979; F5 0.931 -> 0.962,
    // 0.823 -> 0.934, 0.872 -> 0.946, 0.886 -> 0.942.
    const TranscriptionScore before = score_at(all), after = score_at(heard);
    INFO(before.report() << "\n" << after.report());
    CHECK(after.f3() >= before.f3() + 0.03);
    CHECK(after.f5() >= before.f5());
    f3_gain += after.f3() - before.f3();
  }
  CHECK(f3_gain >= 0.2);
  const std::string good = "'" + material("FluidR3_drums_44100.wav") + "' --tsv -o '" + (scratch() / "verified.tsv").string() + "'";
  const Run dropped = run_cli(good);
  CHECK(dropped.exit_code == 0);
  CHECK(dropped.err.find("notes the note verifier did not hear dropped") != std::string::npos);
  // A live note cannot wait 280 ms; Render's (--no-song-pass, as the plugin's) do.
  const Run live = run_cli(good + " --note-verifier on --live");
  CHECK(live.exit_code != 0);
  CHECK(live.err.find("--note-verifier waits 280 ms after each note: not with --live") != std::string::npos);
  CHECK(run_cli(good + " --note-verifier off --live").exit_code == 0);
  const auto render_all = notes_of_cli("FluidR3_mix_44100.wav", "--no-song-pass --note-verifier off"),
             render_heard = notes_of_cli("FluidR3_mix_44100.wav", "--no-song-pass");
  CHECK(render_heard.size() < render_all.size());
  for (const auto& e : render_heard) CHECK(has_note(render_all, e));
}

TEST_CASE("transcribe: the Render look-ahead (the offline model) by default, the plugin's Live with --live", "[transcribe][accuracy]") {
  const fs::path out = scratch() / "models.tsv";
  // The latency must lie in (above, at_most] frames.
  auto f3_of = [&](const std::string& file, const std::string& mode, int above, int at_most) {
    const Run r = run_cli("'" + material(file) + "' " + mode + " --tsv -o '" + out.string() + "'");
    INFO(file << " " << mode << "\n" << r.err);
    REQUIRE(r.exit_code == 0);
    const size_t at = r.err.find("(latency ");
    REQUIRE(at != std::string::npos);
    const int latency = std::atoi(r.err.c_str() + at + 9);
    CHECK(r.err.find(" frames compensated)", at) != std::string::npos);
    CHECK(latency > above);
    CHECK(latency <= at_most);
    const TranscriptionScore s = score_at(transcribe::read_drum_notes(out.string()));
    INFO(s.report());
    CHECK(std::abs(s.median_offset_s()) <= 0.005);  // either latency is compensated exactly
    return s.f3();
  };
  // The offline model waits 70 ms into each hit: 26 hops of 128 frames less the onset's place in
  // its hop; the plugin's Live model at most 512 frames.
  // Measured (2026-12-18, the two-network offline model), F3 offline / live: FluidR3 drums
  // 0.964 / 0.721, mix 0.856 / 0.562; TimGM6mb drums 0.964 / 0.878, mix 0.962 / 0.802.
  double offline_sum = 0, live_sum = 0;
  for (const char* file : {"FluidR3_drums_44100.wav", "FluidR3_mix_44100.wav", "TimGM6mb_drums_44100.wav", "TimGM6mb_mix_44100.wav"}) {
    const double offline = f3_of(file, "", 25 * 128, 26 * 128), live = f3_of(file, "--live", 3 * 128, 512);
    CHECK(offline >= 0.65);
    offline_sum += offline;
    live_sum += live;
  }
  CHECK(offline_sum >= live_sum + 0.2);  // 0.78 measured over the four

  const Run both = run_cli("'" + material("FluidR3_drums_44100.wav") + "' --live --model '" + std::string(VDRUM_TEST_MATERIAL_DIR) +
                           "/../nothing.txt' --tsv -o '" + out.string() + "'");
  CHECK(both.exit_code != 0);
  CHECK(both.err.find("--live and --model") != std::string::npos);
}

TEST_CASE("transcribe: --score prints per-class precision, recall and F", "[transcribe]") {
  const fs::path est = scratch() / "score_est.tsv";
  REQUIRE(run_cli("'" + material("FluidR3_drums_44100.wav") + "' -q --tsv -o '" + est.string() + "'").exit_code == 0);
  const Run r = run_cli("--score '" + material("pattern.tsv") + "' '" + est.string() + "' --window 0.02");
  REQUIRE(r.exit_code == 0);
  for (const char* cls : {"KD", "SD", "HH", "TT", "CY"}) CHECK(r.out.find(cls) != std::string::npos);
  CHECK(r.out.find("F3=") != std::string::npos);
  CHECK(r.out.find("hihat_open") == std::string::npos);
  // --by-sound adds the detector's ten sounds, each scored on its own.
  const Run fine = run_cli("--score '" + material("pattern.tsv") + "' '" + est.string() + "' --by-sound");
  REQUIRE(fine.exit_code == 0);
  for (const char* sound : {"kick", "snare", "hihat_closed", "hihat_open", "hihat_pedal", "tom_high", "tom_mid",
                            "tom_floor", "crash", "ride"})
    CHECK(fine.out.find(std::string("\n") + sound + " ") != std::string::npos);
  // --confusion adds where each class's errors fall, a row per class; --json always has them.
  const Run conf = run_cli("--score '" + material("pattern.tsv") + "' '" + est.string() + "' --confusion");
  REQUIRE(conf.exit_code == 0);
  CHECK(conf.out.find("missed hits, by the nearest note of another class") != std::string::npos);
  CHECK(conf.out.find("false notes, by the nearest hit of another class") != std::string::npos);
  CHECK(conf.out.find("\nKD ") != std::string::npos);
  // Scoring the reference against itself is perfect; the reference as MIDI works too.
  const Run self = run_cli("--score '" + material("pattern.tsv") + "' '" + material("pattern_mix.mid") + "' --json");
  INFO(self.err);
  REQUIRE(self.exit_code == 0);
  CHECK(self.out.find("\"any_f\": 1.0000") != std::string::npos);
  CHECK(self.out.find("\"sounds\": {\"kick\": {\"f\": 1.0000") != std::string::npos);
  CHECK(self.out.find("\"missed_as\": {\"KD\": {\"KD\": 0, \"SD\": 0, \"HH\": 0, \"TT\": 0, \"CY\": 0, \"nothing\": 0}") !=
        std::string::npos);
  const Run bad = run_cli("--score '" + material("pattern.tsv") + "' '" + material("FluidR3_drums_44100.wav") + "'");
  CHECK(bad.exit_code != 0);
  CHECK(lines(bad.err) == 1);
}
