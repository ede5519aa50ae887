#include "vdrum/animation/skeleton.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace vdrum::anim {
namespace {
using N = Node;
constexpr std::array<std::string_view, kNodeCount> kNames{
    "humanoid_root", "sacroiliac", "l_hip", "l_knee", "l_ankle", "r_hip", "r_knee", "r_ankle",
    "vl5", "skullbase", "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist",
    "l_stick", "l_stick_tip", "r_stick", "r_stick_tip"};
constexpr std::array<N, kNodeCount> kParents{
    N::humanoid_root, N::humanoid_root, N::sacroiliac, N::l_hip, N::l_knee, N::sacroiliac, N::r_hip, N::r_knee,
    N::humanoid_root, N::vl5, N::vl5, N::l_shoulder, N::l_elbow, N::vl5, N::r_shoulder, N::r_elbow,
    N::l_wrist, N::l_stick, N::r_wrist, N::r_stick};
// Parents come before children, so one pass in index order computes world transforms.
static_assert([] {
  for (int i = 1; i < kNodeCount; ++i)
    if (static_cast<int>(kParents[i]) >= i) return false;
  return true;
}());
}  // namespace

std::string_view node_name(Node n) { return kNames.at(idx(n)); }
Node node_parent(Node n) { return kParents.at(idx(n)); }

std::string_view limb_name(Limb l) {
  constexpr std::array<std::string_view, kLimbCount> names{"left_arm", "right_arm", "left_leg", "right_leg"};
  return names.at(static_cast<size_t>(l));
}

std::array<Node, 3> limb_joints(Limb l) {
  switch (l) {
    case Limb::LeftArm: return {N::l_shoulder, N::l_elbow, N::l_wrist};
    case Limb::RightArm: return {N::r_shoulder, N::r_elbow, N::r_wrist};
    case Limb::LeftLeg: return {N::l_hip, N::l_knee, N::l_ankle};
    default: return {N::r_hip, N::r_knee, N::r_ankle};
  }
}

void set_limb(JointAngles& a, Limb l, const LimbPose& p) {
  const auto j = limb_joints(l);
  a[idx(j[0])] = {p.q[0], p.q[1], p.q[2]};
  a[idx(j[1])] = {p.q[3], p.q[4], 0.0f};
  a[idx(j[2])] = {p.q[5], 0.0f, p.q[6]};
}

LimbPose get_limb(const JointAngles& a, Limb l) {
  const auto j = limb_joints(l);
  LimbPose p;
  p.q = {a[idx(j[0])].x, a[idx(j[0])].y, a[idx(j[0])].z, a[idx(j[1])].x, a[idx(j[1])].y,
         a[idx(j[2])].x, a[idx(j[2])].z};
  return p;
}

glm::mat4 joint_rotation(glm::vec3 v) {
  const glm::mat4 I(1.0f);
  return glm::rotate(I, v.x, {1, 0, 0}) * glm::rotate(I, v.z, {0, 0, 1}) * glm::rotate(I, v.y, {0, 1, 0});
}

Skeleton::Skeleton(const BodyDims& d, glm::vec3 root) : dims(d), root_position(root) {
  auto& o = offset;
  o[idx(N::humanoid_root)] = root;
  o[idx(N::sacroiliac)] = {0, 0, 0};
  o[idx(N::l_hip)] = {d.hip_half_width, -d.hip_drop, 0};
  o[idx(N::r_hip)] = {-d.hip_half_width, -d.hip_drop, 0};
  o[idx(N::l_knee)] = o[idx(N::r_knee)] = {0, -d.thigh, 0};
  o[idx(N::l_ankle)] = o[idx(N::r_ankle)] = {0, -d.shin, 0};
  o[idx(N::vl5)] = {0, d.spine, 0};
  o[idx(N::skullbase)] = {0, d.chest + d.neck, 0};
  o[idx(N::l_shoulder)] = {d.shoulder_half_width, d.chest, 0};
  o[idx(N::r_shoulder)] = {-d.shoulder_half_width, d.chest, 0};
  o[idx(N::l_elbow)] = o[idx(N::r_elbow)] = {0, -d.upper_arm, 0};
  o[idx(N::l_wrist)] = o[idx(N::r_wrist)] = {0, -d.forearm, 0};
  o[idx(N::l_stick)] = o[idx(N::r_stick)] = {0, -d.grip, 0};
  const glm::vec3 dir = glm::normalize(glm::vec3(0, -1, d.stick_spread));
  o[idx(N::l_stick_tip)] = o[idx(N::r_stick_tip)] = dir * d.stick_front;
}

void Skeleton::forward(const JointAngles& a, std::array<glm::mat4, kNodeCount>& world) const {
  for (int i = 0; i < kNodeCount; ++i) {
    glm::mat4 local = glm::translate(glm::mat4(1.0f), offset[i]);
    if (i < kJointCount) local = local * joint_rotation(a[i]);
    world[i] = i == 0 ? local : world[idx(kParents[i])] * local;
  }
}

}  // namespace vdrum::anim
