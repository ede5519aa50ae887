// The whole-song pass of vdrum-transcribe: a bar's period from the sure hits, how many bars
// around a weak peak recur in them, and which weak peaks become notes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "song_pass.hpp"
#include "vdrum/dsp/parameters.hpp"

using namespace vdrum;
using namespace vdrum::transcribe;

namespace {
// Ten bars of 2 s with hits at four uneven places in each.
std::vector<double> bars_of_hits(int bars = 10) {
  std::vector<double> t;
  for (int b = 0; b < bars; ++b)
    for (double at : {0.0, 0.3, 0.9, 1.4}) t.push_back(2.0 * b + at);
  return t;
}
Candidate candidate(double t, int group, int drum_class, float strength) {
  Candidate c;
  c.note.time_s = t;
  c.note.note = uint8_t(36 + drum_class);
  c.note.velocity = 100;
  c.group = group;
  c.drum_class = drum_class;
  c.strength = strength;
  return c;
}
bool has_note_at(const std::vector<Candidate>& notes, double t, uint8_t note) {
  return std::any_of(notes.begin(), notes.end(), [&](const Candidate& c) { return c.note.note == note && std::abs(c.note.time_s - t) < 1e-9; });
}
}  // namespace

TEST_CASE("song pass: the period is the bar the sure hits repeat on", "[transcribe]") {
  CHECK(repetition_period_s(bars_of_hits()) == Approx(2.0).margin(kPeriodBinS + 1e-9));
  CHECK(repetition_period_s({0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0}) == 0.0);  // fewer than 8 hits
  std::vector<double> sparse;  // 8 hits, every gap over 5 s
  for (int i = 0; i < 8; ++i) sparse.push_back(6.0 * i);
  CHECK(repetition_period_s(sparse) == 0.0);
}

TEST_CASE("song pass: support counts the bars either side that hold a sure hit", "[transcribe]") {
  const auto sure = bars_of_hits();
  CHECK(repetition_support(sure, 2.0, 8.3) == 4);
  CHECK(repetition_support(sure, 2.0, 8.3 + 0.025) == 4);   // within 30 ms
  CHECK(repetition_support(sure, 2.0, 8.3 + 0.04) == 0);
  CHECK(repetition_support(sure, 2.0, 0.3) == 2);           // the first bar: only later ones
  CHECK(repetition_support(sure, 2.0, 2.3) == 3);
  CHECK(repetition_support(sure, 2.0, 9.7) == 0);           // a place no bar plays
  CHECK(repetition_support(sure, 0.0, 8.3) == 0);           // no period
}

TEST_CASE("song pass: the hits stay, and only weak peaks the song's bars support are added", "[transcribe]") {
  std::vector<Candidate> in;
  for (double t : bars_of_hits()) in.push_back(candidate(t, 2, 2, 1.5f));  // a hi-hat part
  in.push_back(candidate(10.9 + 0.004, 2, 2, 1.2f));                      // 4 ms after a hit: thinned
  in.push_back(candidate(9.7, 2, 2, 0.9f));                              // weak, no bar plays there
  in.push_back(candidate(8.6, 2, 2, 0.9f));                              // weak, off the bar's places
  in.push_back(candidate(8.3 + 0.01, 2, 2, 0.45f));                      // under every rule's floor
  in.push_back(candidate(8.3 + 0.01, 0, 0, 0.9f));                       // a kick: no kick part to recur in
  // The bar's place 0.3 s is missing in bar 5; a weak peak there is in every bar around it.
  in.erase(std::remove_if(in.begin(), in.end(), [](const Candidate& c) { return std::abs(c.note.time_s - 10.3) < 1e-9; }), in.end());
  in.push_back(candidate(10.3 + 0.005, 2, 2, 0.7f));
  in.push_back(candidate(10.3 + 0.02, 2, 2, 0.6f));  // within the minimum interval of the one before
  std::reverse(in.begin(), in.end());                 // any order in

  const auto notes = song_pass(in, 0.03);
  REQUIRE(std::is_sorted(notes.begin(), notes.end(), [](const Candidate& a, const Candidate& b) { return a.note.time_s < b.note.time_s; }));
  for (double t : bars_of_hits())
    if (std::abs(t - 10.3) > 1e-9) CHECK(has_note_at(notes, t, 38));
  CHECK(has_note_at(notes, 10.305, 38));
  CHECK_FALSE(has_note_at(notes, 10.32, 38));
  CHECK_FALSE(has_note_at(notes, 10.904, 38));
  CHECK_FALSE(has_note_at(notes, 9.7, 38));
  CHECK_FALSE(has_note_at(notes, 8.6, 38));
  CHECK_FALSE(has_note_at(notes, 8.31, 38));
  CHECK_FALSE(has_note_at(notes, 8.31, 36));
  CHECK(notes.size() == bars_of_hits().size());  // 39 hits and the one weak peak

  // Hits alone come out as the detector keeps them, min interval and all.
  std::vector<Candidate> hits_only;
  for (const Candidate& c : in)
    if (c.strength >= 1.f) hits_only.push_back(c);
  CHECK(song_pass(hits_only, 0.03).size() == hits_only.size() - 1);
}

TEST_CASE("song pass: a weak peak the second model hears too becomes a note, a fainter one does not", "[transcribe]") {
  std::vector<Candidate> in;
  for (double t : bars_of_hits()) in.push_back(candidate(t, 2, 2, 1.5f));  // a hi-hat part
  in.push_back(candidate(9.7, 2, 2, 0.75f));   // no bar plays there; the second model hears it
  in.push_back(candidate(9.1, 2, 2, 0.65f));   // heard too, but under min_confirmed_strength
  in.push_back(candidate(7.7, 2, 2, 0.75f));   // the second model's hit 40 ms away
  in.push_back(candidate(5.7, 2, 2, 0.75f));   // the second model heard a kick there, not a hi-hat
  in.push_back(candidate(3.6, 0, 0, 0.9f));    // a weak kick it hears: no kick part, still a note
  std::vector<std::vector<double>> second(dsp::kGroupCount);
  second[2] = {9.7 + 0.02, 9.1, 7.7 + 0.04};
  second[0] = {5.7, 3.6 - 0.01};
  static_assert(kRepetitionRules[2].min_confirmed_strength > 0.65f && kRepetitionRules[2].min_confirmed_strength <= 0.75f);
  static_assert(kRepetitionRules[0].min_confirmed_strength <= 0.9f);

  const auto notes = song_pass(in, 0.03, second);
  CHECK(has_note_at(notes, 9.7, 38));
  CHECK_FALSE(has_note_at(notes, 9.1, 38));
  CHECK_FALSE(has_note_at(notes, 7.7, 38));
  CHECK_FALSE(has_note_at(notes, 5.7, 38));
  CHECK(has_note_at(notes, 3.6, 36));
  CHECK(notes.size() == bars_of_hits().size() + 2);
  // Without the second model, none of them.
  CHECK(song_pass(in, 0.03).size() == bars_of_hits().size());
}

TEST_CASE("song pass: a weak cymbal on a hi-hat note becomes a note, elsewhere it does not", "[transcribe]") {
  constexpr int kCymbals = 4, kCrash = int(dsp::DrumClass::Crash);  // the cymbals' group; kCrash + 1 is the ride
  static_assert(kRepetitionRules[kCymbals].coincident_group == kHiHatGroup);
  static_assert(kRepetitionRules[kCymbals].min_coincident_strength > 0.65f && kRepetitionRules[kCymbals].min_coincident_strength <= 0.75f);
  std::vector<Candidate> in;
  for (double t : bars_of_hits()) in.push_back(candidate(t, kHiHatGroup, 2, 1.5f));  // a hi-hat part
  in.push_back(candidate(4.3 + 0.01, kCymbals, kCrash, 0.75f));  // on a hi-hat note
  in.push_back(candidate(6.9 - 0.02, kCymbals, kCrash, 0.65f));  // on one, but too weak
  in.push_back(candidate(7.7, kCymbals, kCrash, 0.75f));         // no hi-hat there
  in.push_back(candidate(8.9 + 0.04, kCymbals, kCrash, 0.75f));  // 40 ms from one
  in.push_back(candidate(12.3, kCymbals, kCrash + 1, 1.2f));      // a sure cymbal on a hi-hat note...
  in.push_back(candidate(12.3 + 0.01, kCymbals, kCrash, 0.8f));   // ...so a weak one beside it is not
  in.push_back(candidate(14.0, 0, 0, 0.9f));                       // a kick on one: kicks have no such rule
  static_assert(kRepetitionRules[0].coincident_group < 0);

  const auto notes = song_pass(in, 0.03);
  const auto crash_note = uint8_t(36 + kCrash);
  CHECK(has_note_at(notes, 4.31, crash_note));
  CHECK_FALSE(has_note_at(notes, 6.88, crash_note));
  CHECK_FALSE(has_note_at(notes, 7.7, crash_note));
  CHECK_FALSE(has_note_at(notes, 8.94, crash_note));
  CHECK(has_note_at(notes, 12.3, uint8_t(36 + kCrash + 1)));
  CHECK_FALSE(has_note_at(notes, 12.31, crash_note));
  CHECK_FALSE(has_note_at(notes, 14.0, 36));
  CHECK(notes.size() == bars_of_hits().size() + 2);
}
