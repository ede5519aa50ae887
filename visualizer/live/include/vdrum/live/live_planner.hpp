#pragma once
// Live planning: notes arrive one by one and the offline planner (Animation::plan) is re-run on a
// sliding window around "now", so hand assignment, no crossing and velocity follow the offline rules.
//
//  - A note sounds at its contact time: arrival (or its bundle's timetag) + the lookahead.
//  - Its stroke's wind-up lasts min(the pose set's before_s, lookahead); with lookahead 0 the
//    stroke hits at once and rebounds.
//  - Once a stroke has started (now >= contact - wind-up), its limb is pinned: later plans keep it
//    (Animation::plan's per-event arm cost), so a limb already moving is never sent elsewhere.
//  - Each new plan starts from what was on screen: the difference between the old picture and the
//    new plan at the re-plan time fades out over blend_s (shorter than the lookahead, so contacts
//    stay exact).
//  - Every note ends in exactly one NoteOutcome: played by a limb, or the reason it is not.
// Deterministic: the caller passes the time (steady-clock seconds) to every call.
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "vdrum/animation/animation.hpp"

namespace vdrum::live {

enum class Source : uint8_t { Jack, Osc };
const char* source_name(Source s);

struct LiveNote {
  uint64_t id = 0;
  Source source = Source::Osc;
  double arrival_s = 0.0;  // steady clock
  double due_s = 0.0;      // when it is meant to sound before the lookahead (arrival, or the timetag)
  bool timetagged = false;
  uint8_t channel = 9;     // 0-based
  uint8_t note = 0;
  uint8_t velocity = 0;
  bool note_off = false;
};

// Why a note is not played (None: it is).
enum class Reason : uint8_t {
  None,
  NoteOff,          // velocity 0 or a MIDI note-off: nothing to strike
  NotDrumChannel,   // not on channel 10 (unless any_channel)
  Unplayable,       // no drum event for this note on the kit
  Duplicate,        // the same event again within the dedupe window (merged into the first)
  TooDense,         // more strokes around this time than the limbs can take
  ChordDropped,     // a third hand event at one time (the offline rule picks two)
  TooFarAhead,      // a timetag further in the future than max_ahead_s
  Overload,         // too many notes waiting
  Exit,             // still waiting when the program stopped
};
const char* reason_name(Reason r);

struct NoteOutcome {
  LiveNote in;
  Reason reason = Reason::None;
  bool has_event = false;
  DrumEvent event = DrumEvent::Snare;
  int8_t limb = anim::kNoLimb;  // anim::Limb when played
  double contact_s = 0.0;       // planned contact (steady clock); 0 when rejected at once
  bool late = false;            // its contact time had passed when it was planned: played at once
};

struct LiveConfig {
  double lookahead_s = 0.040;
  double history_s = 1.0;          // played notes kept in the planning window
  size_t max_window = 384;         // notes in the window at most (oldest played ones go first)
  size_t max_waiting = 512;        // notes not yet started at most
  double max_ahead_s = 30.0;       // timetags further ahead are rejected
  double hand_gap_s = 0.025;       // at most 3 hand notes within +-this (30/s per hand fits)
  double leg_gap_s = 0.025;        // one pedal stroke per leg within this
  double freeze_ahead_s = 0.005;   // pin a stroke this long before it starts (one planning tick)
  bool any_channel = false;        // treat every channel as drums
};

// What to draw: one plan, in times shifted to the window, and the fading offset of each limb.
class LivePicture {
 public:
  LivePicture(anim::Animation a, double shift_s, double replan_s, double blend_s)
      : anim_(std::move(a)), shift_s_(shift_s), replan_s_(replan_s), blend_s_(blend_s) {}
  // Everything at steady time t. Allocation-free.
  void sample(double t, anim::Frame& out) const;
  anim::LimbPose limb_pose(anim::Limb l, double t) const;
  const anim::Animation& animation() const { return anim_; }
  double shift_s() const { return shift_s_; }

 private:
  friend class LivePlanner;
  float fade(double t) const;
  anim::Animation anim_;
  double shift_s_, replan_s_, blend_s_;
  std::array<anim::LimbPose, anim::kLimbCount> offset_{};
};

struct PlannerCounters {
  uint64_t notes_in = 0, played = 0, plans = 0, late = 0;
  std::array<uint64_t, 10> by_reason{};  // indexed by Reason
};

class LivePlanner {
 public:
  LivePlanner(const anim::Drummer& drummer, const LiveConfig& config);

  // A note received at now_s. Rejections become outcomes at once.
  void add(const LiveNote& n, double now_s);
  // Re-plans if the window changed, pins strokes that start by now + freeze_ahead, retires old
  // notes. Returns true when a new picture was made.
  bool update(double now_s);
  // Every note still waiting becomes an outcome (Exit), e.g. on shutdown.
  void finish();

  // Outcomes decided since the last call, in the order they were decided.
  void take_outcomes(std::vector<NoteOutcome>& out);
  std::shared_ptr<const LivePicture> picture() const { return picture_; }
  const PlannerCounters& counters() const { return counters_; }
  const anim::Drummer& drummer() const { return drummer_; }
  double windup_s() const { return windup_s_; }
  double blend_s() const { return blend_s_; }
  size_t window_size() const { return window_.size(); }

 private:
  struct Slot {
    NoteOutcome o;
    float velocity;
    bool pinned = false;
  };
  void reject(const LiveNote& n, Reason r, const DrumEvent* ev = nullptr);
  void replan(double now_s);

  anim::Drummer drummer_;  // timing adjusted to the lookahead
  LiveConfig config_;
  double windup_s_, blend_s_;
  std::deque<Slot> window_;  // by contact time
  bool dirty_ = false;
  std::vector<NoteOutcome> outcomes_;
  std::shared_ptr<const LivePicture> picture_;
  PlannerCounters counters_;
};

}  // namespace vdrum::live
