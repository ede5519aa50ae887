// percussion-detect.lv2 loaded from the build's bundle through lilv, as a host loads it.
#include <lv2/atom/atom.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>

#include "lv2_test_host.hpp"
#include "vdrum/dsp/parameters.hpp"
#include "test_material.hpp"

using namespace vdrum;
using namespace vdrum::test;

namespace {

constexpr double kRate = 44100.0;

std::vector<std::vector<float>> silence(size_t frames, size_t channels = 2) {
  return std::vector<std::vector<float>>(channels, std::vector<float>(frames, 0.f));
}

// The test material, padded with a second of silence so the last notes come out.
std::vector<std::vector<float>> pattern(const std::string& kit = "FluidR3", const std::string& part = "drums",
                                        int rate = 44100) {
  auto audio = pattern_audio(kit, part, rate).channels;
  for (auto& ch : audio) ch.resize(ch.size() + size_t(rate), 0.f);
  return audio;
}

// Splices b after a.
std::vector<std::vector<float>> concat(std::vector<std::vector<float>> a, const std::vector<std::vector<float>>& b) {
  for (size_t c = 0; c < a.size(); ++c) a[c].insert(a[c].end(), b[c].begin(), b[c].end());
  return a;
}

}  // namespace

TEST_CASE("bundle: the plugin loads through lilv with its ports and the table's defaults", "[plugin]") {
  Lv2TestHost host(kRate);
  const auto symbols = host.port_symbols();
  REQUIRE(symbols.size() == size_t(4 + dsp::kParamCount));
  CHECK(symbols[0] == "in_left");
  CHECK(symbols[1] == "in_right");
  CHECK(symbols[2] == "midi_out");
  CHECK(symbols[3] == "latency");
  for (int i = 0; i < dsp::kParamCount; ++i) {
    CHECK(symbols[size_t(4 + i)] == dsp::param_symbol(i));
    CHECK(host.port_default(dsp::param_symbol(i)) == Approx(dsp::param_info(i).def));
  }
}

TEST_CASE("bundle: sample rates 22.05 to 192 kHz instantiate, others are refused", "[plugin]") {
  for (double rate : {22050.0, 44100.0, 48000.0, 88200.0, 96000.0, 192000.0}) CHECK(Lv2TestHost::instantiates(rate));
  CHECK_FALSE(Lv2TestHost::instantiates(8000.0));
  CHECK_FALSE(Lv2TestHost::instantiates(384000.0));
}

TEST_CASE("presets: Drum bus and Full mix restore through lilv to the values of kPresets", "[plugin]") {
  for (const dsp::Preset& preset : dsp::kPresets) {
    Lv2TestHost host(kRate);
    host.set_control("note_kick", 60.f);  // a preset sets every port, so this goes back to default
    host.apply_preset(std::string(preset.label));
    for (int i = 0; i < dsp::kParamCount; ++i) {
      float expected = dsp::param_info(i).def;
      for (const auto& v : preset.values)
        if (v.symbol == dsp::param_symbol(i)) expected = v.value;
      INFO(preset.label << " " << dsp::param_symbol(i));
      CHECK(host.control(dsp::param_symbol(i)) == Approx(expected));
    }
  }
}

TEST_CASE("latency: reported on the latency port, at most 512 frames at 44.1 kHz", "[plugin]") {
  Lv2TestHost host(kRate);
  const RunResult r = host.run(silence(4096), fixed_blocks(256));
  CHECK(r.latency_frames >= 0.f);
  CHECK(r.latency_frames <= 512.f);
  CHECK(r.latency_frames == std::round(r.latency_frames));
}

TEST_CASE("look-ahead: Render runs the offline model, with its latency, on the hits at any block size", "[plugin][accuracy]") {
  std::vector<MidiOut> fluid_render;
  float render_latency = 0.f;
  for (const std::string kit : {"FluidR3", "TimGM6mb"}) {
    Lv2TestHost live(kRate), render(kRate);
    render.set_control("lookahead", 1.f);
    const RunResult l = live.run(pattern(kit, "mix"), fixed_blocks(256));
    const RunResult r = render.run(pattern(kit, "mix"), fixed_blocks(256));
    // Live: at most 512 frames (the onset's hop and the look-ahead less the onset's place in its
    // hop); Render: 96 hops of 128 frames less it, the last frame its metal namer and note verifier
    // hear (their bins end 96 frames after the onset's; the offline model decides 26 hops after it).
    CHECK(l.latency_frames > 3 * 128.f);
    CHECK(l.latency_frames <= 512.f);
    CHECK(r.latency_frames > 95 * 128.f);
    CHECK(r.latency_frames <= 96 * 128.f);
    const TranscriptionScore sl = score_at(notes_of(l, kRate)), sr = score_at(notes_of(r, kRate));
    INFO(kit << "\nlive:\n" << sl.report() << "render:\n" << sr.report());
    CHECK(std::abs(sr.median_offset_s()) <= 0.005);  // latency compensated: on the hits
    // Measured (2026-12-22), F3 render / live on the mixes: FluidR3 0.855 / 0.793, TimGM6mb 0.919 / 0.820.
    CHECK(sr.f3() >= sl.f3() + 0.05);
    Lv2TestHost odd(kRate);
    odd.set_control("lookahead", 1.f);
    CHECK(odd.run(pattern(kit, "mix"), random_blocks(8192, 5)).midi == r.midi);
    if (kit == "FluidR3") fluid_render = r.note_ons();
    render_latency = r.latency_frames;
  }
  // A switch starts detection afresh at the new latency: from there on, the notes of a plugin
  // that ran Render from the start.
  Lv2TestHost host(kRate);
  host.run(pattern("FluidR3", "mix"), fixed_blocks(256));
  host.set_control("lookahead", 1.f);
  const RunResult after = host.run(pattern("FluidR3", "mix"), fixed_blocks(256));
  CHECK(after.latency_frames == render_latency);
  REQUIRE_FALSE(fluid_render.empty());
  CHECK(after.note_ons() == fluid_render);
}

TEST_CASE("pattern: drums alone give notes of the right classes at the right times", "[plugin][accuracy]") {
  for (const std::string kit : {"FluidR3", "TimGM6mb"}) {
    Lv2TestHost host(kRate);
    const RunResult r = host.run(pattern(kit), fixed_blocks(256));
    const TranscriptionScore s = score_at(notes_of(r, kRate));
    INFO(kit << "\n" << s.report());
    for (const MidiOut& m : r.note_ons()) CHECK(m.status == 0x99);  // note-on, channel 10 by default
    // Floors on this deterministic material, just under what the engine of dsp c8c0734
    // reaches (FluidR3: onsets F 0.90, F3 0.65, F5 0.58; TimGM6mb: 0.95, 0.77, 0.61):
    // regression guards, to be raised as it improves.
    CHECK(s.any.f() >= 0.85);
    CHECK(s.f3() >= 0.60);
    CHECK(s.f5() >= 0.50);
    CHECK(s.per_class[size_t(ScoreClass::KD)].recall() >= 0.85);
    // Latency compensated: the notes sit on the hits.
    CHECK(std::abs(s.median_offset_s()) <= 0.005);
  }
}

TEST_CASE("pattern: in a mix with piano bass and chords the drums are still found", "[plugin][accuracy]") {
  Lv2TestHost host(kRate);
  host.apply_preset("Full mix");
  const RunResult r = host.run(pattern("FluidR3", "mix"), fixed_blocks(256));
  const TranscriptionScore s = score_at(notes_of(r, kRate));
  INFO(s.report());
  CHECK(s.f3() >= 0.50);  // 0.54 now
  CHECK(s.f5() >= 0.50);  // 0.58 now
  CHECK(s.any.precision() >= 0.85);  // the piano must not turn into drum notes
}

TEST_CASE("pattern: the piano bass and chords alone give Render no note and Live few", "[plugin][accuracy]") {
  // 40 bass notes and 20 three-note chords (make_test_pattern's accompaniment). Render hears
  // 280 ms of each note and makes none of them. Live decides 9 ms into each onset, where a piano's
  // attack may pass for a kick or a snare: 31 notes (FluidR3) and 17 (TimGM6mb) with the live model
  // shipped until 2026-12-25, 6 and 7 with the one trained on the dev songs' accompaniments alone
  // (by default and with "Full mix" alike within 1). These ceilings guard against worse; the aim
  // is none (held-out songs' accompaniments: bench/README.md).
  const std::map<std::string, size_t> live_ceiling = {{"FluidR3", 8}, {"TimGM6mb", 9}};
  for (const auto& [kit, ceiling] : live_ceiling) {
    Lv2TestHost render(kRate);
    render.set_control("lookahead", 1.f);
    CHECK(render.run(pattern(kit, "acc"), fixed_blocks(256)).note_ons().empty());
    for (const char* preset : {"", "Full mix"}) {
      Lv2TestHost live(kRate);
      if (*preset) live.apply_preset(preset);
      const size_t notes = live.run(pattern(kit, "acc"), fixed_blocks(256)).note_ons().size();
      INFO(kit << " Live " << preset << ": " << notes << " notes");
      CHECK(notes <= ceiling);
    }
  }
}

TEST_CASE("pattern: at 48 kHz the notes are as good", "[plugin][accuracy]") {
  Lv2TestHost host(48000.0);
  const RunResult r = host.run(pattern("FluidR3", "drums", 48000), fixed_blocks(256));
  const TranscriptionScore s = score_at(notes_of(r, 48000.0));
  INFO(s.report());
  CHECK(s.any.f() >= 0.85);  // 0.91 now
  CHECK(s.f3() >= 0.50);     // 0.59 now
  CHECK(std::abs(s.median_offset_s()) <= 0.005);
}

// Linear interpolation: plenty for onsets, and it keeps the test free of a resampler.
std::vector<std::vector<float>> resampled(const std::vector<std::vector<float>>& audio, double from, double to) {
  std::vector<std::vector<float>> out;
  for (const auto& ch : audio) {
    std::vector<float> o(size_t(double(ch.size()) * to / from));
    for (size_t i = 0; i < o.size(); ++i) {
      const double x = double(i) * from / to;
      const size_t k = std::min(size_t(x), ch.size() - 2);
      const float f = float(x - double(k));
      o[i] = ch[k] * (1 - f) + ch[k + 1] * f;
    }
    out.push_back(std::move(o));
  }
  return out;
}

TEST_CASE("pattern: at 22.05 kHz and 192 kHz (resampled) the hits are still found", "[plugin][accuracy]") {
  const auto audio = pattern("FluidR3", "drums", 48000);
  for (double rate : {22050.0, 192000.0}) {
    Lv2TestHost host(rate);
    const RunResult r = host.run(resampled(audio, 48000.0, rate), fixed_blocks(512));
    const TranscriptionScore s = score_at(notes_of(r, rate));
    INFO(rate << " Hz\n" << s.report());
    CHECK(s.any.f() >= 0.80);  // 0.87 at 22.05 kHz, 0.91 at 192 kHz now
    CHECK(std::abs(s.median_offset_s()) <= 0.005);
  }
}

TEST_CASE("notes: each note-on has its note-off note_length later, on the chosen channel", "[plugin]") {
  Lv2TestHost host(kRate);
  host.set_control("note_length", 20.f);
  host.set_control("channel", 3.f);
  const RunResult r = host.run(pattern(), random_blocks(700, 7));
  REQUIRE(r.sequence_ok);
  const auto length = uint64_t(std::lround(20.0 * kRate / 1000.0));
  std::vector<MidiOut> ons, offs;
  for (const MidiOut& m : r.midi) {
    CHECK((m.status & 0x0F) == 2);  // channel 3 as users count
    (m.note_on() ? ons : offs).push_back(m);
  }
  REQUIRE(!ons.empty());
  REQUIRE(ons.size() == offs.size());
  // Notes of the same number never overlap here (hits of one drum are > 20 ms apart),
  // so each note-on's off is the first off of that note after it.
  size_t exact = 0;
  for (const MidiOut& on : ons) {
    for (const MidiOut& off : offs)
      if (off.data1 == on.data1 && off.frame > on.frame) {
        exact += off.frame == on.frame + length;
        break;
      }
  }
  CHECK(exact == ons.size());
}

TEST_CASE("notes: with long notes a retriggered note is ended first - on and off always alternate", "[plugin]") {
  Lv2TestHost host(kRate);
  host.set_control("note_length", 500.f);  // longer than the gap between hits of a drum
  const RunResult r = host.run(pattern(), random_blocks(1500, 5));
  REQUIRE(r.sequence_ok);
  std::map<int, bool> sounding;
  size_t ons = 0, retriggers = 0;
  for (size_t i = 0; i < r.midi.size(); ++i) {
    const MidiOut& m = r.midi[i];
    bool& on = sounding[m.data1];
    INFO("event " << i << " note " << int(m.data1) << " at frame " << m.frame);
    if (m.note_on()) {
      CHECK_FALSE(on);
      on = true;
      ++ons;
    } else {
      CHECK(on);
      on = false;
      retriggers += i + 1 < r.midi.size() && r.midi[i + 1].frame == m.frame && r.midi[i + 1].data1 == m.data1;
    }
  }
  for (const auto& [note, on] : sounding) CHECK_FALSE(on);  // the trailing second of silence ends them all
  CHECK(ons > 20);
  CHECK(retriggers > 0);
}

TEST_CASE("activate: deactivate and activate start afresh, giving the same notes again", "[plugin]") {
  Lv2TestHost host(kRate);
  const auto audio = pattern();
  const RunResult first = host.run(audio, fixed_blocks(256));
  host.activate();
  const RunResult second = host.run(audio, fixed_blocks(256));
  REQUIRE(!first.midi.empty());
  CHECK(second.midi == first.midi);
}

TEST_CASE("notes: a disabled class is silent, a note number is followed", "[plugin]") {
  Lv2TestHost host(kRate);
  host.set_control("enable_snare", 0.f);
  host.set_control("note_kick", 35.f);
  const RunResult r = host.run(pattern(), fixed_blocks(512));
  bool kick35 = false;
  for (const MidiOut& m : r.note_ons()) {
    CHECK(m.data1 != 38);
    CHECK(m.data1 != 36);
    kick35 |= m.data1 == 35;
  }
  CHECK(kick35);
}

TEST_CASE("blocks: sizes 1, 64, 1000 and random give identical MIDI at identical frames", "[plugin]") {
  const auto audio = pattern();
  Lv2TestHost reference_host(kRate);
  const RunResult reference = reference_host.run(audio, fixed_blocks(256));
  REQUIRE(reference.note_ons().size() > 20);
  struct Case {
    const char* name;
    BlockSizes blocks;
  };
  for (const Case& c : {Case{"1", fixed_blocks(1)}, Case{"64", fixed_blocks(64)}, Case{"1000", fixed_blocks(1000)},
                        Case{"8192", fixed_blocks(8192)},
                        Case{"random 1..8192", random_blocks(8192, 1)}, Case{"random 1..300", random_blocks(300, 2)}}) {
    Lv2TestHost host(kRate);
    const RunResult r = host.run(audio, c.blocks);
    INFO("block size " << c.name);
    CHECK(r.sequence_ok);
    CHECK(r.midi == reference.midi);
  }
}

TEST_CASE("realtime: run() makes no allocation, free or lock", "[plugin]") {
  Lv2TestHost host(kRate);
  const RunResult r = host.run(pattern(), random_blocks(4096, 3));
  REQUIRE(!r.note_ons().empty());
  CHECK(r.in_run.allocs == 0);
  CHECK(r.in_run.frees == 0);
  CHECK(r.in_run.locks == 0);
  // Every control changed between blocks: set_param is on the audio thread too.
  for (int i = 0; i < dsp::kParamCount; ++i) {
    const auto info = dsp::param_info(i);
    host.set_control(dsp::param_symbol(i), info.def == info.max ? info.min : info.max);
  }
  const RunResult changed = host.run(pattern(), random_blocks(4096, 4));
  CHECK(changed.in_run.allocs == 0);
  CHECK(changed.in_run.frees == 0);
  CHECK(changed.in_run.locks == 0);
  // Render on a mix, every drum on: its kick template's FFTs and the live model beside it.
  Lv2TestHost render(kRate);
  render.set_control("lookahead", 1.f);
  const RunResult rendered = render.run(pattern("FluidR3", "mix"), random_blocks(4096, 5));
  REQUIRE(!rendered.note_ons().empty());
  CHECK(rendered.in_run.allocs == 0);
  CHECK(rendered.in_run.frees == 0);
  CHECK(rendered.in_run.locks == 0);
}

TEST_CASE("realtime: the hook counts allocations when there are some", "[plugin]") {
  void* (*volatile allocate)(size_t) = std::malloc;  // volatile: the call cannot be elided
  start_counting();
  void* p = allocate(100);
  std::free(p);
  const AllocCounts c = stop_counting();
  CHECK(c.allocs >= 1);
  CHECK(c.frees >= 1);
}

TEST_CASE("input: silence and DC produce no notes", "[plugin]") {
  Lv2TestHost host(kRate);
  CHECK(host.run(silence(size_t(kRate * 3)), fixed_blocks(256)).note_ons().empty());
  auto dc = silence(size_t(kRate * 3));
  for (auto& ch : dc) std::fill(ch.begin(), ch.end(), 0.5f);
  Lv2TestHost dc_host(kRate);
  CHECK(dc_host.run(dc, fixed_blocks(256)).note_ons().empty());
  auto tiny = silence(size_t(kRate * 2));  // denormal-sized input
  for (auto& ch : tiny) std::fill(ch.begin(), ch.end(), 1e-39f);
  Lv2TestHost tiny_host(kRate);
  CHECK(tiny_host.run(tiny, fixed_blocks(256)).note_ons().empty());
}

TEST_CASE("input: NaN and Inf produce no notes and do not poison the state", "[plugin]") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  auto bad = silence(size_t(kRate * 2));
  for (size_t i = 0; i < bad[0].size(); ++i) {
    bad[0][i] = i % 3 == 0 ? nan : i % 3 == 1 ? inf : -inf;
    bad[1][i] = i % 2 ? nan : -inf;
  }
  Lv2TestHost host(kRate);
  const RunResult r = host.run(concat(bad, pattern()), fixed_blocks(256));
  // Nothing during the bad input (allowing the detector's latency)...
  const auto bad_end = uint64_t(bad[0].size()) + uint64_t(r.latency_frames);
  for (const MidiOut& m : r.note_ons()) CHECK(m.frame >= bad_end);
  // ...and the real hits after it come out exactly as after as much silence: the bad samples
  // read as silence and leave nothing behind. (Not against a fresh run: 2 s is not a whole
  // number of hops, so there the hop grid falls elsewhere on the hits.)
  Lv2TestHost quiet_host(kRate);
  CHECK(r.midi == quiet_host.run(concat(silence(bad[0].size()), pattern()), fixed_blocks(256)).midi);
  std::vector<NoteEvent> shifted = notes_of(r, kRate);
  for (auto& e : shifted) e.time_s -= double(bad[0].size()) / kRate;
  const auto after = score_at(shifted);
  INFO(after.report());
  CHECK(after.any.f() >= 0.85);  // the pattern test's floor
}

// 300 ms bursts of white noise in silence, `count` of them `period_s` apart, their RMS levels
// taking turns; by default five loud ones.
struct NoiseBursts {
  std::vector<std::vector<float>> audio;
  std::vector<size_t> starts;
  size_t length = size_t(kRate * 0.3);
  explicit NoiseBursts(size_t count = 5, double period_s = 1.1, std::vector<float> rms = {0.2f}, unsigned seed = 11)
      : audio(silence(size_t(kRate * (0.5 + period_s * double(count))))) {
    std::mt19937 rng(seed);
    for (size_t b = 0; b < count; ++b) {
      std::normal_distribution<float> noise(0.f, rms[b % rms.size()]);
      starts.push_back(size_t(kRate * (0.5 + double(b) * period_s)));
      for (size_t i = 0; i < length; ++i)
        for (auto& ch : audio) ch[starts.back() + i] = noise(rng);
    }
  }
};

TEST_CASE("input: white-noise bursts give a bounded number of notes, none outside the bursts", "[plugin]") {
  const NoiseBursts bursts;
  Lv2TestHost host(kRate);
  const RunResult r = host.run(bursts.audio, fixed_blocks(256));
  CHECK(!r.note_ons().empty());  // a burst is an attack
  std::vector<int> per_burst(bursts.starts.size(), 0);
  for (const MidiOut& m : r.note_ons()) {
    const double hit = double(m.frame) - r.latency_frames;
    bool inside = false;
    for (size_t b = 0; b < bursts.starts.size(); ++b) {
      const double s = double(bursts.starts[b]);
      if (hit >= s - 0.01 * kRate && hit <= s + double(bursts.length) + 0.06 * kRate) {
        inside = true;
        ++per_burst[b];
      }
    }
    INFO("note " << int(m.data1) << " at " << hit / kRate << " s");
    CHECK(inside);
  }
  // No runaway retriggering (min_interval alone would allow 10 notes per drum per burst).
  for (int n : per_burst) CHECK(n <= dsp::kDrumClassCount);
}

// Inside a burst of white noise, once the network's 93 ms context is full of noise, a note is a
// false one. Five bursts cannot see a rare one: every model measured fires in a few bursts in a
// hundred (scripts/train/README.md, "Steady noise counted"), so the check counts them over a
// hundred bursts at each of two levels, -14 and -34 dBFS, for both models (Live and Render) and
// both sources. Measured: Live 6 and 6, Render 1 and 1 (Drum bus, Full mix); the models of
// before 2026-12-24 gave Live 12 and 19, Render 16 and 16. None is the goal; the bound holds
// what we have.
TEST_CASE("input: steady noise inside a burst seldom retriggers notes", "[plugin]") {
  constexpr size_t kBursts = 200;
  const NoiseBursts bursts(kBursts, 0.8, {0.2f, 0.02f}, 24);
  for (float lookahead : {0.f, 1.f})
    for (float source : {0.f, 1.f}) {
      Lv2TestHost host(kRate);
      host.set_control("lookahead", lookahead);
      host.set_control("source", source);
      const RunResult r = host.run(bursts.audio, fixed_blocks(256));
      int in_steady_noise = 0;
      for (const MidiOut& m : r.note_ons()) {
        const double hit = double(m.frame) - r.latency_frames;
        bool near_start = false;
        for (size_t s : bursts.starts) near_start |= hit >= double(s) - 0.01 * kRate && hit <= double(s) + 0.06 * kRate;
        if (!near_start) {
          ++in_steady_noise;
          UNSCOPED_INFO("note " << int(m.data1) << " at " << hit / kRate << " s");
        }
      }
      INFO("look-ahead " << lookahead << ", source " << source << ": " << in_steady_noise << " notes in the steady noise of "
                         << kBursts << " bursts");
      CHECK(in_steady_noise <= 10);
    }
}

TEST_CASE("output: a small atom buffer is never overrun, and the notes that fit come out", "[plugin]") {
  // Room for the sequence header and two MIDI events (16-byte event header + 8 bytes).
  const uint32_t capacity = uint32_t(sizeof(LV2_Atom_Sequence) + 2 * 24);
  Lv2TestHost host(kRate, 8192, capacity);
  const RunResult r = host.run(pattern(), fixed_blocks(8192));
  CHECK(r.sequence_ok);
  CHECK(!r.note_ons().empty());
}

TEST_CASE("mono: with the right input unconnected the left input alone is analysed", "[plugin]") {
  auto audio = pattern();
  std::vector<std::vector<float>> mono{audio[0]};
  for (size_t i = 0; i < mono[0].size(); ++i) mono[0][i] = 0.5f * (audio[0][i] + audio[1][i]);
  Lv2TestHost host(kRate);
  const TranscriptionScore s = score_at(notes_of(host.run(mono, fixed_blocks(256)), kRate));
  INFO(s.report());
  CHECK(s.any.f() >= 0.85);
  CHECK(s.f3() >= 0.60);
}
