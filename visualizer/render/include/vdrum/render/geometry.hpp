#pragma once
// Triangle meshes for the avatar and the kit, built on the CPU once (a few thousand triangles:
// llvmpipe draws ~10k at 60 fps at 720p). Everything is in meters, in the frame of the node or
// kit piece the mesh hangs on.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vdrum::render {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
};

struct MeshData {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;  // triangles, counter-clockwise seen from outside

  // Appends m transformed by xf (normals by its inverse transpose).
  void append(const MeshData& m, const glm::mat4& xf = glm::mat4(1.0f));
  size_t triangle_count() const { return indices.size() / 3; }
};

// A profile turned about +Y: points (radius, y) from bottom to top; smooth normals along the
// profile unless `hard` (then each band has its own flat-ish normals, for crisp edges).
MeshData lathe(const std::vector<glm::vec2>& profile, int segments, bool hard = false);
// A tube from y = 0 to y = length, radius r0 at the bottom and r1 at the top, closed with caps.
MeshData cylinder(float r0, float r1, float length, int segments, bool caps = true);
MeshData sphere(float r, int segments, int rings);
// A tapered capsule from `a` to `b` with radii ra and rb.
MeshData capsule(glm::vec3 a, glm::vec3 b, float ra, float rb, int segments, int rings);
// A cylinder between two points.
MeshData rod(glm::vec3 a, glm::vec3 b, float r, int segments);
MeshData box(glm::vec3 half_size);
// An ellipsoid-like loft: rings of (y, half width x, half depth z), bottom to top, each ring an ellipse.
struct LoftRing {
  float y, rx, rz, z_offset = 0.0f;
};
MeshData loft(const std::vector<LoftRing>& rings, int segments);

// The transform taking +Y onto the direction a->b, placed at a.
glm::mat4 align_y(glm::vec3 a, glm::vec3 b);

}  // namespace vdrum::render
