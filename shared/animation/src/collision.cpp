#include "vdrum/animation/collision.hpp"

#include <algorithm>

namespace vdrum::anim {

ArmCapsules arm_capsules(const std::array<glm::mat4, kNodeCount>& w, Limb arm, const BodyDims& dims) {
  const bool left = arm == Limb::LeftArm;
  auto pos = [&](Node n) { return glm::vec3(w[idx(n)][3]); };
  const glm::vec3 shoulder = pos(left ? Node::l_shoulder : Node::r_shoulder);
  const glm::vec3 elbow = pos(left ? Node::l_elbow : Node::r_elbow);
  const glm::vec3 grip = pos(left ? Node::l_stick : Node::r_stick);
  const glm::vec3 tip = pos(left ? Node::l_stick_tip : Node::r_stick_tip);
  const glm::vec3 butt = grip - (tip - grip) * (dims.stick_back / dims.stick_front);
  return {{shoulder, elbow, kUpperArmRadius_m}, {elbow, grip, kForearmRadius_m}, {butt, tip, kStickRadius_m}};
}

float segment_distance(glm::vec3 p0, glm::vec3 p1, glm::vec3 q0, glm::vec3 q1) {
  const glm::vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const float a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  float s = 0.0f, t = 0.0f;
  if (a <= 1e-12f && e <= 1e-12f) return glm::length(r);
  if (a <= 1e-12f) {
    t = std::clamp(f / e, 0.0f, 1.0f);
  } else {
    const float c = glm::dot(d1, r);
    if (e <= 1e-12f) {
      s = std::clamp(-c / a, 0.0f, 1.0f);
    } else {
      const float b = glm::dot(d1, d2), denom = a * e - b * b;
      s = denom > 1e-12f ? std::clamp((b * f - c * e) / denom, 0.0f, 1.0f) : 0.0f;
      t = (b * s + f) / e;
      if (t < 0.0f) {
        t = 0.0f;
        s = std::clamp(-c / a, 0.0f, 1.0f);
      } else if (t > 1.0f) {
        t = 1.0f;
        s = std::clamp((b - c) / a, 0.0f, 1.0f);
      }
    }
  }
  return glm::length((p0 + d1 * s) - (q0 + d2 * t));
}

float capsule_gap(const Capsule& a, const Capsule& b) {
  return segment_distance(a.a, a.b, b.a, b.b) - a.radius_m - b.radius_m;
}

Clearance clearance(const std::array<glm::mat4, kNodeCount>& w, const BodyDims& dims) {
  const ArmCapsules L = arm_capsules(w, Limb::LeftArm, dims), R = arm_capsules(w, Limb::RightArm, dims);
  Clearance c;
  c.arm_arm_m = std::min({capsule_gap(L.upper_arm, R.upper_arm), capsule_gap(L.upper_arm, R.forearm),
                          capsule_gap(L.forearm, R.upper_arm), capsule_gap(L.forearm, R.forearm)});
  c.stick_stick_m = capsule_gap(L.stick, R.stick);
  return c;
}

}  // namespace vdrum::anim
