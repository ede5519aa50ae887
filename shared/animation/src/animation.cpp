// Sampling the planned performance at any time.
#include "vdrum/animation/animation.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace vdrum::anim {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr double kSwingFade_s = 0.06;   // a cymbal settles before its next hit, so the strike point is exact
constexpr float kHeadDepth_m = 0.003f;  // drum head displacement at full velocity
constexpr float kHeadDecay_s = 0.05f, kHeadHz = 18.0f;

Segment segment_of(KeyKind from, KeyKind to) {
  if (to == KeyKind::Contact) return Segment::BeforeContact;
  if (from == KeyKind::Contact) return Segment::ContactAfter;
  return Segment::AfterBefore;
}

constexpr std::array<int, kLimbDof> kDofJoint{0, 0, 0, 1, 1, 2, 2};

}  // namespace

LimbPose Animation::limb_pose(Limb l, double t) const {
  const std::vector<KeyFrame>& k = tracks_[static_cast<size_t>(l)];
  if (t <= k.front().time_s) return k.front().pose;
  if (t >= k.back().time_s) return k.back().pose;
  const auto it = std::upper_bound(k.begin(), k.end(), t, [](double x, const KeyFrame& f) { return x < f.time_s; });
  const KeyFrame& b = *it;
  const KeyFrame& a = *(it - 1);
  const float u = static_cast<float>((t - a.time_s) / (b.time_s - a.time_s));
  const LimbScripts& scripts = is_arm(l) ? poses_.data.arm_scripts : poses_.data.leg_scripts;
  const auto& sc = scripts[static_cast<size_t>(segment_of(a.kind, b.kind))];
  LimbPose p;
  for (int i = 0; i < kLimbDof; ++i) p.q[i] = a.pose.q[i] + (b.pose.q[i] - a.pose.q[i]) * sc[kDofJoint[i]](u);
  p.lift = a.pose.lift + (b.pose.lift - a.pose.lift) * sc[2](u);
  return p;
}

glm::vec3 Animation::strike_point(Limb arm, DrumEvent e) const {
  const EventSpec& ev = kit_.event(e);
  if (!is_arm(arm)) return ev.hit_world;
  const glm::vec3 piece_x = glm::vec3(kit_.piece(ev.piece).frame * glm::vec4(1, 0, 0, 0));
  return ev.hit_world + (arm == Limb::LeftArm ? 1.0f : -1.0f) * kit_.hit_spread_m * piece_x;
}

glm::vec3 Animation::torso_angles(double t) const {
  float v = static_cast<float>(kUpright);
  if (!torso_.empty()) {
    if (t <= torso_.front().time_s) v = torso_.front().lean;
    else if (t >= torso_.back().time_s) v = torso_.back().lean;
    else {
      const auto it = std::upper_bound(torso_.begin(), torso_.end(), t, [](double x, const TorsoKey& k) { return x < k.time_s; });
      const TorsoKey &b = *it, &a = *(it - 1);
      const float u = static_cast<float>((t - a.time_s) / (b.time_s - a.time_s));
      v = a.lean + (b.lean - a.lean) * u * u * (3.0f - 2.0f * u);
    }
  }
  const int i = std::clamp(static_cast<int>(v), 0, kLeanCount - 2);
  const float f = v - static_cast<float>(i);
  return poses_.lean_vl5[i] + (poses_.lean_vl5[i + 1] - poses_.lean_vl5[i]) * f;
}

std::vector<double> Animation::key_times() const {
  std::vector<double> t;
  for (const TorsoKey& k : torso_) t.push_back(k.time_s);
  for (const auto& k : tracks_)
    for (const KeyFrame& f : k) t.push_back(f.time_s);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

void Animation::sample(double t, Frame& f) const {
  f.time_s = t;
  f.angles = poses_.base;
  f.angles[idx(Node::vl5)] = torso_angles(t);
  for (int l = 0; l < kLimbCount; ++l) {
    const LimbPose p = limb_pose(static_cast<Limb>(l), t);
    set_limb(f.angles, static_cast<Limb>(l), p);
    f.lift[l] = p.lift;
  }
  poses_.skeleton.forward(f.angles, f.nodes);
  f.stick_tip[0] = glm::vec3(f.nodes[idx(Node::l_stick_tip)][3]);
  f.stick_tip[1] = glm::vec3(f.nodes[idx(Node::r_stick_tip)][3]);

  const EventSpec& bass = kit_.event(DrumEvent::Bass);
  const int kick_leg = bass.limbs[2] ? 2 : 3, hihat_leg = 5 - kick_leg;
  const float kick_lift = std::clamp(f.lift[kick_leg], 0.0f, 1.2f), hh_lift = std::clamp(f.lift[hihat_leg], 0.0f, 1.0f);
  auto pedal = [](const Pedal& p, float lift) {
    const float deg = p.down_deg + lift * (p.up_deg - p.down_deg);
    return glm::rotate(glm::translate(glm::mat4(1.0f), p.hinge), -glm::radians(deg), {1, 0, 0});
  };
  f.kick_pedal = pedal(kit_.kick_pedal, kick_lift);
  f.hihat_pedal = pedal(kit_.hihat_pedal, hh_lift);
  const glm::vec3 to_head = bass.hit_world - kit_.beater_pivot;
  const float beater_len = glm::length(to_head);
  const glm::mat4 aim = glm::mat4_cast(glm::quat(glm::vec3(0, 1, 0), to_head / beater_len));
  f.beater_rad = -glm::radians(kit_.beater_back_deg) * kick_lift;
  f.kick_beater = glm::rotate(glm::translate(glm::mat4(1.0f), kit_.beater_pivot), f.beater_rad, {1, 0, 0}) * aim;
  f.kick_beater_tip = glm::vec3(f.kick_beater * glm::vec4(0, beater_len, 0, 1));

  for (int p = 0; p < kKitPieceCount; ++p) {
    const PieceGeometry& g = kit_.pieces[p];
    PieceState& s = f.pieces[p];
    s = PieceState{};
    s.body = g.frame;
    const KitPiece piece = static_cast<KitPiece>(p);
    if (piece == KitPiece::HiHat) {
      s.open_m = kit_.hihat_open_gap_m * hh_lift;
      s.body = glm::translate(g.frame, {0, s.open_m, 0});
      continue;
    }
    const auto& hits = piece_hits_[p];
    const auto it = std::upper_bound(hits.begin(), hits.end(), t, [](double x, const PieceHit& h) { return x < h.time_s; });
    if (it == hits.begin()) continue;
    const PieceHit& h = *(it - 1);
    const float dt = static_cast<float>(t - h.time_s);
    if (piece == KitPiece::Crash || piece == KitPiece::Ride) {
      float fade = 1.0f;
      if (it != hits.end() && it->time_s - t < kSwingFade_s) fade = static_cast<float>((it->time_s - t) / kSwingFade_s);
      s.swing_rad = glm::radians(g.swing_deg) * h.velocity * std::exp(-dt / g.swing_decay_s) *
                    std::sin(2.0f * kPi * g.swing_hz * dt) * fade;
      glm::vec3 axis = glm::cross(glm::vec3(0, 1, 0), g.hit_local);
      axis = glm::length(axis) > 1e-4f ? glm::normalize(axis) : glm::vec3(1, 0, 0);
      s.body = glm::rotate(g.frame, s.swing_rad, axis);
    } else {
      s.head_offset_m = -kHeadDepth_m * h.velocity * std::exp(-dt / kHeadDecay_s) * std::sin(2.0f * kPi * kHeadHz * dt);
      const glm::vec3 normal = piece == KitPiece::Kick ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
      s.body = glm::translate(g.frame, normal * s.head_offset_m);
    }
  }
}

}  // namespace vdrum::anim
