#include "vdrum/render/geometry.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace vdrum::render {
namespace {
constexpr float kTwoPi = 6.28318530718f;
}

void MeshData::append(const MeshData& m, const glm::mat4& xf) {
  const auto base = static_cast<uint32_t>(vertices.size());
  const glm::mat3 nxf = glm::inverseTranspose(glm::mat3(xf));
  for (const Vertex& v : m.vertices)
    vertices.push_back({glm::vec3(xf * glm::vec4(v.position, 1.0f)), glm::normalize(nxf * v.normal)});
  // A mirroring transform turns faces inside out: keep them counter-clockwise from outside.
  const bool flip = glm::determinant(glm::mat3(xf)) < 0.0f;
  for (size_t k = 0; k + 2 < m.indices.size(); k += 3) {
    indices.push_back(base + m.indices[k]);
    indices.push_back(base + m.indices[k + (flip ? 2 : 1)]);
    indices.push_back(base + m.indices[k + (flip ? 1 : 2)]);
  }
}

MeshData lathe(const std::vector<glm::vec2>& profile, int segments, bool hard) {
  MeshData m;
  const int n = static_cast<int>(profile.size());
  auto ring_normal = [&](int i) {
    // Normal of the profile at point i: perpendicular to the neighbouring segments.
    const glm::vec2 a = profile[std::max(i - 1, 0)], b = profile[std::min(i + 1, n - 1)];
    const glm::vec2 d = b - a;
    glm::vec2 nrm(d.y, -d.x);  // outward for a profile going up with positive radius
    const float len = glm::length(nrm);
    return len > 1e-9f ? nrm / len : glm::vec2(1, 0);
  };
  auto add_ring = [&](glm::vec2 p, glm::vec2 nrm) {
    for (int s = 0; s <= segments; ++s) {
      const float a = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
      const float c = std::cos(a), sn = std::sin(a);
      m.vertices.push_back({{p.x * c, p.y, -p.x * sn}, glm::normalize(glm::vec3(nrm.x * c, nrm.y, -nrm.x * sn))});
    }
  };
  auto add_band = [&](uint32_t r0, uint32_t r1) {
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = r0 + s, b = r0 + s + 1, c = r1 + s, d = r1 + s + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  };
  const uint32_t stride = segments + 1;
  if (hard) {
    for (int i = 0; i + 1 < n; ++i) {
      const glm::vec2 d = profile[i + 1] - profile[i];
      glm::vec2 nrm(d.y, -d.x);
      nrm = glm::length(nrm) > 1e-9f ? glm::normalize(nrm) : glm::vec2(1, 0);
      const auto r0 = static_cast<uint32_t>(m.vertices.size());
      add_ring(profile[i], nrm);
      add_ring(profile[i + 1], nrm);
      add_band(r0, r0 + stride);
    }
  } else {
    for (int i = 0; i < n; ++i) add_ring(profile[i], ring_normal(i));
    for (int i = 0; i + 1 < n; ++i) add_band(i * stride, (i + 1) * stride);
  }
  return m;
}

MeshData cylinder(float r0, float r1, float length, int segments, bool caps) {
  MeshData m = lathe({{r0, 0.0f}, {r1, length}}, segments, true);
  if (caps) {
    m.append(lathe({{0.0f, 0.0f}, {r0, 0.0f}}, segments, true));        // bottom, facing -Y
    m.append(lathe({{r1, length}, {0.0f, length}}, segments, true));    // top, facing +Y
  }
  return m;
}

MeshData sphere(float r, int segments, int rings) {
  std::vector<glm::vec2> p;
  for (int i = 0; i <= rings; ++i) {
    const float a = -kTwoPi / 4 + kTwoPi / 2 * static_cast<float>(i) / static_cast<float>(rings);
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  MeshData m = lathe(p, segments);
  // Exact normals: the lathe's finite differences are slightly off at the poles.
  for (Vertex& v : m.vertices) v.normal = glm::length(v.position) > 0 ? glm::normalize(v.position) : glm::vec3(0, 1, 0);
  return m;
}

glm::mat4 align_y(glm::vec3 a, glm::vec3 b) {
  const glm::vec3 d = b - a;
  const float len = glm::length(d);
  const glm::vec3 dir = len > 1e-9f ? d / len : glm::vec3(0, 1, 0);
  glm::quat q = glm::quat(glm::vec3(0, 1, 0), dir);
  if (glm::dot(dir, glm::vec3(0, 1, 0)) < -0.9999f) q = glm::angleAxis(kTwoPi / 2, glm::vec3(1, 0, 0));
  return glm::translate(glm::mat4(1.0f), a) * glm::mat4_cast(q);
}

MeshData capsule(glm::vec3 a, glm::vec3 b, float ra, float rb, int segments, int rings) {
  const float len = glm::length(b - a);
  std::vector<glm::vec2> p;
  const int half = std::max(rings / 2, 2);
  for (int i = 0; i <= half; ++i) {  // bottom hemisphere
    const float t = -kTwoPi / 4 + kTwoPi / 4 * static_cast<float>(i) / static_cast<float>(half);
    p.push_back({ra * std::cos(t), ra * std::sin(t)});
  }
  for (int i = 0; i <= half; ++i) {  // top hemisphere
    const float t = kTwoPi / 4 * static_cast<float>(i) / static_cast<float>(half);
    p.push_back({rb * std::cos(t), len + rb * std::sin(t)});
  }
  MeshData m;
  m.append(lathe(p, segments), align_y(a, b));
  return m;
}

MeshData rod(glm::vec3 a, glm::vec3 b, float r, int segments) {
  MeshData m;
  m.append(cylinder(r, r, glm::length(b - a), segments, false), align_y(a, b));  // ends are hidden in joints
  return m;
}

MeshData box(glm::vec3 h) {
  MeshData m;
  const glm::vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::vec3& nrm : n) {
    const glm::vec3 u = std::abs(nrm.y) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 v = glm::cross(nrm, u);
    const auto base = static_cast<uint32_t>(m.vertices.size());
    const glm::vec3 c = nrm * h;
    const glm::vec3 du = u * h, dv = v * h;
    m.vertices.push_back({c - du - dv, nrm});
    m.vertices.push_back({c + du - dv, nrm});
    m.vertices.push_back({c + du + dv, nrm});
    m.vertices.push_back({c - du + dv, nrm});
    // u x v = nrm: counter-clockwise seen from outside
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

MeshData loft(const std::vector<LoftRing>& rings, int segments) {
  MeshData m;
  const int n = static_cast<int>(rings.size());
  const uint32_t stride = segments + 1;
  auto point = [&](int i, float a) {
    const LoftRing& r = rings[std::clamp(i, 0, n - 1)];
    return glm::vec3(r.rx * std::cos(a), r.y, r.z_offset - r.rz * std::sin(a));
  };
  for (int i = 0; i < n; ++i) {
    for (int s = 0; s <= segments; ++s) {
      const float a = kTwoPi * static_cast<float>(s) / static_cast<float>(segments);
      const float da = 0.01f;
      const glm::vec3 tangent_a = point(i, a + da) - point(i, a - da);
      const glm::vec3 tangent_y = point(i + 1, a) - point(i - 1, a);
      glm::vec3 nrm = glm::cross(tangent_a, tangent_y);
      if (glm::length(nrm) < 1e-12f) nrm = glm::vec3(0, i == 0 ? -1.0f : 1.0f, 0);
      m.vertices.push_back({point(i, a), glm::normalize(nrm)});
    }
  }
  for (int i = 0; i + 1 < n; ++i)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = i * stride + s, b = a + 1, c = a + stride, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  return m;
}

}  // namespace vdrum::render
