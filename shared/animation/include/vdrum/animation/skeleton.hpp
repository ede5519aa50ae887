#pragma once
// The drummer's skeleton: H-Anim level-of-articulation-1 joints plus the two sticks.
// Coordinates follow glTF and H-Anim: meters, +Y up, the drummer faces +Z, +X is the drummer's left.
#include <array>
#include <cstdint>
#include <string_view>

#include <glm/glm.hpp>

namespace vdrum::anim {

// Every node of the avatar. The first 16 are H-Anim joints; the stick nodes hang off the wrists.
enum class Node : uint8_t {
  humanoid_root, sacroiliac, l_hip, l_knee, l_ankle, r_hip, r_knee, r_ankle,
  vl5, skullbase, l_shoulder, l_elbow, l_wrist, r_shoulder, r_elbow, r_wrist,
  l_stick, l_stick_tip, r_stick, r_stick_tip,
  Count
};
inline constexpr int kNodeCount = static_cast<int>(Node::Count);
inline constexpr int kJointCount = 16;  // H-Anim joints; the rest are rigid attachments

std::string_view node_name(Node n);
Node node_parent(Node n);  // humanoid_root is its own parent
inline constexpr int idx(Node n) { return static_cast<int>(n); }

enum class Limb : uint8_t { LeftArm, RightArm, LeftLeg, RightLeg, Count };
inline constexpr int kLimbCount = 4;
std::string_view limb_name(Limb l);  // "left_arm", "right_arm", "left_leg", "right_leg"
inline constexpr bool is_arm(Limb l) { return l == Limb::LeftArm || l == Limb::RightArm; }
inline constexpr Limb other_arm(Limb l) { return l == Limb::LeftArm ? Limb::RightArm : Limb::LeftArm; }

// Seven degrees of freedom per limb: 3 at the shoulder/hip (x flexion, y twist, z abduction),
// 2 at the elbow/knee (x flexion, y twist), 2 at the wrist/ankle (x flexion, z deviation).
// A joint's local rotation is Rx(x) * Rz(z) * Ry(y) (BVH channel order "Xrotation Zrotation Yrotation").
inline constexpr int kLimbDof = 7;
// The 7 angles in radians, then `lift`: how far the limb is from contact (0 = DOWN, 1 = UP),
// which drives the pedals and the beater.
struct LimbPose {
  std::array<float, kLimbDof> q{};
  float lift = 0.0f;
};
// The three joints of a limb, root first.
std::array<Node, 3> limb_joints(Limb l);

// Angles of every joint (radians, x/y/z as above); locked axes stay 0.
using JointAngles = std::array<glm::vec3, kJointCount>;
void set_limb(JointAngles& a, Limb l, const LimbPose& p);
LimbPose get_limb(const JointAngles& a, Limb l);

// Body measurements (meters). The defaults describe a 1.78 m adult.
struct BodyDims {
  float hip_half_width = 0.09f, hip_drop = 0.06f, thigh = 0.44f, shin = 0.43f;
  float spine = 0.12f, chest = 0.36f, neck = 0.14f, shoulder_half_width = 0.18f;
  float upper_arm = 0.29f, forearm = 0.26f, grip = 0.08f;  // grip: wrist to the stick's fulcrum
  float stick_front = 0.31f, stick_back = 0.095f;          // fulcrum to tip, fulcrum to butt
  float stick_spread = 0.35f;  // tan of the angle between the hand axis and the stick (towards +Z)
  float heel_drop = 0.07f, heel_back = 0.05f, toe_front = 0.16f;  // ankle to heel / ball of the foot
};

struct Skeleton {
  BodyDims dims;
  glm::vec3 root_position{0.0f, 0.56f, 0.0f};  // humanoid_root (the pelvis on the throne)
  std::array<glm::vec3, kNodeCount> offset{};   // translation from the parent, in the parent's frame

  explicit Skeleton(const BodyDims& d = {}, glm::vec3 root = {0.0f, 0.56f, 0.0f});
  // World transforms of all nodes for the given joint angles (no allocation).
  void forward(const JointAngles& a, std::array<glm::mat4, kNodeCount>& world) const;
  // Points on the feet in the ankle's frame.
  glm::vec3 heel_local() const { return {0.0f, -dims.heel_drop, -dims.heel_back}; }
  glm::vec3 toe_local() const { return {0.0f, -dims.heel_drop, dims.toe_front}; }
};

glm::mat4 joint_rotation(glm::vec3 angles);  // Rx * Rz * Ry
// The rotation of a mirrored limb (reflection x -> -x): (x, -y, -z).
inline glm::vec3 mirror_angles(glm::vec3 a) { return {a.x, -a.y, -a.z}; }

}  // namespace vdrum::anim
