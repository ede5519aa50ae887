#pragma once
// Draws a posed DrummerScene: a shadow pass from the key light (the fixed parts' shadow drawn
// once and kept, only the moving parts drawn per frame), then the lit scene over a backdrop,
// into a window or offscreen; offscreen, anti-aliased by an FXAA pass (which also turns the
// picture top row first, ready to read back) or by MSAA; an ID pass (object ids and depth, no
// anti-aliasing) lets tests check what is where.
// Needs a current OpenGL 3.3 core context (OffscreenContext or WindowContext).
#include <cstdint>
#include <utility>
#include <vector>

#include "vdrum/render/camera.hpp"
#include "vdrum/render/scene.hpp"

namespace vdrum::render {

struct RenderOptions {
  int samples = 0;         // MSAA samples of the offscreen target (clamped to what the driver offers); 0 or 1: none
  bool fxaa = true;        // FXAA post-process when there is no MSAA (a fraction of MSAA's cost on llvmpipe)
  int shadow_size = 512;   // shadow map texels per side (a small map stays in cache: llvmpipe samples it faster)
  bool yuv420 = false;     // offscreen: also make the picture as planar YUV 4:2:0 for read_yuv420 (see yuv420())
  // The floor around the rug takes the shadow map's taps only in frames where a shadow can reach
  // it (the renderer checks every caster); true: in every frame (the same picture, for tests).
  bool shadow_whole_floor = false;
  // The dull materials (cloth, skin, felt, wood, leather, the drum heads) are lit per vertex and
  // shadowed per pixel; true: lit per pixel as the rest (the reference the tests compare with).
  bool light_every_pixel = false;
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
  // Whether draw_offscreen makes the YUV picture: asked for, the width a multiple of 4 and the
  // height of 2, and the driver has textureGather (ARB_gpu_shader5).
  bool yuv420() const { return yuv_fbo_ != 0; }
  static bool yuv420_fits(int w, int h) { return w % 4 == 0 && h % 2 == 0; }
  // The last offscreen picture as planar YUV 4:2:0, BT.709 limited range ("tv"), top row first:
  // the Y plane (width * height bytes), then U and V (width/2 * height/2 each). Needs yuv420().
  void read_yuv420(uint8_t* dst);
  // Object ids (ObjectId / surface_id) and window-space depth (0..1) of each pixel, top row first.
  void draw_ids(const std::vector<DrawItem>& items, const Camera& cam);
  void read_ids(std::vector<uint8_t>& ids, std::vector<float>& depth);

  int samples() const { return samples_; }
  const glm::mat4& light_view_projection() const { return light_vp_; }  // the key light's shadow camera
  // How far from the rug's centre (kRugCentre, on the floor) the casters' shadows reach, posed as
  // `items` (the scene's parts, in order): the fixed parts' reach is measured once.
  float shadow_reach(const std::vector<DrawItem>& items) const;
  bool fxaa() const { return samples_ <= 1 && opt_.fxaa; }

 private:
  float part_shadow_reach(size_t part, const glm::mat4& model) const;
  void shadow_pass(const std::vector<DrawItem>& items);
  void picture_pass(unsigned fbo, int w, int h, unsigned prog, int scene_loc, int height_loc);
  void post_pass();
  void yuv_pass();
  void scene_pass(const std::vector<DrawItem>& items, const Camera& cam, int w, int h, bool copy_backdrop);
  void draw_backdrop();
  void release_targets();

  const DrummerScene& scene_;
  RenderOptions opt_;
  unsigned vao_ = 0, vbo_ = 0, ebo_ = 0, empty_vao_ = 0;
  unsigned shadow_prog_ = 0, id_prog_ = 0, backdrop_prog_ = 0;
  unsigned post_prog_ = 0;
  unsigned shadow_fbo_ = 0, shadow_tex_ = 0;
  unsigned fixed_shadow_fbo_ = 0, fixed_shadow_tex_ = 0;  // the fixed parts' shadow, drawn once
  bool fixed_shadow_ready_ = false;
  unsigned msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0;
  unsigned scene_fbo_ = 0, scene_color_ = 0, scene_depth_ = 0;  // single-sample scene (texture: post input)
  unsigned out_fbo_ = 0, out_color_ = 0;                        // the finished picture, top row first
  unsigned backdrop_fbo_ = 0, backdrop_color_ = 0;  // the backdrop (a screen-space picture), drawn once
  unsigned yuv_prog_ = 0;                            // 0: no textureGather, no YUV
  unsigned yuv_fbo_ = 0, yuv_planes_[4] = {};         // Y even rows, Y odd rows, U, V
  bool rgb_ready_ = false;                            // the RGB post pass has run for this picture
  float fixed_shadow_reach_ = 0.0f;                   // shadow_reach of the fixed parts
  int yuv_scene_ = -1, yuv_height_ = -1;
  int width_ = 0, height_ = 0, samples_ = 0;
  glm::mat4 light_vp_{1.0f};
  glm::vec3 key_dir_{0.0f}, fill_dir_{0.0f}, rim_dir_{0.0f};
  struct SceneUniforms {
    int model, normal_matrix, view_projection, light_view_projection, eye, key_dir, fill_dir, rim_dir,
        pool_centre, fog_color, base_color, metal, key_diffuse, key_specular, shininess4, shadow_map;
  };
  // The scene shader's variants: the plain materials, the metals, the floor and rug, the far floor.
  static constexpr int kPlainKind = 0, kMetalKind = 1, kVertexLitKind = 2, kFloorKind = 3, kFarFloorKind = 4,
                       kSceneKinds = 5;
  struct SceneProgram {
    unsigned prog = 0;
    SceneUniforms u{};
  } scene_progs_[kSceneKinds];
  int shadow_model_ = -1, shadow_vp_ = -1, id_model_ = -1, id_vp_ = -1, id_value_ = -1, backdrop_fog_ = -1;
  int post_scene_ = -1, post_height_ = -1;
  std::vector<uint8_t> row_;
  std::vector<glm::vec3> part_middle_;                   // per scene part, in its own frame
  std::vector<std::pair<float, uint32_t>> draw_order_;  // (squared distance, item), per frame
};

}  // namespace vdrum::render
