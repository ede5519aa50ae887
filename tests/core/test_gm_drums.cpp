#include <catch2/catch.hpp>

#include <set>

#include "vdrum/gm_drums.hpp"

using namespace vdrum;

TEST_CASE("all 47 General MIDI percussion sounds, with their names", "[gm]") {
  const auto& all = gm_percussion();
  REQUIRE(all.size() == 47);
  std::set<std::string_view> names;
  for (int i = 0; i < 47; ++i) {
    CHECK(all[i].note == 35 + i);
    CHECK_FALSE(all[i].name.empty());
    names.insert(all[i].name);
  }
  CHECK(names.size() == 47);
  CHECK(gm_percussion_sound(36)->name == "Bass Drum 1");
  CHECK(gm_percussion_sound(44)->name == "Pedal Hi-Hat");
  CHECK(gm_percussion_sound(81)->name == "Open Triangle");
  CHECK(gm_percussion_sound(34) == nullptr);
  CHECK(gm_percussion_sound(82) == nullptr);
}

TEST_CASE("the kit's own sounds map to their drum events", "[gm]") {
  const std::pair<int, DrumEvent> own[] = {
      {35, DrumEvent::Bass},        {36, DrumEvent::Bass},       {37, DrumEvent::SnareSideStick},
      {38, DrumEvent::Snare},       {40, DrumEvent::SnareRimShot}, {42, DrumEvent::HiHatClosed},
      {44, DrumEvent::HiHatPedal},  {46, DrumEvent::HiHatOpen},  {41, DrumEvent::TomFloor},
      {43, DrumEvent::TomFloor},    {45, DrumEvent::TomMid},     {47, DrumEvent::TomMid},
      {48, DrumEvent::TomHigh},     {50, DrumEvent::TomHigh},    {49, DrumEvent::Crash},
      {57, DrumEvent::Crash},       {51, DrumEvent::Ride},       {59, DrumEvent::Ride},
      {53, DrumEvent::RideBell}};
  for (auto [note, event] : own) {
    INFO("note " << note);
    const GmPercussionSound* s = gm_percussion_sound(note);
    REQUIRE(s->event);
    CHECK(*s->event == event);
    CHECK_FALSE(s->substitute);
    CHECK(s->score_class.has_value());
  }
  CHECK(kit_piece_of(DrumEvent::SnareRimShot) == KitPiece::Snare);
  CHECK(kit_piece_of(DrumEvent::RideBell) == KitPiece::Ride);
  CHECK(kit_piece_of(DrumEvent::HiHatPedal) == KitPiece::HiHat);
}

TEST_CASE("the rest go to the nearest piece or are unplayable", "[gm]") {
  CHECK(gm_percussion_sound(55)->substitute);  // splash on the crash
  CHECK(*gm_percussion_sound(55)->event == DrumEvent::Crash);
  CHECK(*gm_percussion_sound(52)->event == DrumEvent::Crash);
  CHECK(*gm_percussion_sound(56)->event == DrumEvent::RideBell);
  CHECK(*gm_percussion_sound(54)->event == DrumEvent::HiHatOpen);
  CHECK(*gm_percussion_sound(39)->event == DrumEvent::Snare);
  CHECK_FALSE(gm_percussion_sound(58)->event);  // vibraslap
  CHECK_FALSE(gm_percussion_sound(71)->event);  // whistle
  int unplayable = 0;
  for (const auto& s : gm_percussion()) unplayable += !s.event;
  CHECK(unplayable == 7);  // vibraslap, two whistles, two guiros, two cuicas
}

TEST_CASE("names of events and pieces go both ways", "[gm]") {
  for (int i = 0; i < kDrumEventCount; ++i) {
    const auto e = DrumEvent(i);
    CHECK(drum_event_from_name(drum_event_name(e)) == e);
    // The note an event is written as maps back to the same event.
    CHECK(*gm_percussion_sound(gm_note_of(e))->event == e);
  }
  for (int i = 0; i < kKitPieceCount; ++i) CHECK(kit_piece_from_name(kit_piece_name(KitPiece(i))) == KitPiece(i));
  CHECK_FALSE(drum_event_from_name("COWBELL"));
  CHECK(drum_event_name(DrumEvent::HiHatClosed) == "HIHAT_CLOSED");
  CHECK(kit_piece_name(KitPiece::TomFloor) == "tom_floor");
}

TEST_CASE("notes outside the drum map are reported, not dropped silently", "[gm]") {
  const std::vector<NoteEvent> notes{{0.0, -1, 0, 9, 36, 100}, {0.1, -1, 0, 9, 58, 100}, {0.2, -1, 0, 9, 20, 100},
                                     {0.3, -1, 0, 9, 55, 100}, {0.4, -1, 0, 9, 58, 90},  {0.5, -1, 0, 9, 100, 1}};
  DrumMapReport report;
  const auto mapped = map_gm_drums(notes, &report);
  REQUIRE(mapped.size() == 2);
  CHECK(mapped[0].event == DrumEvent::Bass);
  CHECK(mapped[1].event == DrumEvent::Crash);
  CHECK(report.unplayable.at(58) == 2);
  CHECK(report.outside.at(20) == 1);
  CHECK(report.outside.at(100) == 1);
  CHECK(report.substituted.at(55) == 1);
  CHECK_FALSE(report.clean());
}
