#pragma once
// Draws a posed DrummerScene: a shadow pass from the key light, then the lit scene over a
// backdrop, into a window or an offscreen multisampled framebuffer whose pixels can be read
// back; an ID pass (object ids and depth, no anti-aliasing) lets tests check what is where.
// Needs a current OpenGL 3.3 core context (OffscreenContext or WindowContext).
#include <cstdint>
#include <vector>

#include "vdrum/render/camera.hpp"
#include "vdrum/render/scene.hpp"

namespace vdrum::render {

struct RenderOptions {
  int samples = 4;         // MSAA samples of the offscreen target (clamped to what the driver offers)
  int shadow_size = 1024;  // shadow map texels per side
};

class Renderer {
 public:
  Renderer(const DrummerScene& scene, const RenderOptions& opt = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Into the window's default framebuffer (of size w x h).
  void draw_to_window(const std::vector<DrawItem>& items, const Camera& cam, int w, int h);

  // Offscreen: allocates (or resizes) the targets.
  void set_offscreen_size(int w, int h);
  int width() const { return width_; }
  int height() const { return height_; }
  void draw_offscreen(const std::vector<DrawItem>& items, const Camera& cam);
  // The last offscreen picture, RGB, top row first: width * height * 3 bytes.
  void read_rgb(uint8_t* dst);
  // Object ids (ObjectId / surface_id) and window-space depth (0..1) of each pixel, top row first.
  void draw_ids(const std::vector<DrawItem>& items, const Camera& cam);
  void read_ids(std::vector<uint8_t>& ids, std::vector<float>& depth);

  int samples() const { return samples_; }

 private:
  void shadow_pass(const std::vector<DrawItem>& items);
  void scene_pass(const std::vector<DrawItem>& items, const Camera& cam, int w, int h);
  void release_targets();

  const DrummerScene& scene_;
  RenderOptions opt_;
  unsigned vao_ = 0, vbo_ = 0, ebo_ = 0, empty_vao_ = 0;
  unsigned scene_prog_ = 0, shadow_prog_ = 0, id_prog_ = 0, backdrop_prog_ = 0;
  unsigned shadow_fbo_ = 0, shadow_tex_ = 0;
  unsigned msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;
  unsigned resolve_fbo_ = 0, resolve_color_ = 0, resolve_depth_ = 0;
  int width_ = 0, height_ = 0, samples_ = 0;
  glm::mat4 light_vp_{1.0f};
  glm::vec3 key_dir_{0.0f}, fill_dir_{0.0f}, rim_dir_{0.0f};
  std::vector<uint8_t> row_;
  struct SceneUniforms {
    int model, normal_matrix, view_projection, light_view_projection, eye, base_color, specular, shininess,
        metal, key_dir, fill_dir, rim_dir, pool_centre, fog_color, shadow_map, shadow_texel;
  } u_{};
  int shadow_model_ = -1, shadow_vp_ = -1, id_model_ = -1, id_vp_ = -1, id_value_ = -1, backdrop_fog_ = -1;
};

}  // namespace vdrum::render
