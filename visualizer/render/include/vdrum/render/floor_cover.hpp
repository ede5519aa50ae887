#pragma once
// Which rows of the picture the floor covers from side to side: there the renderer need not copy
// the backdrop in, since the floor (or something in front of it) is drawn on every pixel.
#include <vector>

#include <glm/glm.hpp>

namespace vdrum::render {

struct RowSpan {
  int first = 0, end = 0;  // rows [first, end), OpenGL's order (row 0 at the bottom); empty if end <= first
  bool empty() const { return end <= first; }
};

// outline: the floor's edge, a convex polygon in the plane y = 0, in order (the far floor's outer
// ring). view_projection and eye: the camera's. A conservative answer: rows near the edge are left
// out, and none is covered when the eye is not above the floor (which is culled from below).
RowSpan rows_covered_by_floor(const std::vector<glm::vec3>& outline, const glm::mat4& view_projection, glm::vec3 eye,
                              int height);

}  // namespace vdrum::render
