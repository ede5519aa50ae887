#pragma once
// The planned performance of a song: plan once, then sample at any time t.
//
//   Drummer drummer = load_drummer(kit_path, poses_path);   // once: parses, solves IK, builds tables
//   Animation anim = Animation::plan(drummer, song.notes);  // per song: well under 100 ms
//   Frame f;  anim.sample(t, f);               // per rendered frame: no allocation, O(log n)
//
// A Frame holds world transforms (column-major glm::mat4, meters, +Y up, the drummer faces +Z)
// of every avatar node, the stick tips, the pedals and beater, and the moving part of every kit piece.
#include <array>
#include <vector>

#include "vdrum/animation/events.hpp"
#include "vdrum/animation/hand_assign.hpp"
#include "vdrum/animation/kit.hpp"
#include "vdrum/animation/poses.hpp"
#include "vdrum/animation/skeleton.hpp"

namespace vdrum::anim {

enum class KeyKind : uint8_t { Before, Contact, After };

struct KeyFrame {
  double time_s;
  LimbPose pose;
  KeyKind kind;
};

// One event as the drummer plays it.
struct PlannedHit {
  double time_s;
  DrumEvent event;
  int8_t limb;      // Limb, or kNoLimb (dropped from a chord: see the report)
  float velocity;   // 0..1
};

struct PieceState {
  glm::mat4 body{1.0f};       // world transform of the part that moves (cymbal, hi-hat top, drum head)
  float swing_rad = 0.0f;     // cymbals: tilt about the axis across the strike point
  float head_offset_m = 0.0f; // drums: head displacement along the surface normal
  float open_m = 0.0f;        // hi-hat: top cymbal lift
};

struct Frame {
  double time_s = 0.0;
  JointAngles angles{};                      // local joint rotations (Rx * Rz * Ry), radians
  std::array<glm::mat4, kNodeCount> nodes{}; // world transform of every avatar node
  std::array<float, kLimbCount> lift{};      // 0 = DOWN (contact), 1 = UP
  std::array<glm::vec3, 2> stick_tip{};      // left, right
  glm::mat4 kick_pedal{1.0f}, hihat_pedal{1.0f};  // footboards, origin at the hinge, +Z along the board
  glm::mat4 kick_beater{1.0f};                    // origin at the pivot, +Y along the beater
  glm::vec3 kick_beater_tip{0.0f};
  float beater_rad = 0.0f;                        // 0 = on the head
  std::array<PieceState, kKitPieceCount> pieces{};
};

// A kit, its solved poses and the hand-position tables: loaded once, plans any number of songs.
struct Drummer {
  Kit kit;
  PoseSet poses;
  AssignWeights weights;
  HandPositionTable hands;
};
Drummer make_drummer(const Kit& kit, const PoseData& poses, const AssignWeights& weights = {});
// Empty paths: the shipped defaults. Throws DataError with a one-line message.
Drummer load_drummer(const std::string& kit_path = {}, const std::string& poses_path = {});

class Animation {
 public:
  static Animation plan(const Drummer& drummer, const std::vector<NoteEvent>& notes);
  // As plan(), with an extra cost per event (in the order make_events returns them) of playing it
  // with the left or the right arm: live planning pins strokes already under way to their arm.
  static Animation plan(const Drummer& drummer, const std::vector<NoteEvent>& notes,
                        const std::vector<std::array<float, 2>>& arm_cost);

  // Everything at time t (seconds; clamped to the song). Allocation-free.
  void sample(double t, Frame& out) const;
  // The limb pose alone (used by exporters and tests).
  LimbPose limb_pose(Limb l, double t) const;

  double duration_s() const { return duration_s_; }  // last key frame (a moment after the last note)
  const std::vector<PlannedHit>& hits() const { return hits_; }
  const PlanReport& report() const { return report_; }
  const Kit& kit() const { return kit_; }
  const PoseSet& poses() const { return poses_; }
  const std::vector<KeyFrame>& track(Limb l) const { return tracks_[static_cast<size_t>(l)]; }
  // Times worth sampling exactly (every key frame of every limb), sorted, for exporters.
  std::vector<double> key_times() const;
  // The strike point a limb's tip reaches for an event (hit_world plus the per-hand spread).
  glm::vec3 strike_point(Limb arm, DrumEvent e) const;
  // The torso (vl5) angles at time t: it leans towards the side being played, eased between
  // leans, and is exactly at the lean the arm poses were solved for at every hand contact.
  glm::vec3 torso_angles(double t) const;

 private:
  struct TorsoKey {
    double time_s;
    float lean;  // 0 towards the right, kUpright, 2 towards the left
  };
  std::vector<TorsoKey> torso_;
  struct PieceHit {
    double time_s;
    float velocity;
  };
  Kit kit_;
  PoseSet poses_;
  std::array<std::vector<KeyFrame>, kLimbCount> tracks_;
  std::array<std::vector<PieceHit>, kKitPieceCount> piece_hits_;
  std::vector<PlannedHit> hits_;
  PlanReport report_;
  double duration_s_ = 0.0;
  glm::mat4 beater_rest_{1.0f};
  friend struct MotionBuilder;
  friend struct LeanPlanner;
};

}  // namespace vdrum::anim
