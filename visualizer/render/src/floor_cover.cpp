#include "vdrum/render/floor_cover.hpp"

#include <algorithm>
#include <cmath>

namespace vdrum::render {
namespace {

// Sutherland-Hodgman: the part of a convex polygon (clip space) where dot(plane, p) >= 0.
std::vector<glm::vec4> clip(const std::vector<glm::vec4>& poly, glm::vec4 plane) {
  std::vector<glm::vec4> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const glm::vec4 a = poly[i], b = poly[(i + 1) % poly.size()];
    const float da = glm::dot(plane, a), db = glm::dot(plane, b);
    if (da >= 0.0f) out.push_back(a);
    if ((da >= 0.0f) != (db >= 0.0f)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// The y interval where the vertical line x = c crosses the polygon (NDC); false if it misses it.
bool crossing(const std::vector<glm::vec2>& poly, float c, float& lo, float& hi) {
  lo = 1e30f;
  hi = -1e30f;
  for (size_t i = 0; i < poly.size(); ++i) {
    const glm::vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    if ((a.x - c) * (b.x - c) > 0.0f || a.x == b.x) continue;
    const float y = a.y + (c - a.x) / (b.x - a.x) * (b.y - a.y);
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  return lo < hi;
}

}  // namespace

RowSpan rows_covered_by_floor(const std::vector<glm::vec3>& outline, const glm::mat4& view_projection, glm::vec3 eye,
                              int height) {
  if (outline.size() < 3 || !(eye.y > 0.0f) || height <= 0) return {};
  std::vector<glm::vec4> poly;
  for (const glm::vec3& p : outline) poly.push_back(view_projection * glm::vec4(p.x, 0.0f, p.z, 1.0f));
  poly = clip(poly, {0.0f, 0.0f, 1.0f, 1.0f});   // near: z >= -w
  poly = clip(poly, {0.0f, 0.0f, -1.0f, 1.0f});  // far: z <= w
  poly = clip(poly, {0.0f, 0.0f, 0.0f, 1.0f});   // in front of the eye
  std::vector<glm::vec2> ndc;
  for (const glm::vec4& p : poly)
    if (p.w > 1e-6f) ndc.push_back(glm::vec2(p) / p.w);
  if (ndc.size() < 3) return {};
  // Convex: a row is covered where both the picture's left and right edges are.
  float l0, l1, r0, r1;
  if (!crossing(ndc, -1.0f, l0, l1) || !crossing(ndc, 1.0f, r0, r1)) return {};
  const float lo = std::max(l0, r0), hi = std::min(l1, r1);
  // Rows whose centre lies two rows inside [lo, hi]: rasterisation and rounding need a margin.
  const float row = 2.0f / static_cast<float>(height);
  RowSpan s;
  s.first = std::max(0, static_cast<int>(std::ceil((lo + 1.0f) / row - 0.5f)) + 2);
  s.end = std::min(height, static_cast<int>(std::floor((hi + 1.0f) / row - 0.5f)) + 1 - 2);
  if (s.empty()) return {};
  return s;
}

}  // namespace vdrum::render
