#pragma once
// Simple meshes for the avatar and the kit (low triangle counts), in the local frame of the node
// they belong to. The exporter writes them; a renderer may draw them directly.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vdrum/animation/kit.hpp"
#include "vdrum/animation/skeleton.hpp"

namespace vdrum::anim {

struct Mesh {
  std::vector<glm::vec3> positions, normals;
  std::vector<uint32_t> indices;  // triangles
  glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};
  float metallic = 0.0f, roughness = 0.7f;
  void append(const Mesh& m, const glm::mat4& xf);
};

// A closed cylinder (cone if r0 != r1) along +Y from y = 0 to y = length.
Mesh cylinder(float r0, float r1, float length, int segments);
Mesh box(glm::vec3 size);  // centred at the origin

// The mesh hung on an avatar node (empty for nodes that carry none, such as the stick tips).
Mesh avatar_mesh(const Skeleton& sk, Node n);

// Kit meshes. Names: "<piece>_body" (drum shell and head, cymbal), "hihat_stand", "kick_pedal",
// "hihat_pedal", "kick_beater", "throne". Each is in the frame of the node of that name.
struct KitMesh {
  std::string name;
  Mesh mesh;
};
std::vector<KitMesh> kit_meshes(const Kit& kit);

}  // namespace vdrum::anim
