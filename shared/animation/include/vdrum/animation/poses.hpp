#pragma once
// Pose sets and per-joint interpolation scripts (a TOML pose file, documented in data/poses/README.md),
// and the UP/DOWN poses of every limb for every drum event, solved by IK against a kit's strike points.
#include <array>
#include <string>
#include <string_view>

#include "vdrum/animation/kit.hpp"
#include "vdrum/animation/skeleton.hpp"

namespace vdrum::anim {

// The three kinds of key-frame segment a limb moves through.
enum class Segment : uint8_t { BeforeContact, ContactAfter, AfterBefore, Count };
inline constexpr int kSegmentCount = 3;
std::string_view segment_name(Segment s);  // "before_contact", "contact_after", "after_before"

enum class Ease : uint8_t { Linear, In, Out, InOut };

// How one joint moves through a segment: it waits `delay` (a fraction of the segment), then
// covers the whole way with an easing curve, so it still arrives exactly at the key frame.
// A wrist with a larger delay than the elbow lags behind it: the whip.
struct JointScript {
  float delay = 0.0f;
  Ease ease = Ease::Linear;
  float power = 2.0f;
  float operator()(float u) const;  // progress 0..1 at segment time u in 0..1
};
// [segment][joint of the limb: 0 shoulder/hip, 1 elbow/knee, 2 wrist/ankle]
using LimbScripts = std::array<std::array<JointScript, 3>, kSegmentCount>;

struct StrokeShape {
  float lift_m = 0.22f;       // stick tip height above the strike point at UP
  float grip_lift_m = 0.05f;  // the hand rises this much at UP
  float pitch_deg = 14.0f;    // the stick's angle to the surface at contact
  float inward_deg = 12.0f;   // the stick turns this much towards the body's midline
  // Two hands taking turns on one drum: at UP the tip also moves this far out, away from the
  // other hand (the V of the sticks opens), so the sticks pass each other without touching.
  float roll_spread_m = 0.15f;
};

struct StrokeTiming {
  double before_s = 0.12;     // the `before` key frame, ahead of contact
  double after_s = 0.10;      // the `after` key frame, behind contact
  float min_lift = 0.25f;     // vel = min_lift + (1 - min_lift) * velocity / 127
  double travel_max_s = 0.45; // the longest move between two drums; a limb leaves early and waits above
  double idle_home_s = 1.5;   // an arm idle this long returns above its home drum
};

struct PoseData {
  std::string source;
  LimbPose right_arm_neutral, right_leg_neutral;  // the left side mirrors these
  glm::vec3 vl5{0.0f}, skullbase{0.0f};           // radians
  StrokeTiming timing;
  // The torso (vl5) turns and bends this much towards the side being played ([torso]), radians.
  float lean_twist = 0.0f, lean_bend = 0.0f;
  std::array<std::array<StrokeShape, kLimbCount>, kDrumEventCount> shapes{};
  LimbScripts arm_scripts{}, leg_scripts{};
};

PoseData parse_poses(std::string_view toml_text, const std::string& source_name);
PoseData load_poses(const std::string& path);

// Torso leans: towards the right (-X), upright, towards the left (+X).
inline constexpr int kLeanCount = 3;
inline constexpr int kUpright = 1;

// The solved pose set of a kit: DOWN (contact) and UP for every limb and every event it plays.
struct PoseSet {
  Skeleton skeleton;
  PoseData data;
  std::array<std::array<LimbPose, kDrumEventCount>, kLimbCount> down{}, up{};
  // UP of a stroke in a two-hand roll (the other hand plays the same drum just before or after).
  std::array<std::array<LimbPose, kDrumEventCount>, 2> up_roll{};
  // The arms' DOWN, UP and roll UP solved with the torso leaning: [lean][arm][event] (the upright
  // set equals down/up/up_roll); lean_valid false where a leaning torso cannot reach.
  struct ArmSet {
    std::array<std::array<LimbPose, kDrumEventCount>, 2> down{}, up{}, up_roll{};
    std::array<std::array<bool, kDrumEventCount>, 2> valid{};
  };
  std::array<ArmSet, kLeanCount> lean{};
  std::array<glm::vec3, kLeanCount> lean_vl5{};  // vl5 angles of each lean
  std::array<std::array<bool, kDrumEventCount>, kLimbCount> valid{};
  std::array<LimbPose, kLimbCount> rest{};
  JointAngles base{};      // torso and head; limbs are set per frame
  float max_tip_error_m = 0.0f;  // the worst IK miss over all DOWN poses
};

// Throws DataError naming limb and event if a strike point cannot be reached within 2 mm.
PoseSet solve_poses(const Kit& kit, const PoseData& data);

}  // namespace vdrum::anim
