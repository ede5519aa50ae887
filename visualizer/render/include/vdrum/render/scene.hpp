#pragma once
// The drummer and the kit as a list of parts, each a mesh hung on something the animation moves
// (an avatar node, a kit piece's moving body, a pedal, the beater) or fixed in the world.
// Built once from the kit and the skeleton; per frame `pose` only copies transforms from the
// sampled Frame into the draw list (no allocation, no planning).
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "vdrum/animation/animation.hpp"
#include "vdrum/render/geometry.hpp"

namespace vdrum::render {

enum class Material : uint8_t {
  Floor, FarFloor, Rug, Shell, Head, KickFrontHead, Chrome, DarkMetal, Bronze, Wood, Felt, Leather,
  Skin, Shirt, Pants, Shoe, Hair, Count
};
inline constexpr int kMaterialCount = static_cast<int>(Material::Count);
// FarFloor: the floor beyond where any shadow can fall (the renderer lights it per vertex alone).
inline constexpr bool is_floor(Material m) { return m == Material::Floor || m == Material::FarFloor || m == Material::Rug; }

// The stage: a rug around the kit, and the floor around the rug, from the rug's edge out to
// the far floor's inner edge, then the far floor out to the horizon.
inline constexpr glm::vec3 kRugCentre{0.0f, 0.0f, 0.25f};
inline constexpr float kRugRadius_m = 1.45f, kFarFloorRadius_m = 3.8f, kFloorRadius_m = 14.0f;
inline constexpr int kFloorSegments = 24;  // the floor's rings and the rug's edge, vertex for vertex
// The rug's edge is a polygon of kFloorSegments sides: the radius of its inscribed circle.
inline float rug_inscribed_radius_m() { return kRugRadius_m * std::cos(3.14159265f / static_cast<float>(kFloorSegments)); }

// What a pixel of the ID buffer shows (tests look for sticks on drum heads with it).
enum class ObjectId : uint8_t {
  Background = 0, Floor = 1, Hardware = 2, Body = 3, LeftStick = 4, RightStick = 5, Beater = 6,
  Shell = 7,
  SurfaceBase = 16,  // + KitPiece index: the playing surface (drum head, cymbal) of that piece
};
inline constexpr uint8_t surface_id(KitPiece p) { return static_cast<uint8_t>(16 + static_cast<int>(p)); }

enum class Attach : uint8_t { World, Node, PieceBody, KickPedal, HiHatPedal, Beater };

struct Part {
  uint32_t first_index = 0, index_count = 0;
  uint32_t first_vertex = 0, vertex_count = 0;  // its vertices in the mesh (in its own frame)
  Attach attach = Attach::World;
  uint8_t which = 0;  // node or piece index
  Material material = Material::Shell;
  ObjectId id = ObjectId::Hardware;
  bool casts_shadow = true;
};

struct DrawItem {
  uint32_t first_index, index_count;
  glm::mat4 model;
  Material material;
  uint8_t id;
  bool casts_shadow;
  bool fixed;  // fixed in the world (model never changes): its shadow is drawn once and kept
};

class DrummerScene {
 public:
  DrummerScene(const anim::Kit& kit, const anim::Skeleton& skeleton);

  const MeshData& mesh() const { return mesh_; }  // every part, one vertex and index buffer
  const std::vector<Part>& parts() const { return parts_; }
  size_t triangle_count() const { return mesh_.triangle_count(); }
  glm::vec3 kit_centre() const { return centre_; }
  // The floor's edge (the far floor's outer ring, y = 0), a convex polygon in order.
  const std::vector<glm::vec3>& floor_outline() const { return floor_outline_; }
  static glm::vec3 kit_centre_of(const anim::Kit& kit);  // the middle of the pieces' bounding box

  // Fills `out` (resized once) with every part at the frame's pose.
  void pose(const anim::Frame& frame, std::vector<DrawItem>& out) const;

 private:
  void add(const MeshData& m, Attach a, int which, Material mat, ObjectId id, bool shadow = true);
  void add(const MeshData& m, Attach a, int which, Material mat, uint8_t id, bool shadow = true);
  void build_kit(const anim::Kit& kit);
  void build_avatar(const anim::Skeleton& sk);

  MeshData mesh_;
  std::vector<Part> parts_;
  glm::vec3 centre_{0.0f};
  std::vector<glm::vec3> floor_outline_;
};

}  // namespace vdrum::render
