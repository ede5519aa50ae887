// The drummer's world as parts: the kit's shells, heads, cymbals, stands and pedals, the throne,
// the floor, and an avatar made of tapered capsules and lofts hung on the skeleton's nodes.
#include "vdrum/render/scene.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace vdrum::render {
namespace {

using anim::Node;
using anim::idx;
constexpr float kPi = 3.14159265358979f;

glm::vec3 xform(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }
glm::mat4 translate(glm::vec3 v) { return glm::translate(glm::mat4(1.0f), v); }

// A cymbal: a bell and a bow whose top surface passes through y = 0 at the strike radius, so a
// stick at the strike point touches the metal. Top and bottom surfaces (seen from both sides).
constexpr float kCymbalSlope = 0.07f, kCymbalThick = 0.0018f, kCupFraction = 0.22f;
float cymbal_top_y(float radius, float cup_h, float hit_radius) {
  return kCymbalSlope * (hit_radius - kCupFraction * radius) + cup_h;
}
MeshData cymbal(float radius, float cup_h, float hit_radius, int segments) {
  const float cup_r = kCupFraction * radius, slope = kCymbalSlope, thick = kCymbalThick;
  auto bow_y = [&](float r) { return slope * (hit_radius - r); };
  // The bow is straight (one band, its own normal), the bell rounded; the underside, seen less,
  // the same without the bell's crown.
  const float base_y = bow_y(cup_r);
  const std::vector<glm::vec2> bell{{cup_r, base_y}, {cup_r * 0.75f, base_y + cup_h * 0.7f},
                                    {cup_r * 0.3f, base_y + cup_h}, {0.0f, base_y + cup_h}};
  const glm::vec2 down(0.0f, -thick);
  MeshData m = lathe({{radius, bow_y(radius)}, {cup_r, base_y}}, segments, true);
  m.append(lathe(bell, segments));
  m.append(lathe({bell[3] + down, bell[1] + down, bell[0] + down}, segments));
  m.append(lathe({{cup_r, base_y - thick}, {radius, bow_y(radius) - thick}}, segments, true));
  // No band along the edge: under 2 mm, less than a pixel from any camera, it cost llvmpipe a
  // row of sliver triangles for nothing.
  return m;
}

// A drum's hoops and lugs in its own frame: +Y along the axis, the batter head at y = 0.
// dir = -1: the shell goes down from the head (snare, toms); +1: up (the kick, turned afterwards).
void drum_hoops_and_lugs(MeshData& chrome, float r, float depth, int lugs, float dir) {
  const float tube = 0.0055f;
  auto hoop = [&](float y) {
    // The outside of the tube: one bevel from its outer bottom to its inner top. The tube is a few
    // pixels thick from any camera: a rounder profile would only be slivers to llvmpipe.
    chrome.append(lathe({{r + tube, y - tube}, {r, y + tube}}, 14, true));
    // the inner face of the hoop
    chrome.append(lathe({{r, y + tube}, {r, y - tube}}, 14, true));
  };
  hoop(dir * -0.001f);
  hoop(dir * (depth - 0.003f));
  for (int i = 0; i < lugs; ++i) {
    const float a = 2 * kPi * (static_cast<float>(i) + 0.5f) / static_cast<float>(lugs);
    const glm::vec3 out(std::cos(a), 0, -std::sin(a));
    const float y = dir * depth * 0.5f;
    const glm::mat4 at = translate(out * (r + 0.008f) + glm::vec3(0, y, 0)) *
                         glm::rotate(glm::mat4(1.0f), a, glm::vec3(0, 1, 0));
    chrome.append(box({0.009f, std::min(0.035f, depth * 0.3f), 0.012f}), at);
  }
}

}  // namespace

void DrummerScene::add(const MeshData& m, Attach a, int which, Material mat, uint8_t id, bool shadow) {
  Part p;
  p.first_index = static_cast<uint32_t>(mesh_.indices.size());
  p.first_vertex = static_cast<uint32_t>(mesh_.vertices.size());
  mesh_.append(m);
  p.index_count = static_cast<uint32_t>(mesh_.indices.size()) - p.first_index;
  p.vertex_count = static_cast<uint32_t>(mesh_.vertices.size()) - p.first_vertex;
  p.attach = a;
  p.which = static_cast<uint8_t>(which);
  p.material = mat;
  p.id = static_cast<ObjectId>(id);
  p.casts_shadow = shadow;
  parts_.push_back(p);
}

void DrummerScene::add(const MeshData& m, Attach a, int which, Material mat, ObjectId id, bool shadow) {
  add(m, a, which, mat, static_cast<uint8_t>(id), shadow);
}

DrummerScene::DrummerScene(const anim::Kit& kit, const anim::Skeleton& skeleton) {
  build_kit(kit);
  build_avatar(skeleton);
  centre_ = kit_centre_of(kit);
}

glm::vec3 DrummerScene::kit_centre_of(const anim::Kit& kit) {
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (int p = 0; p < kKitPieceCount; ++p) {
    if (!kit.pieces[p].present) continue;
    lo = glm::min(lo, kit.pieces[p].position);
    hi = glm::max(hi, kit.pieces[p].position);
  }
  return lo.x < hi.x ? (lo + hi) * 0.5f : glm::vec3(0, 0.8f, 0.4f);
}

void DrummerScene::build_kit(const anim::Kit& kit) {
  // Floor and rug: receive shadows, cast none.
  {
    // Rings, so that the per-vertex stage pool and fog are smooth across the floor. Nothing of the
    // floor lies under the rug, where llvmpipe would rasterise and depth-test it for nothing.
    const glm::mat4 centre = translate(kRugCentre);
    auto floor_rings = [&](std::vector<float> radii, Material m) {
      std::vector<glm::vec2> rings;
      for (float r : radii) rings.push_back({r, 0.0f});
      MeshData floor;
      floor.append(lathe(rings, kFloorSegments, true), centre);
      add(floor, Attach::World, 0, m, ObjectId::Floor, false);
    };
    floor_rings({kFloorRadius_m, 8.0f, 5.0f, kFarFloorRadius_m}, Material::FarFloor);
    // The floor's edge: the far floor's outer ring, vertex for vertex (the same lathe's first ring).
    const MeshData edge = lathe({{kFloorRadius_m, 0.0f}, {kFloorRadius_m, 0.0f}}, kFloorSegments, true);
    for (int i = 0; i < kFloorSegments; ++i) floor_outline_.push_back(xform(centre, edge.vertices[i].position));
    floor_rings({kFarFloorRadius_m, 2.9f, 2.2f, 1.8f, kRugRadius_m}, Material::Floor);
    MeshData rug;
    rug.append(lathe({{kRugRadius_m, 0.0f}, {kRugRadius_m, 0.004f}}, kFloorSegments, true), centre);
    rug.append(lathe({{kRugRadius_m, 0.004f}, {1.0f, 0.004f}, {0.0f, 0.004f}}, kFloorSegments, true), centre);
    add(rug, Attach::World, 0, Material::Rug, ObjectId::Floor, false);
  }
  MeshData chrome, dark, shell, felt, leather;
  auto tripod = [&](glm::vec3 foot_centre, float top_y, float spread) {
    const glm::vec3 collar = foot_centre + glm::vec3(0, top_y, 0);
    for (int i = 0; i < 3; ++i) {
      const float a = 2 * kPi * static_cast<float>(i) / 3 + 0.5f;
      const glm::vec3 foot = foot_centre + glm::vec3(spread * std::cos(a), 0.012f, spread * std::sin(a));
      chrome.append(rod(collar, foot, 0.008f, 6));
      dark.append(sphere(0.014f, 5, 2), translate(foot));
    }
    dark.append(cylinder(0.02f, 0.02f, 0.05f, 12), translate(collar - glm::vec3(0, 0.03f, 0)));
  };

  for (int pi = 0; pi < kKitPieceCount; ++pi) {
    const anim::PieceGeometry& g = kit.pieces[pi];
    if (!g.present) continue;
    const auto piece = static_cast<KitPiece>(pi);
    const float r = g.diameter_m * 0.5f;
    const glm::mat4& F = g.frame;
    switch (piece) {
      case KitPiece::Kick: {
        // The kick lies on its side: its axis along +Z, the batter head facing the drummer.
        const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), kPi / 2, glm::vec3(1, 0, 0));  // +Y -> +Z
        shell.append(lathe({{r, 0.0f}, {r, g.depth_m}}, 28, true), F * turn);
        MeshData ch;
        drum_hoops_and_lugs(ch, r, g.depth_m, 8, 1.0f);
        chrome.append(ch, F * turn);
        // Batter head (moves with the piece body), facing -Y in the turned frame: the drummer.
        MeshData head;
        head.append(lathe({{0.0f, -0.002f}, {r, -0.002f}}, 28, true), turn);
        add(head, Attach::PieceBody, pi, Material::Head, surface_id(piece));
        MeshData front;
        front.append(lathe({{r, g.depth_m}, {0.0f, g.depth_m}}, 28, true), F * turn);
        add(front, Attach::World, 0, Material::KickFrontHead, ObjectId::Shell);
        // Spurs at the front, down to the floor.
        for (float side : {-1.0f, 1.0f}) {
          const glm::vec3 a = xform(F, {side * r * 0.8f, -r * 0.35f, g.depth_m * 0.75f});
          const glm::vec3 b = a + glm::vec3(side * 0.16f, 0, 0.05f);
          chrome.append(rod(a, {b.x, 0.01f, b.z}, 0.007f, 8));
        }
        // Tom holder block on top of the shell.
        dark.append(box({0.035f, 0.02f, 0.05f}), translate(xform(F, {0, r + 0.015f, g.depth_m * 0.45f})));
        break;
      }
      case KitPiece::Snare:
      case KitPiece::TomHigh:
      case KitPiece::TomMid:
      case KitPiece::TomFloor: {
        MeshData s = lathe({{r, -g.depth_m}, {r, -0.002f}}, 28, true);
        shell.append(s, F);
        // Inside of the bottom: a dark resonant head.
        dark.append(lathe({{0.0f, -g.depth_m + 0.002f}, {r, -g.depth_m + 0.002f}}, 24, true), F);
        MeshData ch;
        drum_hoops_and_lugs(ch, r, g.depth_m, piece == KitPiece::Snare ? 8 : 6, -1.0f);
        chrome.append(ch, F);
        add(lathe({{r, 0.0f}, {0.0f, 0.0f}}, 28, true), Attach::PieceBody, pi, Material::Head, surface_id(piece));
        if (piece == KitPiece::Snare) {
          const glm::vec3 top = xform(F, {0, -g.depth_m - 0.03f, 0});
          const glm::vec3 base{top.x, 0.0f, top.z - 0.02f};
          chrome.append(rod(base + glm::vec3(0, 0.3f, 0), top, 0.011f, 10));
          for (int i = 0; i < 3; ++i) {
            const float a = 2 * kPi * static_cast<float>(i) / 3 + 0.3f;
            const glm::vec3 arm = xform(F, {0.75f * r * std::cos(a), -g.depth_m - 0.005f, 0.75f * r * std::sin(a)});
            chrome.append(rod(top, arm, 0.006f, 6));
          }
          tripod(base, 0.32f, 0.26f);
        } else if (piece == KitPiece::TomFloor) {
          for (int i = 0; i < 3; ++i) {
            const float a = 2 * kPi * static_cast<float>(i) / 3 + 0.9f;
            const glm::vec3 dir(std::cos(a), 0, std::sin(a));
            const glm::vec3 top = xform(F, dir * (r + 0.02f) + glm::vec3(0, -g.depth_m * 0.3f, 0));
            const glm::vec3 foot = top + glm::vec3(dir.x * 0.07f, 0, dir.z * 0.07f);
            chrome.append(rod(top, {foot.x, 0.01f, foot.z}, 0.0075f, 8));
            dark.append(sphere(0.015f, 5, 2), translate({foot.x, 0.012f, foot.z}));
          }
        } else if (kit.piece(KitPiece::Kick).present) {
          const anim::PieceGeometry& k = kit.piece(KitPiece::Kick);
          const glm::vec3 a = xform(k.frame, {0, k.diameter_m * 0.5f + 0.03f, k.depth_m * 0.45f});
          const glm::vec3 b = xform(F, {0, -g.depth_m * 0.55f, -r - 0.015f});
          const glm::vec3 elbow{b.x, b.y - 0.07f, b.z};
          chrome.append(rod(a, elbow, 0.011f, 10));
          chrome.append(rod(elbow, b, 0.009f, 10));
          dark.append(box({0.02f, 0.03f, 0.015f}), translate(b));
        }
        break;
      }
      case KitPiece::HiHat:
      case KitPiece::Crash:
      case KitPiece::Ride: {
        const float hit_r = glm::length(glm::vec2(g.hit_local.x, g.hit_local.z));
        const float cup = std::clamp(g.depth_m, 0.012f, 0.022f);
        add(cymbal(r, cup, hit_r, 20), Attach::PieceBody, pi, Material::Bronze, surface_id(piece));
        // The nut on top turns with the cymbal.
        MeshData nut;
        nut.append(cylinder(0.012f, 0.008f, 0.02f, 10), translate({0, cymbal_top_y(r, cup, hit_r) - 0.002f, 0}));
        add(nut, Attach::PieceBody, pi, Material::DarkMetal, ObjectId::Hardware);
        const glm::vec3 under = xform(F, {0, piece == KitPiece::HiHat ? -0.03f : -0.01f, 0});
        const glm::vec3 base{under.x, 0.0f, under.z};
        if (piece == KitPiece::HiHat) {
          // The bottom cymbal, bell down, just under the top one; the pull rod moves with the top.
          // Bell down, edge just under the top cymbal's edge (they meet at the rim when closed).
          const float top_edge = kCymbalSlope * (hit_r - r) - kCymbalThick;
          MeshData bottom;
          bottom.append(cymbal(r, cup, r, 20), F * translate({0, top_edge - kCymbalThick - 0.0008f, 0}) *
                                                   glm::scale(glm::mat4(1.0f), {1, -1, 1}));
          add(bottom, Attach::World, 0, Material::Bronze, ObjectId::Hardware);
          add(rod({0, 0, 0}, {0, 0.09f, 0}, 0.004f, 6), Attach::PieceBody, pi, Material::Chrome, ObjectId::Hardware);
          chrome.append(rod(base + glm::vec3(0, 0.3f, 0), under, 0.013f, 12));
          tripod(base, 0.32f, 0.28f);
          // The rod from the pedal up into the stand.
          const glm::vec3 pedal_front = kit.hihat_pedal.hinge + glm::vec3(0, 0.02f, kit.hihat_pedal.length_m);
          chrome.append(rod(pedal_front, base + glm::vec3(0, 0.3f, 0), 0.004f, 6));
        } else {
          chrome.append(rod(base + glm::vec3(0, 0.35f, 0), under, 0.012f, 12));
          dark.append(sphere(0.02f, 10, 6), translate(under));
          tripod(base, 0.36f, 0.32f);
        }
        break;
      }
      default: break;
    }
  }

  // Pedals: the footboards move; the frames and the beater's posts stand still.
  auto footboard = [&](const anim::Pedal& p, Attach a) {
    MeshData b;
    b.append(box({0.045f, 0.007f, p.length_m * 0.5f}), translate({0, 0.012f, p.length_m * 0.5f}));
    b.append(box({0.03f, 0.004f, 0.02f}), translate({0, 0.022f, p.length_m - 0.03f}));
    add(b, a, 0, Material::DarkMetal, ObjectId::Hardware);
    dark.append(box({0.055f, 0.008f, 0.05f}), translate({p.hinge.x, 0.008f, p.hinge.z - 0.02f}));
    dark.append(box({0.065f, 0.004f, p.length_m * 0.55f}), translate({p.hinge.x, 0.004f, p.hinge.z + p.length_m * 0.5f}));
  };
  footboard(kit.kick_pedal, Attach::KickPedal);
  footboard(kit.hihat_pedal, Attach::HiHatPedal);
  {
    const glm::vec3 pv = kit.beater_pivot;
    for (float side : {-1.0f, 1.0f}) {
      const glm::vec3 post{pv.x + side * 0.055f, 0.0f, pv.z};
      chrome.append(rod(post, post + glm::vec3(0, pv.y + 0.03f, 0), 0.008f, 8));
    }
    dark.append(rod(pv - glm::vec3(0.06f, 0, 0), pv + glm::vec3(0.06f, 0, 0), 0.007f, 8));
    const float len = kit.beater_length();
    MeshData shaft = rod({0, 0, 0}, {0, len - 0.05f, 0}, 0.0045f, 8);
    add(shaft, Attach::Beater, 0, Material::Chrome, ObjectId::Beater);
    // A felt ball whose surface touches the head at the beater tip.
    MeshData ball;
    ball.append(sphere(0.028f, 10, 6), translate({0, len - 0.028f, 0}));
    add(ball, Attach::Beater, 0, Material::Felt, ObjectId::Beater);
  }

  // The throne: a round cushion under the pelvis, on a pole and a tripod.
  {
    const glm::vec3 seat = kit.seat + glm::vec3(0, -0.085f, -0.05f);
    leather.append(lathe({{0.0f, -0.05f}, {0.17f, -0.05f}, {0.185f, -0.03f}, {0.19f, 0.0f},
                          {0.18f, 0.025f}, {0.15f, 0.038f}, {0.0f, 0.042f}},
                         24),
                   translate(seat));
    chrome.append(rod({seat.x, 0.25f, seat.z}, seat - glm::vec3(0, 0.05f, 0), 0.018f, 12));
    tripod({seat.x, 0.0f, seat.z}, 0.27f, 0.3f);
  }

  add(shell, Attach::World, 0, Material::Shell, ObjectId::Shell);
  add(chrome, Attach::World, 0, Material::Chrome, ObjectId::Hardware);
  add(dark, Attach::World, 0, Material::DarkMetal, ObjectId::Hardware);
  add(leather, Attach::World, 0, Material::Leather, ObjectId::Hardware);
}

void DrummerScene::build_avatar(const anim::Skeleton& sk) {
  const anim::BodyDims& d = sk.dims;
  const auto body = static_cast<uint8_t>(ObjectId::Body);
  auto on = [&](Node n, const MeshData& m, Material mat, uint8_t id) { add(m, Attach::Node, idx(n), mat, id); };
  constexpr int kSeg = 10, kRings = 6;

  // Pelvis and torso: lofted ellipses, the chest a little forward of the spine.
  on(Node::humanoid_root,
     loft({{-0.12f, 0.0f, 0.0f, -0.02f}, {-0.11f, 0.11f, 0.08f, -0.02f}, {-0.07f, 0.155f, 0.115f, -0.015f},
           {0.0f, 0.155f, 0.11f, -0.01f}, {0.08f, 0.14f, 0.10f, -0.01f}, {0.1f, 0.0f, 0.0f, -0.01f}},
          kSeg),
     Material::Pants, body);
  on(Node::vl5,
     loft({{-0.09f, 0.0f, 0.0f}, {-0.08f, 0.135f, 0.095f}, {0.02f, 0.14f, 0.1f, 0.005f},
           {0.14f, 0.16f, 0.11f, 0.015f}, {0.26f, 0.18f, 0.115f, 0.015f}, {d.chest - 0.02f, 0.175f, 0.1f, 0.0f},
           {d.chest + 0.02f, 0.12f, 0.075f, 0.0f}, {d.chest + 0.04f, 0.0f, 0.0f, 0.0f}},
          kSeg),
     Material::Shirt, body);
  on(Node::vl5, capsule({0, d.chest, 0}, {0, d.chest + d.neck, 0.01f}, 0.048f, 0.045f, 12, 6), Material::Skin, body);

  // Head: skull, hair cap (behind and above, so the face shows), nose, eyes.
  {
    MeshData head;
    head.append(sphere(1.0f, 12, 8), translate({0, 0.1f, 0.02f}) * glm::scale(glm::mat4(1.0f), {0.078f, 0.108f, 0.095f}));
    head.append(sphere(0.016f, 8, 6), translate({0, 0.085f, 0.113f}));
    for (float side : {-1.0f, 1.0f})
      head.append(sphere(0.018f, 8, 6), translate({side * 0.078f, 0.095f, 0.015f}));  // ears
    on(Node::skullbase, head, Material::Skin, body);
    MeshData hair;
    hair.append(sphere(1.0f, 12, 8), translate({0, 0.118f, 0.0f}) * glm::scale(glm::mat4(1.0f), {0.083f, 0.105f, 0.094f}));
    for (float side : {-1.0f, 1.0f})
      hair.append(sphere(0.0095f, 6, 4), translate({side * 0.03f, 0.112f, 0.103f}));  // eyes
    on(Node::skullbase, hair, Material::Hair, body);
  }

  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const Node shoulder = left ? Node::l_shoulder : Node::r_shoulder;
    const Node elbow = left ? Node::l_elbow : Node::r_elbow;
    const Node wrist = left ? Node::l_wrist : Node::r_wrist;
    const Node stick = left ? Node::l_stick : Node::r_stick;
    const Node hip = left ? Node::l_hip : Node::r_hip;
    const Node knee = left ? Node::l_knee : Node::r_knee;
    const Node ankle = left ? Node::l_ankle : Node::r_ankle;

    // Arm: a t-shirt sleeve over the upper arm, bare forearm, a fist round the stick.
    on(shoulder, capsule({0, 0, 0}, {0, -d.upper_arm * 0.45f, 0}, 0.058f, 0.05f, kSeg, kRings), Material::Shirt, body);
    on(shoulder, capsule({0, 0, 0}, {0, -d.upper_arm, 0}, 0.043f, 0.037f, kSeg, kRings), Material::Skin, body);
    on(elbow, capsule({0, 0, 0}, {0, -d.forearm, 0}, 0.037f, 0.029f, kSeg, kRings), Material::Skin, body);
    {
      MeshData fist;
      fist.append(sphere(1.0f, 12, 8), translate({0, -d.grip * 0.7f, 0.005f}) *
                                           glm::scale(glm::mat4(1.0f), {0.034f, 0.052f, 0.044f}));
      on(wrist, fist, Material::Skin, body);
    }
    {
      const glm::vec3 dir = glm::normalize(glm::vec3(0, -1, d.stick_spread));
      // A few pixels thick: 6 sides are round enough, and fewer slivers cost llvmpipe less.
      MeshData s = capsule(-dir * d.stick_back, dir * (d.stick_front - 0.012f), 0.0075f, 0.0048f, 6, 3);
      s.append(sphere(0.0062f, 6, 4), translate(dir * (d.stick_front - 0.0055f)));
      on(stick, s, Material::Wood, static_cast<uint8_t>(left ? ObjectId::LeftStick : ObjectId::RightStick));
    }

    // Leg: jeans, trainers from heel to toe.
    on(hip, capsule({0, 0, 0}, {0, -d.thigh, 0}, 0.078f, 0.058f, kSeg, kRings), Material::Pants, body);
    on(knee, capsule({0, 0, 0}, {0, -d.shin, 0}, 0.056f, 0.043f, kSeg, kRings), Material::Pants, body);
    {
      const glm::vec3 heel = sk.heel_local(), toe = sk.toe_local();
      MeshData shoe = capsule(heel + glm::vec3(0, 0.035f, 0.025f), toe + glm::vec3(0, 0.028f, -0.025f), 0.038f, 0.032f, 12, 6);
      shoe.append(box({0.042f, 0.006f, (toe.z - heel.z) * 0.5f + 0.01f}),
                  translate({0, heel.y + 0.005f, (heel.z + toe.z) * 0.5f}));
      on(ankle, shoe, Material::Shoe, body);
    }
  }
}

void DrummerScene::pose(const anim::Frame& f, std::vector<DrawItem>& out) const {
  out.resize(parts_.size());
  for (size_t i = 0; i < parts_.size(); ++i) {
    const Part& p = parts_[i];
    glm::mat4 m(1.0f);
    switch (p.attach) {
      case Attach::World: break;
      case Attach::Node: m = f.nodes[p.which]; break;
      case Attach::PieceBody: m = f.pieces[p.which].body; break;
      case Attach::KickPedal: m = f.kick_pedal; break;
      case Attach::HiHatPedal: m = f.hihat_pedal; break;
      case Attach::Beater: m = f.kick_beater; break;
    }
    out[i] = {p.first_index, p.index_count, m, p.material, static_cast<uint8_t>(p.id), p.casts_shadow,
              p.attach == Attach::World};
  }
}

}  // namespace vdrum::render
