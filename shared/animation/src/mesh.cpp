#include "vdrum/animation/mesh.hpp"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace vdrum::anim {
namespace {
constexpr float kTau = 6.28318530718f;
const glm::vec4 kSkin{0.80f, 0.62f, 0.50f, 1.0f}, kShirt{0.15f, 0.22f, 0.35f, 1.0f}, kJeans{0.12f, 0.14f, 0.20f, 1.0f};
const glm::vec4 kWood{0.85f, 0.70f, 0.45f, 1.0f}, kShell{0.55f, 0.05f, 0.08f, 1.0f}, kBrass{0.85f, 0.68f, 0.25f, 1.0f};
const glm::vec4 kChrome{0.75f, 0.75f, 0.78f, 1.0f}, kShoe{0.08f, 0.08f, 0.08f, 1.0f};
}  // namespace

void Mesh::append(const Mesh& m, const glm::mat4& xf) {
  const uint32_t base = static_cast<uint32_t>(positions.size());
  const glm::mat3 nx = glm::transpose(glm::inverse(glm::mat3(xf)));
  for (size_t i = 0; i < m.positions.size(); ++i) {
    positions.push_back(glm::vec3(xf * glm::vec4(m.positions[i], 1.0f)));
    normals.push_back(glm::normalize(nx * m.normals[i]));
  }
  for (uint32_t i : m.indices) indices.push_back(base + i);
}

Mesh cylinder(float r0, float r1, float len, int n) {
  Mesh m;
  const float slope = (r0 - r1) / len;
  for (int i = 0; i <= n; ++i) {  // side: duplicated seam for clean normals
    const float a = kTau * static_cast<float>(i % n) / static_cast<float>(n);
    const glm::vec3 dir(std::cos(a), 0.0f, std::sin(a));
    const glm::vec3 nrm = glm::normalize(glm::vec3(dir.x, slope, dir.z));
    m.positions.push_back(dir * r0);
    m.normals.push_back(nrm);
    m.positions.push_back(dir * r1 + glm::vec3(0, len, 0));
    m.normals.push_back(nrm);
  }
  for (int i = 0; i < n; ++i) {
    const uint32_t a = static_cast<uint32_t>(2 * i), b = a + 1, c = a + 2, d = a + 3;
    m.indices.insert(m.indices.end(), {a, b, c, c, b, d});
  }
  for (int cap = 0; cap < 2; ++cap) {
    const float y = cap ? len : 0.0f, r = cap ? r1 : r0;
    const glm::vec3 nrm(0, cap ? 1.0f : -1.0f, 0);
    const uint32_t centre = static_cast<uint32_t>(m.positions.size());
    m.positions.push_back({0, y, 0});
    m.normals.push_back(nrm);
    for (int i = 0; i < n; ++i) {
      const float a = kTau * static_cast<float>(i) / static_cast<float>(n);
      m.positions.push_back({r * std::cos(a), y, r * std::sin(a)});
      m.normals.push_back(nrm);
    }
    for (int i = 0; i < n; ++i) {
      const uint32_t p = centre + 1 + static_cast<uint32_t>(i), q = centre + 1 + static_cast<uint32_t>((i + 1) % n);
      if (cap) m.indices.insert(m.indices.end(), {centre, q, p});
      else m.indices.insert(m.indices.end(), {centre, p, q});
    }
  }
  return m;
}

Mesh box(glm::vec3 s) {
  Mesh m;
  const glm::vec3 h = s * 0.5f;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      glm::vec3 n(0.0f);
      n[axis] = static_cast<float>(sign);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      for (int k = 0; k < 4; ++k) {
        glm::vec3 p(0.0f);
        p[axis] = h[axis] * static_cast<float>(sign);
        p[u] = h[u] * ((k == 1 || k == 2) ? 1.0f : -1.0f);
        p[v] = h[v] * (k >= 2 ? 1.0f : -1.0f);
        m.positions.push_back(p);
        m.normals.push_back(n);
      }
      if (sign > 0) m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      else m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
  return m;
}

namespace {
// A limb segment hanging along -Y from the joint.
Mesh segment(float r0, float r1, float len, glm::vec4 color) {
  Mesh m;
  m.append(cylinder(r1, r0, len, 10), glm::translate(glm::mat4(1.0f), {0, -len, 0}));
  m.color = color;
  return m;
}
}  // namespace

Mesh avatar_mesh(const Skeleton& sk, Node n) {
  const BodyDims& d = sk.dims;
  switch (n) {
    case Node::sacroiliac: {
      Mesh m = box({2.0f * d.hip_half_width + 0.10f, 0.14f, 0.20f});
      m.color = kJeans;
      return m;
    }
    case Node::vl5: {
      Mesh m;
      m.append(cylinder(0.13f, 0.17f, d.chest + 0.04f, 12), glm::scale(glm::mat4(1.0f), {1.0f, 1.0f, 0.65f}));
      m.color = kShirt;
      return m;
    }
    case Node::skullbase: {
      Mesh m;
      m.append(cylinder(0.045f, 0.045f, 0.06f, 10), glm::mat4(1.0f));
      m.append(cylinder(0.085f, 0.075f, 0.22f, 12), glm::translate(glm::mat4(1.0f), {0, 0.05f, 0.01f}));
      m.color = kSkin;
      return m;
    }
    case Node::l_shoulder: case Node::r_shoulder: return segment(0.05f, 0.04f, d.upper_arm, kShirt);
    case Node::l_elbow: case Node::r_elbow: return segment(0.038f, 0.03f, d.forearm, kSkin);
    case Node::l_wrist: case Node::r_wrist: {
      Mesh m = box({0.05f, d.grip + 0.03f, 0.09f});
      Mesh out;
      out.append(m, glm::translate(glm::mat4(1.0f), {0, -(d.grip + 0.03f) * 0.5f, 0}));
      out.color = kSkin;
      return out;
    }
    case Node::l_hip: case Node::r_hip: return segment(0.075f, 0.055f, d.thigh, kJeans);
    case Node::l_knee: case Node::r_knee: return segment(0.05f, 0.04f, d.shin, kJeans);
    case Node::l_ankle: case Node::r_ankle: {
      Mesh out;
      const float len = d.heel_back + d.toe_front + 0.04f;
      out.append(box({0.09f, 0.07f, len}),
                 glm::translate(glm::mat4(1.0f), {0, -d.heel_drop + 0.035f, (d.toe_front - d.heel_back) * 0.5f}));
      out.color = kShoe;
      return out;
    }
    case Node::l_stick: case Node::r_stick: {
      const glm::vec3 dir = glm::normalize(glm::vec3(0, -1, d.stick_spread));
      const float len = d.stick_front + d.stick_back;
      // Align +Y with the stick, starting at the butt.
      const glm::vec3 axis = glm::cross(glm::vec3(0, 1, 0), dir);
      const float angle = std::acos(glm::clamp(dir.y, -1.0f, 1.0f));
      glm::mat4 xf = glm::translate(glm::mat4(1.0f), -dir * d.stick_back);
      if (glm::length(axis) > 1e-6f) xf = glm::rotate(xf, angle, glm::normalize(axis));
      Mesh out;
      out.append(cylinder(0.0075f, 0.0045f, len, 8), xf);
      out.color = kWood;
      return out;
    }
    default: return {};
  }
}

std::vector<KitMesh> kit_meshes(const Kit& kit) {
  std::vector<KitMesh> out;
  for (int p = 0; p < kKitPieceCount; ++p) {
    const KitPiece piece = static_cast<KitPiece>(p);
    const PieceGeometry& g = kit.pieces[p];
    const float r = g.diameter_m * 0.5f;
    Mesh m;
    if (piece == KitPiece::Crash || piece == KitPiece::Ride || piece == KitPiece::HiHat) {
      m.append(cylinder(r, 0.04f, 0.012f + g.depth_m * 0.3f, 24), glm::translate(glm::mat4(1.0f), {0, -0.006f - g.depth_m * 0.3f, 0}));
      m.color = kBrass;
      m.metallic = 0.8f;
      m.roughness = 0.35f;
    } else if (piece == KitPiece::Kick) {
      // The kick lies on its side: the batter head at the origin, the shell along +Z.
      m.append(cylinder(r, r, g.depth_m, 24), glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {1, 0, 0}));
      m.color = kShell;
    } else {
      m.append(cylinder(r, r, g.depth_m, 20), glm::translate(glm::mat4(1.0f), {0, -g.depth_m, 0}));
      m.color = kShell;
    }
    out.push_back({std::string(kit_piece_name(piece)) + "_body", m});
  }
  {
    const PieceGeometry& hh = kit.piece(KitPiece::HiHat);
    Mesh m;
    m.append(cylinder(hh.diameter_m * 0.5f, 0.04f, 0.012f, 24), glm::translate(glm::mat4(1.0f), {0, -0.02f, 0}));
    m.append(cylinder(0.012f, 0.012f, hh.position.y - 0.02f, 8), glm::translate(glm::mat4(1.0f), {0, -hh.position.y, 0}));
    m.color = kChrome;
    m.metallic = 0.9f;
    m.roughness = 0.3f;
    out.push_back({"hihat_stand", m});
  }
  for (const char* name : {"kick_pedal", "hihat_pedal"}) {
    const Pedal& p = std::string(name) == "kick_pedal" ? kit.kick_pedal : kit.hihat_pedal;
    Mesh m;
    m.append(box({0.09f, 0.015f, p.length_m}), glm::translate(glm::mat4(1.0f), {0, 0, p.length_m * 0.5f}));
    m.color = kChrome;
    m.metallic = 0.9f;
    m.roughness = 0.4f;
    out.push_back({name, m});
  }
  {
    const float len = kit.beater_length();
    Mesh m;
    m.append(cylinder(0.005f, 0.005f, len - 0.03f, 8), glm::mat4(1.0f));
    m.append(cylinder(0.03f, 0.03f, 0.05f, 12),
             glm::rotate(glm::translate(glm::mat4(1.0f), {-0.025f, len - 0.015f, 0}), glm::radians(-90.0f), {0, 0, 1}));
    m.color = kChrome;
    out.push_back({"kick_beater", m});
  }
  {
    Mesh m;
    m.append(cylinder(0.18f, 0.18f, 0.08f, 16), glm::translate(glm::mat4(1.0f), {0, -0.08f, 0}));
    m.append(cylinder(0.025f, 0.025f, kit.seat.y - 0.12f, 8), glm::translate(glm::mat4(1.0f), {0, -(kit.seat.y - 0.04f), 0}));
    m.color = kShoe;
    out.push_back({"throne", m});
  }
  return out;
}

}  // namespace vdrum::anim
