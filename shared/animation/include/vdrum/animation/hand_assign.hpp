#pragma once
// Which limb plays each animation event: the legs take the pedals; the hands are assigned by a
// least-cost search over the whole song (Viterbi over hand states, as piano fingering search does).
//
// State after each time stamp: the drum event each hand is over, and which hand played last.
// Costs of a move: travel distance, squared speed, playing an event with its non-preferred hand
// (weighted by the time since the previous hand event: the longer, the more the preference counts),
// the same hand twice in a fast run (growing as the time between notes shrinks), one hand
// repeating faster than a human single-stroke rate (so fast rolls alternate, on one drum too:
// there both hands rise along their roll UP poses, apart), breaking the kit's pairwise preference,
// an arm crossing the kit does not allow, and hand positions where arms or sticks collide.
// An arm idle for `idle_home_s` returns above its home drum.
//
// Impossible passages, resolved by a documented rule and reported in PlanReport:
//  - more than two hand events at one time stamp (within chord_window_s), or two on one piece: the
//    event with the highest chord_priority (then velocity, then file order) is played, and with it
//    the highest-ranked event on another piece; the others are reported in chord_dropped;
//  - a hand that must move faster than max_hand_speed_m_s or repeat within min_repeat_s: the cheapest
//    assignment is still played (the stroke happens, faster than human) and reported in too_fast.
#include <cstdint>
#include <vector>

#include "vdrum/animation/events.hpp"
#include "vdrum/animation/poses.hpp"

namespace vdrum::anim {

struct AssignWeights {
  float distance_per_m = 1.0f;
  float speed_per_m2s2 = 0.02f;
  float max_hand_speed_m_s = 5.0f;
  double min_repeat_s = 0.06;
  float preference = 1.0f;
  double preference_full_gap_s = 0.3;  // preferences count fully at this gap and beyond
  float alternation = 2.0f;
  double alternation_gap_s = 0.15;     // the same hand twice in a row pays (1 - gap / this)^2
  // One hand plays at most about 11 single strokes a second: faster, it pays
  // over_rate * (single_hand_min_gap_s / gap - 1), so fast rolls go hand to hand.
  float over_rate = 8.0f;
  double single_hand_min_gap_s = 0.09;
  float pair = 3.0f;
  float crossing = 20.0f;
  float collision = 1000.0f;
  float impossible = 1000.0f;
  double chord_window_s = 0.02;        // events closer than this sound together (flams included)
};

inline constexpr int8_t kNoLimb = -1;

struct HandPositionTable;
// `penalty` (optional, per event): extra cost of playing it with the left/right arm; planning
// uses it to steer the search away from assignments whose motion was found to collide.
// The limb of each event (kNoLimb: dropped from a chord of three or more; see the report).
std::vector<int8_t> assign_limbs(const Kit& kit, const PoseSet& poses, const HandPositionTable& table,
                                 const std::vector<AnimEvent>& events, PlanReport& report, const AssignWeights& w = {},
                                 const std::vector<std::array<float, 2>>* penalty = nullptr);

// What hand positions cost, from the solved poses (computed once per kit and pose set).
struct HandPositionTable {
  // The left hand over event l and the right over event r: collisions, crossing.
  std::array<std::array<float, kDrumEventCount>, kDrumEventCount> cost{};
  std::array<std::array<float, kDrumEventCount>, kDrumEventCount> distance_m{};
  // One arm moving from event a to event b while the other stays over event c collides:
  // move_collides[arm][a][b][c].
  std::array<std::array<std::array<std::array<bool, kDrumEventCount>, kDrumEventCount>, kDrumEventCount>, 2>
      move_collides{};
};
HandPositionTable hand_position_table(const Kit& kit, const PoseSet& poses, const AssignWeights& w = {});

}  // namespace vdrum::anim
