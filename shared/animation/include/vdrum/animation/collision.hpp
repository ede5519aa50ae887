#pragma once
// Capsules around the arms and sticks, and their clearances: used by the hand assignment to rule
// out hand positions that collide, and by tests to check every frame.
#include <array>

#include "vdrum/animation/skeleton.hpp"

namespace vdrum::anim {

struct Capsule {
  glm::vec3 a{0.0f}, b{0.0f};
  float radius_m = 0.0f;
};

struct ArmCapsules {
  Capsule upper_arm, forearm, stick;  // forearm runs from the elbow to the stick's fulcrum (the hand)
};

inline constexpr float kUpperArmRadius_m = 0.045f;
inline constexpr float kForearmRadius_m = 0.035f;
inline constexpr float kStickRadius_m = 0.007f;

ArmCapsules arm_capsules(const std::array<glm::mat4, kNodeCount>& world, Limb arm, const BodyDims& dims);

// Shortest distance between segments [p0,p1] and [q0,q1].
float segment_distance(glm::vec3 p0, glm::vec3 p1, glm::vec3 q0, glm::vec3 q1);
// Gap between two capsules' surfaces (negative: they overlap).
float capsule_gap(const Capsule& a, const Capsule& b);

struct Clearance {
  float arm_arm_m;      // smallest gap between the two arms (upper arms and forearms)
  float stick_stick_m;  // between the two sticks
};
Clearance clearance(const std::array<glm::mat4, kNodeCount>& world, const BodyDims& dims);

}  // namespace vdrum::anim
