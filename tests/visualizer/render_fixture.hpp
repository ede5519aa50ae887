#pragma once
// One offscreen OpenGL context (EGL surfaceless, Mesa) for all rendering tests of a process, and
// helpers that look at the ID/depth buffer: which objects are where, in 3D.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <set>
#include <vector>

#include <glm/glm.hpp>

#include "vdrum/animation/animation.hpp"
#include "vdrum/render/camera.hpp"
#include "vdrum/render/gl_context.hpp"
#include "vdrum/render/renderer.hpp"
#include "vdrum/render/scene.hpp"

namespace vdrum::test {

inline render::OffscreenContext& gl() {
  static render::OffscreenContext ctx;
  return ctx;
}

inline const anim::Drummer& drummer() {
  static const anim::Drummer d = anim::load_drummer();
  return d;
}

inline NoteEvent drum_note(double t, int note, int velocity = 100) {
  NoteEvent n;
  n.time_s = t;
  n.note = static_cast<uint8_t>(note);
  n.velocity = static_cast<uint8_t>(velocity);
  n.channel = kGmDrumChannel;
  return n;
}

struct IdPicture {
  int width = 0, height = 0;
  std::vector<uint8_t> ids;
  std::vector<float> depth;
  glm::mat4 inverse_vp{1.0f};
  glm::mat4 vp{1.0f};

  glm::vec3 world_at(int x, int y) const {
    const glm::vec4 ndc((x + 0.5f) / width * 2 - 1, 1 - (y + 0.5f) / height * 2, depth[y * width + x] * 2 - 1, 1);
    const glm::vec4 w = inverse_vp * ndc;
    return glm::vec3(w) / w.w;
  }
  // Pixel of a world point (may be outside the picture).
  glm::ivec2 pixel_of(glm::vec3 p) const {
    const glm::vec4 c = vp * glm::vec4(p, 1);
    return {static_cast<int>((c.x / c.w * 0.5f + 0.5f) * width), static_cast<int>((0.5f - c.y / c.w * 0.5f) * height)};
  }
  // The smallest 3D distance from p to a visible pixel showing one of `want`, searching a square
  // of `radius_px` around p's projection; 1e9 when there is none.
  float nearest(glm::vec3 p, const std::set<uint8_t>& want, int radius_px) const {
    const glm::ivec2 c = pixel_of(p);
    float best = 1e9f;
    for (int y = std::max(0, c.y - radius_px); y <= std::min(height - 1, c.y + radius_px); ++y)
      for (int x = std::max(0, c.x - radius_px); x <= std::min(width - 1, c.x + radius_px); ++x)
        if (want.count(ids[y * width + x])) best = std::min(best, glm::length(world_at(x, y) - p));
    return best;
  }
  // For a person debugging a failure: the ID buffer as a grey PGM picture.
  void dump(const std::string& path) const {
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
      std::fprintf(f, "P5 %d %d 255\n", width, height);
      for (uint8_t v : ids) std::fputc(static_cast<uint8_t>(v * 9), f);
      std::fclose(f);
    }
  }
  int count(uint8_t id) const {
    int n = 0;
    for (uint8_t v : ids) n += v == id;
    return n;
  }
};

// Renders the ID pass of the scene posed at t, seen by cam.
class IdRenderer {
 public:
  IdRenderer(const anim::Animation& a, int w, int h) : anim_(a) {
    gl();
    scene_ = std::make_unique<render::DrummerScene>(a.kit(), a.poses().skeleton);
    renderer_ = std::make_unique<render::Renderer>(*scene_);
    renderer_->set_offscreen_size(w, h);
  }
  IdPicture at(double t, const render::Camera& cam) {
    anim_.sample(t, frame_);
    scene_->pose(frame_, items_);
    renderer_->draw_ids(items_, cam);
    IdPicture p;
    p.width = renderer_->width();
    p.height = renderer_->height();
    renderer_->read_ids(p.ids, p.depth);
    p.vp = cam.view_projection(static_cast<float>(p.width) / p.height);
    p.inverse_vp = glm::inverse(p.vp);
    return p;
  }
  const anim::Frame& frame() const { return frame_; }
  render::Renderer& renderer() { return *renderer_; }
  const render::DrummerScene& scene() const { return *scene_; }

 private:
  const anim::Animation& anim_;
  std::unique_ptr<render::DrummerScene> scene_;
  std::unique_ptr<render::Renderer> renderer_;
  anim::Frame frame_;
  std::vector<render::DrawItem> items_;
};

}  // namespace vdrum::test
