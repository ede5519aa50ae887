#include "vdrum/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "shaders.hpp"
#include "vdrum/render/floor_cover.hpp"
#include "vdrum/render/gl_context.hpp"

namespace vdrum::render {
namespace {

struct MaterialSpec {
  glm::vec3 color;  // linear RGB
  float specular, shininess, metal;
  bool vertex_lit;  // dull (broad or no highlight): lit per vertex, shadowed per pixel
};

// Linear-space colours: a wine-red sparkle kit, bronze cymbals, a drummer in a grey t-shirt and jeans.
constexpr std::array<MaterialSpec, kMaterialCount> kMaterials{{
    {{0.07f, 0.065f, 0.065f}, 0.08f, 10.0f, 0.0f, true},  // Floor (stage)
    {{0.07f, 0.065f, 0.065f}, 0.08f, 10.0f, 0.0f, true},  // FarFloor: the same
    {{0.09f, 0.03f, 0.035f}, 0.02f, 4.0f, 0.0f, true},   // Rug
    {{0.42f, 0.03f, 0.06f}, 0.9f, 60.0f, 0.0f, false},    // Shell: lacquered wine red
    {{0.80f, 0.78f, 0.72f}, 0.25f, 20.0f, 0.0f, true},   // Head: coated white
    {{0.03f, 0.03f, 0.035f}, 0.4f, 30.0f, 0.0f, true},    // KickFrontHead: black
    {{0.75f, 0.76f, 0.78f}, 1.2f, 90.0f, 1.0f, false},    // Chrome
    {{0.06f, 0.06f, 0.065f}, 0.5f, 40.0f, 0.3f, false},   // DarkMetal
    {{0.62f, 0.40f, 0.12f}, 1.0f, 50.0f, 0.85f, false},   // Bronze
    {{0.62f, 0.45f, 0.25f}, 0.3f, 30.0f, 0.0f, true},    // Wood (sticks)
    {{0.75f, 0.73f, 0.68f}, 0.05f, 6.0f, 0.0f, true},    // Felt
    {{0.04f, 0.035f, 0.035f}, 0.35f, 25.0f, 0.0f, true}, // Leather
    {{0.62f, 0.40f, 0.29f}, 0.15f, 14.0f, 0.0f, true},   // Skin
    {{0.13f, 0.15f, 0.20f}, 0.04f, 8.0f, 0.0f, true},    // Shirt: dark slate
    {{0.06f, 0.09f, 0.18f}, 0.06f, 10.0f, 0.0f, true},   // Pants: denim
    {{0.75f, 0.75f, 0.74f}, 0.15f, 12.0f, 0.0f, true},   // Shoe: white trainers
    {{0.045f, 0.03f, 0.02f}, 0.2f, 20.0f, 0.0f, false},  // Hair: its highlight per vertex would show the facets
}};

constexpr glm::vec3 kFogColor{0.035f, 0.038f, 0.05f};
constexpr glm::vec3 kKeyLight = glm::vec3(1.0f, 0.94f, 0.84f) * 2.3f;  // folded into each material's constants

unsigned compile(GLenum type, const char* src) {
  const unsigned s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    std::string line(log);
    std::replace(line.begin(), line.end(), '\n', ' ');
    throw GlError("shader does not compile: " + line);
  }
  return s;
}

unsigned link(const char* vs, const char* fs) {
  const unsigned v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  const unsigned p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw GlError(std::string("shader program does not link: ") + log);
  }
  return p;
}

void draw_item(const DrawItem& it) {
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(it.index_count), GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(static_cast<uintptr_t>(it.first_index) * sizeof(uint32_t)));
}

}  // namespace

Renderer::Renderer(const DrummerScene& scene, const RenderOptions& opt) : scene_(scene), opt_(opt) {
  for (int k = 0; k < kSceneKinds; ++k) {
    static const char* const kDefines[kSceneKinds] = {"", "#define METAL\n", "#define VERTEX_LIT\n",
                                                      "#define VERTEX_LIT\n#define FLOOR_TAPS\n",
                                                      "#define VERTEX_LIT\n#define UNSHADOWED\n"};
    const std::string head = std::string("#version 330 core\n") + kDefines[k];
    SceneProgram& sp = scene_progs_[k];
    sp.prog = link((head + shaders::kSceneVertex).c_str(), (head + shaders::kSceneFragment).c_str());
    auto loc = [&](const char* n) { return glGetUniformLocation(sp.prog, n); };
    sp.u = {loc("u_model"), loc("u_normal_matrix"), loc("u_view_projection"), loc("u_light_view_projection"),
            loc("u_eye"), loc("u_key_dir"), loc("u_fill_dir"), loc("u_rim_dir"), loc("u_pool_centre"),
            loc("u_fog_color"), loc("u_base_color"), loc("u_metal"), loc("u_key_diffuse"), loc("u_key_specular"),
            loc("u_shininess4"), loc("u_shadow_map")};
  }
  shadow_prog_ = link(shaders::kShadowVertex, shaders::kShadowFragment);
  id_prog_ = link(shaders::kShadowVertex, shaders::kIdFragment);
  backdrop_prog_ = link(shaders::kBackdropVertex, shaders::kBackdropFragment);
  try {
    post_prog_ = link(shaders::kPostVertex, shaders::kPostFragment);
  } catch (const GlError&) {  // no textureGather with a component (ARB_gpu_shader5)
    post_prog_ = link(shaders::kPostVertex, shaders::kPostFragmentNoGather);
  }
  if (opt_.yuv420) {
    try {
      const std::string head = std::string("#version 330 core\n#extension GL_ARB_gpu_shader5 : require\n") +
                               (opt_.samples <= 1 && opt_.fxaa ? "#define FXAA\n" : "");
      yuv_prog_ = link(shaders::kPostVertex, (head + shaders::kYuvFragment).c_str());
    } catch (const GlError&) {  // no textureGather with a component: RGB only
      yuv_prog_ = 0;
    }
    yuv_scene_ = glGetUniformLocation(yuv_prog_, "u_scene");
    yuv_height_ = glGetUniformLocation(yuv_prog_, "u_height");
  }
  post_scene_ = glGetUniformLocation(post_prog_, "u_scene");
  post_height_ = glGetUniformLocation(post_prog_, "u_height");
  shadow_model_ = glGetUniformLocation(shadow_prog_, "u_model");
  shadow_vp_ = glGetUniformLocation(shadow_prog_, "u_view_projection");
  id_model_ = glGetUniformLocation(id_prog_, "u_model");
  id_vp_ = glGetUniformLocation(id_prog_, "u_view_projection");
  id_value_ = glGetUniformLocation(id_prog_, "u_id");
  backdrop_fog_ = glGetUniformLocation(backdrop_prog_, "u_fog_color");

  const MeshData& m = scene.mesh();
  // Each part's middle (of its bounding box, in its own frame): the lit pass sorts by distance.
  for (const Part& part : scene.parts()) {
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (uint32_t i = part.first_index; i < part.first_index + part.index_count; ++i) {
      lo = glm::min(lo, m.vertices[m.indices[i]].position);
      hi = glm::max(hi, m.vertices[m.indices[i]].position);
    }
    part_middle_.push_back(part.index_count ? (lo + hi) * 0.5f : glm::vec3(0.0f));
  }
  glGenVertexArrays(1, &vao_);
  glGenVertexArrays(1, &empty_vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(Vertex)), m.vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &ebo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indices.size() * sizeof(uint32_t)),
               m.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glBindVertexArray(0);

  // Shadow map: depth texture with hardware comparison (bilinear PCF per tap). The fixed parts'
  // depth is kept in a second one and copied in each frame before the moving parts are drawn.
  auto make_shadow = [&](unsigned& tex, unsigned& fbo) {
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, opt_.shadow_size, opt_.shadow_size, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    // Outside the map nothing casts a shadow: a border at the far plane passes every comparison.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    const float far_border[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, far_border);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw GlError("no OpenGL: shadow framebuffer incomplete");
  };
  make_shadow(shadow_tex_, shadow_fbo_);
  make_shadow(fixed_shadow_tex_, fixed_shadow_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  // Lights: the key high at the front left (the drummer's left, audience side), fill from the
  // right, rim from behind. The shadow camera frames the kit.
  const glm::vec3 c = scene.kit_centre();
  key_dir_ = glm::normalize(glm::vec3(0.45f, 1.0f, 0.55f));
  fill_dir_ = glm::normalize(glm::vec3(-0.8f, 0.4f, 0.3f));
  rim_dir_ = glm::normalize(glm::vec3(-0.2f, 0.6f, -1.0f));
  const glm::vec3 centre{c.x, 0.6f, c.z};
  const glm::mat4 light_view = glm::lookAt(centre + key_dir_ * 4.0f, centre, glm::vec3(0, 1, 0));
  light_vp_ = glm::ortho(-1.7f, 1.7f, -1.7f, 1.7f, 0.5f, 8.0f) * light_view;
  for (size_t i = 0; i < scene.parts().size(); ++i)
    if (scene.parts()[i].casts_shadow && scene.parts()[i].attach == Attach::World)
      fixed_shadow_reach_ = std::max(fixed_shadow_reach_, part_shadow_reach(i, glm::mat4(1.0f)));
}

// How far from the rug's centre the shadow of scene part `part`, placed by `model`, falls: its
// vertices along the key light's rays onto the floor.
float Renderer::part_shadow_reach(size_t part, const glm::mat4& model) const {
  const MeshData& m = scene_.mesh();
  const Part& p = scene_.parts()[part];
  const glm::vec3 ray = -key_dir_;  // from the light, down
  float reach = 0.0f;
  for (uint32_t v = p.first_vertex; v < p.first_vertex + p.vertex_count; ++v) {
    const glm::vec3 q = glm::vec3(model * glm::vec4(m.vertices[v].position, 1.0f));
    const glm::vec3 on_floor = q - ray * (std::max(q.y, 0.0f) / ray.y);
    reach = std::max(reach, glm::length(glm::vec2(on_floor.x - kRugCentre.x, on_floor.z - kRugCentre.z)));
  }
  return reach;
}

float Renderer::shadow_reach(const std::vector<DrawItem>& items) const {
  float reach = 0.0f;
  for (size_t i = 0; i < items.size() && i < scene_.parts().size(); ++i) {
    if (!items[i].casts_shadow) continue;
    reach = std::max(reach, items[i].fixed ? fixed_shadow_reach_ : part_shadow_reach(i, items[i].model));
  }
  return reach;
}

Renderer::~Renderer() {
  release_targets();
  glDeleteFramebuffers(1, &shadow_fbo_);
  glDeleteTextures(1, &shadow_tex_);
  glDeleteFramebuffers(1, &fixed_shadow_fbo_);
  glDeleteTextures(1, &fixed_shadow_tex_);
  glDeleteBuffers(1, &vbo_);
  glDeleteBuffers(1, &ebo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteVertexArrays(1, &empty_vao_);
  for (const SceneProgram& sp : scene_progs_) glDeleteProgram(sp.prog);
  for (unsigned p : {shadow_prog_, id_prog_, backdrop_prog_, post_prog_, yuv_prog_}) glDeleteProgram(p);
}

void Renderer::release_targets() {
  for (unsigned* fbo : {&msaa_fbo_, &scene_fbo_, &out_fbo_, &yuv_fbo_, &backdrop_fbo_}) glDeleteFramebuffers(1, fbo);
  for (unsigned* rb : {&msaa_color_, &msaa_depth_, &scene_depth_, &out_color_, &backdrop_color_})
    glDeleteRenderbuffers(1, rb);
  glDeleteRenderbuffers(4, yuv_planes_);
  glDeleteTextures(1, &scene_color_);
  msaa_fbo_ = scene_fbo_ = out_fbo_ = msaa_color_ = msaa_depth_ = scene_color_ = scene_depth_ = out_color_ = 0;
  backdrop_fbo_ = backdrop_color_ = 0;
  yuv_fbo_ = 0;
  for (unsigned& rb : yuv_planes_) rb = 0;
}

void Renderer::set_offscreen_size(int w, int h) {
  if (w == width_ && h == height_ && out_fbo_) return;
  release_targets();
  width_ = w;
  height_ = h;
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(opt_.samples, 0, static_cast<int>(max_samples));
  auto renderbuffer = [&](unsigned& rb, int samples, GLenum format, GLenum attachment) {
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
  };
  auto check = [&] {
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw GlError("no OpenGL: cannot make a " + std::to_string(w) + "x" + std::to_string(h) + " framebuffer");
  };
  if (samples_ > 1) {
    glGenFramebuffers(1, &msaa_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    renderbuffer(msaa_color_, samples_, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    renderbuffer(msaa_depth_, samples_, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
    check();
  }
  // The scene (or the MSAA resolve) as a texture the post pass reads; its depth serves the ID pass.
  glGenFramebuffers(1, &scene_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, scene_fbo_);
  glGenTextures(1, &scene_color_);
  glBindTexture(GL_TEXTURE_2D, scene_color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, scene_color_, 0);
  renderbuffer(scene_depth_, 0, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
  check();
  glGenFramebuffers(1, &out_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, out_fbo_);
  renderbuffer(out_color_, 0, GL_RGBA8, GL_COLOR_ATTACHMENT0);
  check();
  if (samples_ <= 1) {
    // The backdrop depends on the pixel alone: drawn once here and copied in under each frame.
    // Drawn behind the scene instead, it would cost llvmpipe a depth test on every pixel.
    glGenFramebuffers(1, &backdrop_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, backdrop_fbo_);
    renderbuffer(backdrop_color_, 0, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    check();
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    draw_backdrop();
    glEnable(GL_DEPTH_TEST);
  }
  if (yuv_prog_ && yuv420_fits(w, h)) {
    // Y of the even and of the odd rows (four pixels a texel), U and V (two samples a texel).
    glGenFramebuffers(1, &yuv_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, yuv_fbo_);
    glGenRenderbuffers(4, yuv_planes_);
    const GLenum formats[4] = {GL_RGBA8, GL_RGBA8, GL_RG8, GL_RG8};
    GLenum buffers[4];
    for (int i = 0; i < 4; ++i) {
      glBindRenderbuffer(GL_RENDERBUFFER, yuv_planes_[i]);
      glRenderbufferStorage(GL_RENDERBUFFER, formats[i], w / 4, h / 2);
      buffers[i] = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, buffers[i], GL_RENDERBUFFER, yuv_planes_[i]);
    }
    glDrawBuffers(4, buffers);
    check();
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::shadow_pass(const std::vector<DrawItem>& items) {
  const int n = opt_.shadow_size;
  glViewport(0, 0, n, n);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 3.0f);
  glUseProgram(shadow_prog_);
  glUniformMatrix4fv(shadow_vp_, 1, GL_FALSE, glm::value_ptr(light_vp_));
  auto draw = [&](bool fixed) {
    for (const DrawItem& it : items) {
      if (!it.casts_shadow || it.index_count == 0 || it.fixed != fixed) continue;
      glUniformMatrix4fv(shadow_model_, 1, GL_FALSE, glm::value_ptr(it.model));
      draw_item(it);
    }
  };
  if (!fixed_shadow_ready_) {  // the stands, shells and throne never move: their depth once
    glBindFramebuffer(GL_FRAMEBUFFER, fixed_shadow_fbo_);
    glClear(GL_DEPTH_BUFFER_BIT);
    draw(true);
    fixed_shadow_ready_ = true;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fixed_shadow_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_fbo_);
  glBlitFramebuffer(0, 0, n, n, 0, 0, n, n, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
  draw(false);
  glDisable(GL_POLYGON_OFFSET_FILL);
}

// A full-screen triangle of `prog` over the scene picture into `fbo` (w x h): the FXAA/RGB and YUV passes.
void Renderer::picture_pass(unsigned fbo, int w, int h, unsigned prog, int scene_loc, int height_loc) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(prog);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, scene_color_);
  glUniform1i(scene_loc, 0);
  glUniform1i(height_loc, height_);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(vao_);
  glEnable(GL_DEPTH_TEST);
}

void Renderer::post_pass() { picture_pass(out_fbo_, width_, height_, post_prog_, post_scene_, post_height_); }

void Renderer::yuv_pass() { picture_pass(yuv_fbo_, width_ / 4, height_ / 2, yuv_prog_, yuv_scene_, yuv_height_); }

void Renderer::draw_backdrop() {
  glUseProgram(backdrop_prog_);
  glUniform3fv(backdrop_fog_, 1, glm::value_ptr(kFogColor));
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, shaders::kBackdropVertices);
  glBindVertexArray(vao_);
}

void Renderer::scene_pass(const std::vector<DrawItem>& items, const Camera& cam, int w, int h, bool copy_backdrop) {
  glViewport(0, 0, w, h);
  // Most frames no shadow reaches past the rug: the floor around it then skips the shadow map (a
  // fifth of a frame's cost on llvmpipe). The margin covers the taps' filter (two texels).
  constexpr float kFilterMargin_m = 0.03f;
  const bool floor_unshadowed = !opt_.shadow_whole_floor && shadow_reach(items) + kFilterMargin_m < rug_inscribed_radius_m();
  const glm::mat4 vp = cam.view_projection(static_cast<float>(w) / static_cast<float>(std::max(h, 1)));
  if (copy_backdrop) {  // into the bound draw framebuffer, but for the rows the floor covers
    glBindFramebuffer(GL_READ_FRAMEBUFFER, backdrop_fbo_);
    const RowSpan floor_rows = rows_covered_by_floor(scene_.floor_outline(), vp, cam.eye, h);
    const int below = floor_rows.empty() ? h : floor_rows.first, above = floor_rows.empty() ? h : floor_rows.end;
    if (below > 0) glBlitFramebuffer(0, 0, w, below, 0, 0, w, below, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    if (above < h) glBlitFramebuffer(0, above, w, h, 0, above, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glClear(GL_DEPTH_BUFFER_BIT);  // no colour: the floor or the backdrop covers every pixel nothing else does
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glBindVertexArray(vao_);

  const glm::vec3 pool = scene_.kit_centre();
  for (const SceneProgram& sp : scene_progs_) {
    glUseProgram(sp.prog);
    glUniformMatrix4fv(sp.u.view_projection, 1, GL_FALSE, glm::value_ptr(vp));
    glUniformMatrix4fv(sp.u.light_view_projection, 1, GL_FALSE, glm::value_ptr(light_vp_));
    glUniform3fv(sp.u.eye, 1, glm::value_ptr(cam.eye));
    glUniform3fv(sp.u.key_dir, 1, glm::value_ptr(key_dir_));
    glUniform3fv(sp.u.fill_dir, 1, glm::value_ptr(fill_dir_));
    glUniform3fv(sp.u.rim_dir, 1, glm::value_ptr(rim_dir_));
    glUniform3fv(sp.u.pool_centre, 1, glm::value_ptr(pool));
    glUniform3fv(sp.u.fog_color, 1, glm::value_ptr(kFogColor));
    glUniform1i(sp.u.shadow_map, 0);
  }
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, shadow_tex_);
  // Nearest part first, the floor and rug last, so that early depth tests spare llvmpipe the
  // shading of what is hidden; the backdrop (when it is not copied in first) last of all, only
  // where nothing is.
  draw_order_.clear();
  auto is_floor = [](const DrawItem& it) { return render::is_floor(it.material); };
  for (size_t i = 0; i < items.size(); ++i) {
    if (is_floor(items[i])) continue;
    const glm::vec3 middle =
        i < part_middle_.size() ? glm::vec3(items[i].model * glm::vec4(part_middle_[i], 1.0f)) : cam.eye;
    draw_order_.push_back({glm::dot(middle - cam.eye, middle - cam.eye), static_cast<uint32_t>(i)});
  }
  std::sort(draw_order_.begin(), draw_order_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = items.size(); i-- > 0;)  // the rug, then the floor under it
    if (is_floor(items[i])) draw_order_.push_back({0.0f, static_cast<uint32_t>(i)});
  int last_material = -1, last_kind = -1;
  bool culling = false;
  for (const auto& [d2, index] : draw_order_) {
    const DrawItem& it = items[index];
    if (it.index_count == 0) continue;
    const int mi = static_cast<int>(it.material);
    const MaterialSpec& ms = kMaterials[static_cast<size_t>(mi)];
    const bool unshadowed = it.material == Material::FarFloor || (it.material == Material::Floor && floor_unshadowed);
    const int kind = unshadowed        ? kFarFloorKind
                     : is_floor(it)    ? kFloorKind
                     : ms.vertex_lit && !opt_.light_every_pixel ? kVertexLitKind
                     : ms.metal > 0.0f ? kMetalKind
                                       : kPlainKind;
    const SceneUniforms& u = scene_progs_[kind].u;
    // Back faces are hidden behind front ones, but drawn first they would be shaded and then
    // covered: culled, but for the shells (open tubes: their inside shows past the heads).
    const bool cull = it.material != Material::Shell;
    if (cull != culling) {
      cull ? glEnable(GL_CULL_FACE) : glDisable(GL_CULL_FACE);
      culling = cull;
    }
    if (kind != last_kind) {
      glUseProgram(scene_progs_[kind].prog);
      last_kind = kind;
      last_material = -1;
    }
    if (mi != last_material) {
      const glm::vec3 diffuse = kKeyLight * ms.color * (1.0f - 0.6f * ms.metal);
      const glm::vec3 specular = kKeyLight * ms.specular * glm::mix(glm::vec3(1.0f), ms.color, ms.metal);
      glUniform3fv(u.base_color, 1, glm::value_ptr(ms.color));
      glUniform1f(u.metal, ms.metal);
      glUniform3fv(u.key_diffuse, 1, glm::value_ptr(diffuse));
      glUniform3fv(u.key_specular, 1, glm::value_ptr(specular));
      glUniform1f(u.shininess4, ms.shininess * 0.25f);
      last_material = mi;
    }
    const glm::mat3 nm = glm::inverseTranspose(glm::mat3(it.model));
    glUniformMatrix4fv(u.model, 1, GL_FALSE, glm::value_ptr(it.model));
    glUniformMatrix3fv(u.normal_matrix, 1, GL_FALSE, glm::value_ptr(nm));
    draw_item(it);
  }
  glDisable(GL_CULL_FACE);
  if (copy_backdrop) return;
  glDepthFunc(GL_LEQUAL);  // where nothing is: at the far plane
  glDepthMask(GL_FALSE);
  draw_backdrop();
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
}

void Renderer::draw_to_window(const std::vector<DrawItem>& items, const Camera& cam, int w, int h) {
  glBindVertexArray(vao_);
  shadow_pass(items);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glEnable(GL_MULTISAMPLE);
  scene_pass(items, cam, w, h, false);  // a multisampled window takes no copy
}

void Renderer::draw_offscreen(const std::vector<DrawItem>& items, const Camera& cam) {
  if (!out_fbo_) throw GlError("renderer: set_offscreen_size before drawing offscreen");
  glBindVertexArray(vao_);
  shadow_pass(items);
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? msaa_fbo_ : scene_fbo_);
  scene_pass(items, cam, width_, height_, backdrop_fbo_ != 0);
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, scene_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  rgb_ready_ = !fxaa();
  if (yuv_fbo_) {
    yuv_pass();
  } else if (fxaa()) {
    post_pass();
    rgb_ready_ = true;
  }
}

void Renderer::read_yuv420(uint8_t* dst) {
  if (!yuv_fbo_) throw GlError("renderer: no YUV picture (RenderOptions::yuv420 off, or the size does not fit)");
  const size_t w = static_cast<size_t>(width_), h = static_cast<size_t>(height_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, yuv_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  // The even and the odd rows' Y interleave in the Y plane: each target row lands every other row.
  glPixelStorei(GL_PACK_ROW_LENGTH, width_ / 2);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, width_ / 4, height_ / 2, GL_RGBA, GL_UNSIGNED_BYTE, dst);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, width_ / 4, height_ / 2, GL_RGBA, GL_UNSIGNED_BYTE, dst + w);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glReadBuffer(GL_COLOR_ATTACHMENT2);
  glReadPixels(0, 0, width_ / 4, height_ / 2, GL_RG, GL_UNSIGNED_BYTE, dst + w * h);
  glReadBuffer(GL_COLOR_ATTACHMENT3);
  glReadPixels(0, 0, width_ / 4, height_ / 2, GL_RG, GL_UNSIGNED_BYTE, dst + w * h + w * h / 4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
}

void Renderer::read_rgb(uint8_t* dst) {
  if (!rgb_ready_) {  // the YUV pass made the video's picture: the RGB one on demand
    post_pass();
    rgb_ready_ = true;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fxaa() ? out_fbo_ : scene_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, dst);
  if (fxaa()) return;  // the post pass has already turned it top row first
  // OpenGL's rows go bottom up; pictures go top down. (A full-screen pass would cost llvmpipe more.)
  const size_t stride = static_cast<size_t>(width_) * 3;
  row_.resize(stride);
  for (int y = 0; y < height_ / 2; ++y) {
    uint8_t* a = dst + static_cast<size_t>(y) * stride;
    uint8_t* b = dst + static_cast<size_t>(height_ - 1 - y) * stride;
    std::memcpy(row_.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, row_.data(), stride);
  }
}

void Renderer::draw_ids(const std::vector<DrawItem>& items, const Camera& cam) {
  if (!out_fbo_) throw GlError("renderer: set_offscreen_size before drawing offscreen");
  glBindFramebuffer(GL_FRAMEBUFFER, scene_fbo_);
  glViewport(0, 0, width_, height_);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glBindVertexArray(vao_);
  glUseProgram(id_prog_);
  const glm::mat4 vp = cam.view_projection(static_cast<float>(width_) / static_cast<float>(height_));
  glUniformMatrix4fv(id_vp_, 1, GL_FALSE, glm::value_ptr(vp));
  for (const DrawItem& it : items) {
    if (it.index_count == 0) continue;
    glUniform1f(id_value_, static_cast<float>(it.id));
    glUniformMatrix4fv(id_model_, 1, GL_FALSE, glm::value_ptr(it.model));
    draw_item(it);
  }
}

void Renderer::read_ids(std::vector<uint8_t>& ids, std::vector<float>& depth) {
  const size_t n = static_cast<size_t>(width_) * height_;
  std::vector<uint8_t> rgba(n * 4);
  depth.resize(n);
  ids.resize(n);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, scene_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  std::vector<float> d(n);
  glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, d.data());
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const size_t src = static_cast<size_t>(height_ - 1 - y) * width_ + x, dst = static_cast<size_t>(y) * width_ + x;
      ids[dst] = rgba[src * 4];
      depth[dst] = d[src];
    }
}

}  // namespace vdrum::render
