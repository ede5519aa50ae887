#pragma once
// Offline the whole song is heard before a note is written, and a drum part repeats: a weak
// peak of a group's activation becomes a note where the song's sure hits of that group recur a
// bar or two away, or where a second model (the plugin's live one) hears a hit of the group too,
// or (cymbals) where a note of another group sounds. The rules and the table were chosen on kits
// no network heard (scripts/train/README.md, "The whole song's repetition decides the offline
// model's weak hits", "A second opinion", "A weak cymbal on a hi-hat note").
#include <array>
#include <vector>

#include "vdrum/dsp/onset_network.hpp"
#include "vdrum/note_event.hpp"

namespace vdrum::transcribe {

struct Candidate {
  NoteEvent note;
  int group = 0;        // index into dsp::kDrumGroups
  int drum_class = 0;   // the minimum interval holds per class, as in the detector
  float strength = 1.f; // the group's peak over its threshold: 1 or more is a hit
};

struct RepetitionRule {
  float min_strength;            // weak peaks below this never become notes
  int min_support;               // how many of t-2P, t-P, t+P, t+2P must hold a sure hit (1..4)
  float min_confirmed_strength;  // a weak peak at this or more that the second model hears is a note
  int coincident_group;          // -1, or: a weak peak on a note of this group is a note...
  float min_coincident_strength; // ...at this strength or more
};
// The weakest peak the detector is asked for (its candidate floor).
inline constexpr float kCandidateFloor = 0.5f;
// Kick, snare, hi-hat, toms, cymbals. A weak cymbal on a hi-hat note: unseen rides kept as time
// are heard as hi-hats ("A weak cymbal on a hi-hat note").
inline constexpr int kHiHatGroup = 2;  // in dsp::kDrumGroups
inline constexpr std::array<RepetitionRule, dsp::kGroupCount> kRepetitionRules{{{0.5f, 4, 0.7f, -1, 0.f},
                                                                                {0.5f, 4, 0.7f, -1, 0.f},
                                                                                {0.5f, 4, 0.7f, -1, 0.f},
                                                                                {0.5f, 4, 0.7f, -1, 0.f},
                                                                                {0.5f, 4, 0.7f, kHiHatGroup, 0.7f}}};
static_assert([] {
  for (const RepetitionRule& r : kRepetitionRules)
    if (r.min_strength < kCandidateFloor || r.min_confirmed_strength < kCandidateFloor ||
        (r.coincident_group >= 0 && r.min_coincident_strength < kCandidateFloor))
      return false;
  return true;
}(), "the detector's candidate floor must reach every rule's weakest peak");

inline constexpr double kMinPeriodS = 1.0, kMaxPeriodS = 5.0;  // a bar or so
inline constexpr double kPeriodBinS = 0.01;                     // gaps are counted in 20 ms windows
inline constexpr double kSupportToleranceS = 0.03;
inline constexpr double kConfirmToleranceS = 0.03;  // the second model's hit within this of the peak
inline constexpr double kCoincidenceToleranceS = 0.03;  // a coincident group's note within this of the peak

// The commonest gap of kMinPeriodS..kMaxPeriodS between two of the sorted sure-hit times (a gap
// window of two bins), or 0 where fewer than 8 hits or 8 such gaps make one out.
double repetition_period_s(const std::vector<double>& sure_s);
// How many of t-2P, t-P, t+P, t+2P lie within kSupportToleranceS of a sure hit (sorted times).
int repetition_support(const std::vector<double>& sure_s, double period_s, double t);

// The song's notes, in time order, as the candidates they came from: the hits (strength 1 or
// more, kept min_interval_s apart per class, as the detector keeps them), and the weak peaks the
// song's repetition supports or the second model confirms, each at least min_interval_s from
// every note of its class; then the weak peaks on a note of their rule's coincident group, where
// no note of their own group is as near. Only ever adds to the hits. confirming_s: per group,
// the second model's hit times (empty: none).
std::vector<Candidate> song_pass(const std::vector<Candidate>& candidates, double min_interval_s,
                                 std::vector<std::vector<double>> confirming_s = {});

}  // namespace vdrum::transcribe
