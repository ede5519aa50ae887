#pragma once
// Damped least squares inverse kinematics over the seven angles of one limb.
#include <vector>

#include "vdrum/animation/skeleton.hpp"

namespace vdrum::anim {

struct IkTarget {
  Node node;
  glm::vec3 local{0.0f};  // point in the node's frame
  glm::vec3 world{0.0f};  // where it should be
  float weight = 1.0f;
};

struct IkResult {
  LimbPose pose;
  float error_m = 0.0f;  // distance of the first target from its goal
};

// Minimises sum w^2 |p - goal|^2 + reg^2 |q - q_reg|^2 from `init`.
IkResult solve_ik(const Skeleton& sk, const JointAngles& base, Limb limb, const LimbPose& init,
                  const std::vector<IkTarget>& targets, const LimbPose& q_reg, float reg_weight, int iterations);

glm::vec3 node_point(const Skeleton& sk, const JointAngles& a, Node n, glm::vec3 local);

}  // namespace vdrum::anim
