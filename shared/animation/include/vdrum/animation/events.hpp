#pragma once
// From MIDI notes to animation events, and what planning reports about them.
#include <string>
#include <vector>

#include "vdrum/animation/kit.hpp"
#include "vdrum/note_event.hpp"

namespace vdrum::anim {

struct AnimEvent {
  double time_s = 0.0;
  DrumEvent event = DrumEvent::Snare;
  float velocity = 0.0f;  // 0..1 (MIDI velocity / 127)
};

// Everything planning changed or could not do, for the user to see. Nothing is dropped silently.
struct PlanReport {
  int notes_in = 0;
  int notes_other_channels = 0;   // not on the GM drum channel: ignored
  int notes_unplayable = 0;       // no drum event in the kit's [gm] table (or outside 35..81)
  int duplicates_removed = 0;     // the same event again within the dedupe window
  struct Item {
    double time_s;
    DrumEvent event;
    std::string what;
  };
  std::vector<Item> chord_dropped;  // a third (or later) hand event at one time: not played by a hand
  std::vector<Item> too_fast;       // a hand asked to move faster than a human can: played anyway
  std::vector<Item> collisions;     // sticks or arms touching that re-planning could not avoid
  int repairs = 0;                  // re-planning rounds spent steering hands apart
  std::vector<std::string> lines() const;  // human-readable, one issue per line
};

inline constexpr double kDedupeWindow_s = 0.005;

// Drum-channel notes to animation events in time order, with duplicates removed.
std::vector<AnimEvent> make_events(const Kit& kit, const std::vector<NoteEvent>& notes, PlanReport& report,
                                   double dedupe_window_s = kDedupeWindow_s);

}  // namespace vdrum::anim
