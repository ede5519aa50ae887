// Decoding OSC drum notes: the accepted forms, and everything else counted and ignored.
#include <catch2/catch.hpp>

#include <array>
#include <random>

#include "osc_packets.hpp"
#include "vdrum/osc_notes.hpp"

using namespace vdrum::osc;
namespace pk = osc_packets;

namespace {

struct Decoded {
  std::vector<OscNote> notes;
  OscDecodeStats stats;
};

Decoded decode(const pk::Bytes& b) {
  Decoded d;
  decode_osc_packet(b.data(), b.size(), d.notes, d.stats);
  return d;
}

}  // namespace

TEST_CASE("/note ,iii: channel 1..16, note, velocity - velocity 0 is a note-off", "[osc]") {
  Decoded d = decode(pk::note(10, 38, 101));
  REQUIRE(d.notes.size() == 1);
  CHECK(d.notes[0].note.channel == 9);
  CHECK(d.notes[0].note.note == 38);
  CHECK(d.notes[0].note.velocity == 101);
  CHECK_FALSE(d.notes[0].note_off);
  CHECK(d.notes[0].timetag == kTimetagImmediately);
  d = decode(pk::note(1, 36, 0));
  REQUIRE(d.notes.size() == 1);
  CHECK(d.notes[0].note_off);
  CHECK(d.notes[0].note.channel == 0);
  CHECK(d.stats.rejected() == 0);
}

TEST_CASE("/midi ,m: note-on, note-off, and other messages are not notes", "[osc]") {
  Decoded d = decode(pk::midi(0x99, 42, 77));
  REQUIRE(d.notes.size() == 1);
  CHECK(d.notes[0].note.channel == 9);
  CHECK(d.notes[0].note.note == 42);
  CHECK(d.notes[0].note.velocity == 77);
  d = decode(pk::midi(0x89, 42, 64));
  REQUIRE(d.notes.size() == 1);
  CHECK(d.notes[0].note_off);
  d = decode(pk::midi(0xB9, 7, 100));
  CHECK(d.notes.empty());
  CHECK(d.stats.not_a_note == 1);
  d = decode(pk::midi(0x99, 200, 100));
  CHECK(d.notes.empty());
  CHECK(d.stats.out_of_range == 1);
}

TEST_CASE("bundles carry the time their notes are to sound", "[osc]") {
  const uint64_t when = timetag_add_s(timetag_now(), 0.25);
  Decoded d = decode(pk::bundle(when, {{10, 36, 100}, {10, 42, 80}, {10, 200, 80}}));
  REQUIRE(d.notes.size() == 2);
  CHECK(d.notes[0].timetag == when);
  CHECK(d.notes[1].timetag == when);
  CHECK(d.stats.out_of_range == 1);
  CHECK(timetag_diff_s(timetag_now(), when) == Approx(0.25).margin(0.05));
}

TEST_CASE("wrong types, argument counts and ranges are counted, not played", "[osc]") {
  auto msg = [](const char* path, auto add) {
    lo_message m = lo_message_new();
    add(m);
    return pk::serialise(m, path);
  };
  Decoded d = decode(msg("/note", [](lo_message m) {
    lo_message_add_int32(m, 10);
    lo_message_add_int32(m, 36);
    lo_message_add_float(m, 100.f);
  }));
  CHECK(d.notes.empty());
  CHECK(d.stats.wrong_types == 1);
  d = decode(msg("/note", [](lo_message m) {
    lo_message_add_int32(m, 10);
    lo_message_add_int32(m, 36);
  }));
  CHECK(d.stats.wrong_types == 1);
  d = decode(msg("/midi", [](lo_message m) { lo_message_add_int32(m, 0x993664); }));
  CHECK(d.stats.wrong_types == 1);
  for (auto [ch, note, vel] : {std::array<int, 3>{0, 36, 100}, {17, 36, 100}, {10, -1, 100}, {10, 128, 100},
                               {10, 36, 128}, {10, 36, -5}}) {
    INFO(ch << " " << note << " " << vel);
    d = decode(pk::note(ch, note, vel));
    CHECK(d.notes.empty());
    CHECK(d.stats.out_of_range == 1);
  }
  d = decode(msg("/drum", [](lo_message m) { lo_message_add_int32(m, 1); }));
  CHECK(d.stats.unknown_path == 1);
}

TEST_CASE("garbage is counted as malformed and never crashes", "[osc]") {
  CHECK(decode({}).stats.malformed == 1);
  CHECK(decode({'/', 'n', 'o', 't'}).stats.malformed == 1);             // no terminating NUL
  CHECK(decode({'/', 'a', 0, 0, ',', 'i', 0, 0}).stats.malformed == 1);  // int argument missing
  pk::Bytes b = pk::bundle(kTimetagImmediately, {{10, 36, 100}});
  b[19] = 0x7F;  // first element's size far past the end
  CHECK(decode(b).stats.malformed == 1);
  // A bundle nested deeper than anyone sends.
  pk::Bytes deep = pk::note(10, 36, 100);
  for (int i = 0; i < 20; ++i) {
    pk::Bytes outer{'#', 'b', 'u', 'n', 'd', 'l', 'e', 0, 0, 0, 0, 0, 0, 0, 0, 1};
    const uint32_t n = uint32_t(deep.size());
    outer.insert(outer.end(), {uint8_t(n >> 24), uint8_t(n >> 16), uint8_t(n >> 8), uint8_t(n)});
    outer.insert(outer.end(), deep.begin(), deep.end());
    deep = outer;
  }
  Decoded d = decode(deep);
  CHECK(d.notes.empty());
  CHECK(d.stats.malformed == 1);
  std::mt19937 rng(1);
  uint64_t rejected = 0;
  for (int i = 0; i < 2000; ++i) {
    pk::Bytes junk(rng() % 64);
    for (auto& x : junk) x = uint8_t(rng());
    if (i % 2) junk.insert(junk.begin(), {'/', 'n', 'o', 't', 'e', 0, 0, 0});
    const Decoded j = decode(junk);
    rejected += j.stats.rejected();
    CHECK(j.stats.rejected() + j.stats.notes >= 1);
  }
  CHECK(rejected > 1900);
}
