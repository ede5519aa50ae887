// Standard MIDI File reading and writing: what the standard allows, read right.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>

#include "smf_bytes.hpp"
#include "vdrum/smf.hpp"

using namespace vdrum;
using namespace smf_bytes;

namespace {

MidiSong parse(const Bytes& b) { return parse_smf(b.data(), b.size()); }

std::vector<NoteEvent> groove(int bars) {
  std::vector<NoteEvent> n;
  for (int i = 0; i < bars * 16; ++i) {
    const double t = i * 0.125;  // sixteenths at 120 bpm
    n.push_back({t, -1, 0.05, kGmDrumChannel, 42, uint8_t(60 + (i % 4) * 15)});
    if (i % 8 == 0) n.push_back({t, -1, 0.1, kGmDrumChannel, 36, 110});
    if (i % 8 == 4) n.push_back({t, -1, 0.1, kGmDrumChannel, 38, 100});
  }
  return n;
}

}  // namespace

TEST_CASE("writing a file and reading it back gives the same events", "[smf]") {
  const std::vector<NoteEvent> in = groove(4);
  for (int format : {0, 1}) {
    for (int tpq : {96, 480, 960}) {
      INFO("format " << format << ", " << tpq << " ticks per quarter");
      SmfWriteOptions opt;
      opt.format = format;
      opt.ticks_per_quarter = tpq;
      const std::vector<uint8_t> bytes = encode_smf(in, opt);
      const MidiSong s = parse_smf(bytes.data(), bytes.size());
      CHECK(s.format == format);
      CHECK(s.track_count == (format == 0 ? 1 : 2));
      CHECK(s.ticks_per_quarter == tpq);
      const double tick_s = 0.5 / tpq;
      REQUIRE(s.notes.size() == in.size());
      // The writer orders notes by time; equal times keep the input order.
      for (size_t i = 0; i < in.size(); ++i) {
        CHECK(s.notes[i].time_s == Approx(in[i].time_s).margin(tick_s / 2));
        CHECK(s.notes[i].duration_s == Approx(in[i].duration_s).margin(tick_s));
        CHECK(s.notes[i].note == in[i].note);
        CHECK(s.notes[i].velocity == in[i].velocity);
        CHECK(s.notes[i].channel == in[i].channel);
        CHECK(s.notes[i].tick >= 0);
      }
    }
  }
}

TEST_CASE("the writer puts notes on a chosen channel and keeps odd times", "[smf]") {
  std::vector<NoteEvent> in{{0.0123, -1, 0.0, 3, 38, 1}, {7.777, -1, 0.2, 5, 81, 127}, {1.5, -1, 0.0, 9, 35, 64}};
  SmfWriteOptions opt;
  opt.channel = 9;
  opt.bpm = 97.0;
  const auto bytes = encode_smf(in, opt);
  const MidiSong s = parse_smf(bytes.data(), bytes.size());
  REQUIRE(s.notes.size() == 3);
  CHECK(s.notes[0].time_s == Approx(0.0123).margin(1e-3));
  CHECK(s.notes[1].time_s == Approx(1.5).margin(1e-3));
  CHECK(s.notes[2].time_s == Approx(7.777).margin(1e-3));
  CHECK(s.notes[2].duration_s == Approx(0.2).margin(1e-3));
  CHECK(s.notes[0].duration_s == Approx(opt.default_duration_s).margin(1e-3));
  for (const NoteEvent& n : s.notes) CHECK(n.channel == 9);
  CHECK(s.tempo_map.front().us_per_quarter == 618557);
}

TEST_CASE("write_smf writes a file atomically and refuses what it cannot write", "[smf]") {
  const auto path = std::filesystem::temp_directory_path() / "vdrum_test_write.mid";
  write_smf(path.string(), groove(1));
  const MidiSong s = read_smf(path.string());
  CHECK(s.notes.size() == groove(1).size());
  CHECK_FALSE(std::filesystem::exists(path.string() + ".part"));
  std::filesystem::remove(path);
  CHECK_THROWS_WITH(write_smf("/nonexistent-dir/x.mid", groove(1)), Catch::Contains("cannot write"));
  CHECK_THROWS_AS(encode_smf({{-1.0, -1, 0, 9, 36, 100}}), std::invalid_argument);
  CHECK_THROWS_AS(encode_smf({{1.0, -1, 0, 9, 36, 0}}), std::invalid_argument);
  SmfWriteOptions bad;
  bad.format = 2;
  CHECK_THROWS_AS(encode_smf({}, bad), std::invalid_argument);
}

TEST_CASE("running status, velocity-0 note-offs, meta and sysex events", "[smf]") {
  // Track: text meta, note-on ch 10 with running status for two more notes, a sysex
  // (cancels running status), an explicit note-off, a note-on vel 0 as note-off.
  const Bytes f = cat({header(0, 1, 96),
                       track({0x00, 0xFF, 0x01, 0x03, 'a', 'b', 'c',  //
                              0x00, 0x99, 36, 100,                     // note-on, status byte
                              0x00, 42, 80,                            // running status
                              0x30, 36, 0,                             // running: vel 0 = note-off
                              0x00, 0xFF, 0x7F, 0x02, 0x00, 0x01,      // sequencer meta: keeps running status
                              0x00, 38, 90,                            // running status across the meta
                              0x10, 0xF0, 0x03, 0x7E, 0x09, 0xF7,      // sysex
                              0x00, 0x89, 42, 64,                      // note-off, status byte
                              0x10, 0x89, 38, 0,                       //
                              0x00, 0xC9, 5,                           // program change: one data byte
                              0x00, 0xFF, 0x2F, 0x00})});
  const MidiSong s = parse(f);
  REQUIRE(s.notes.size() == 3);
  CHECK(s.notes[0].note == 36);
  CHECK(s.notes[1].note == 42);
  CHECK(s.notes[2].note == 38);
  CHECK(s.notes[2].time_s == Approx(0.25));           // 48 ticks at 96 tpq, 120 bpm
  CHECK(s.notes[0].duration_s == Approx(0.25));       // ended by the velocity-0 note-on
  CHECK(s.notes[1].duration_s == Approx(64 * 0.5 / 96));
  CHECK(s.notes[2].duration_s == Approx(32 * 0.5 / 96));
  for (const auto& n : s.notes) CHECK(n.channel == 9);
}

TEST_CASE("tempo maps: tempo changes in a format 1 tempo track apply to every track", "[smf]") {
  // 96 tpq; tempo 120 bpm, then at tick 96 (0.5 s) 60 bpm, at tick 192 (1.5 s) 240 bpm.
  const Bytes f = cat({header(1, 2, 96),
                       track({0x00, 0xFF, 0x51, 0x03, 0x07, 0xA1, 0x20,         // 500000
                              0x60, 0xFF, 0x51, 0x03, 0x0F, 0x42, 0x40,         // 1000000
                              0x60, 0xFF, 0x51, 0x03, 0x03, 0xD0, 0x90,         // 250000
                              0x00, 0xFF, 0x2F, 0x00}),
                       track({0x00, 0x99, 36, 100,                               // tick 0
                              0x81, 0x40, 0x99, 38, 100,                         // tick 192
                              0x60, 0x99, 42, 100,                               // tick 288
                              0x00, 0xFF, 0x2F, 0x00})});
  const MidiSong s = parse(f);
  REQUIRE(s.tempo_map.size() == 3);
  CHECK(s.tempo_map[1].time_s == Approx(0.5));
  CHECK(s.tempo_map[2].time_s == Approx(1.5));
  REQUIRE(s.notes.size() == 3);
  CHECK(s.notes[0].time_s == Approx(0.0));
  CHECK(s.notes[1].time_s == Approx(1.5));
  CHECK(s.notes[1].tick == 192);
  CHECK(s.notes[2].time_s == Approx(1.75));
  CHECK(s.duration_s == Approx(1.75));
}

TEST_CASE("SMPTE division, unknown chunks and the RIFF wrapper", "[smf]") {
  // 25 fps, 40 ticks a frame: 1000 ticks a second.
  const Bytes smpte = cat({header(0, 1, (0xE7 << 8) | 40),
                           track({0x00, 0x99, 36, 100, 0x87, 0x68, 0x99, 38, 100, 0x00, 0xFF, 0x2F, 0x00})});
  const MidiSong s = parse(smpte);
  CHECK(s.ticks_per_quarter == 0);
  REQUIRE(s.notes.size() == 2);
  CHECK(s.notes[1].time_s == Approx(1.0));

  Bytes with_alien = cat({header(0, 1, 96), Bytes{'X', 'F', 'I', 'H', 0, 0, 0, 2, 1, 2},
                          track({0x00, 0x99, 36, 100, 0x00, 0xFF, 0x2F, 0x00})});
  CHECK(parse(with_alien).notes.size() == 1);

  const Bytes inner = cat({header(0, 1, 96), track({0x00, 0x99, 40, 1, 0x00, 0xFF, 0x2F, 0x00})});
  Bytes riff{'R', 'I', 'F', 'F', 0, 0, 0, 0, 'R', 'M', 'I', 'D', 'd', 'a', 't', 'a',
             uint8_t(inner.size()), 0, 0, 0};
  riff.insert(riff.end(), inner.begin(), inner.end());
  const MidiSong r = parse(riff);
  REQUIRE(r.notes.size() == 1);
  CHECK(r.notes[0].note == 40);
}

TEST_CASE("notes on the drum channel and on a chosen channel", "[smf]") {
  const Bytes f = cat({header(0, 1, 96), track({0x00, 0x99, 36, 100, 0x00, 0x90, 60, 100, 0x00, 0x93, 62, 90,
                                                0x00, 0xFF, 0x2F, 0x00})});
  const MidiSong s = parse(f);
  CHECK(notes_on_channel(s.notes, kGmDrumChannel).size() == 1);
  CHECK(notes_on_channel(s.notes, 3).size() == 1);
  CHECK(notes_on_channel(s.notes, 3)[0].note == 62);
  CHECK(notes_on_channel(s.notes, 7).empty());
}
