// Where a rendered video frame's time goes, at 1280x720 on this machine's OpenGL (llvmpipe):
// sampling and posing, drawing (shadow, scene, anti-aliasing; the video's YUV pass or the PNGs'
// RGB one) and reading the picture back, for each setting, over frames spread across the first
// 20 s (every camera shot). CPU time counts every thread of the process (llvmpipe's too), so
// it is the figure that holds on a shared machine; wall time shows what the threads overlap.
// Build: cmake --build build --target render_stage_bench
// Run:   build/bin/render_stage_bench [MIDI] [FRAMES] [WIDTHxHEIGHT]   (LP_NUM_THREADS=N to vary;
//        STAGE_ONLY=PREFIX runs only the settings whose name starts so, e.g. STAGE_ONLY="FXAA, Y")
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "vdrum/animation/animation.hpp"
#include "vdrum/render/camera.hpp"
#include "vdrum/render/director.hpp"
#include "vdrum/render/gl_context.hpp"
#include "vdrum/render/renderer.hpp"
#include "vdrum/render/scene.hpp"
#include "vdrum/smf.hpp"

using namespace vdrum;

namespace {
double now_s(clockid_t c) {
  timespec ts;
  clock_gettime(c, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
struct Cost {
  double cpu_ms = 0, wall_ms = 0;
};
// The best of three rounds: other load on a shared machine only ever adds time.
Cost measure(int frames, const std::function<void(int)>& work) {
  Cost best{1e30, 1e30};
  for (int round = 0; round < 3; ++round) {
    const double c0 = now_s(CLOCK_PROCESS_CPUTIME_ID), w0 = now_s(CLOCK_MONOTONIC);
    for (int i = 0; i < frames; ++i) work(i);
    best.cpu_ms = std::min(best.cpu_ms, 1e3 * (now_s(CLOCK_PROCESS_CPUTIME_ID) - c0) / frames);
    best.wall_ms = std::min(best.wall_ms, 1e3 * (now_s(CLOCK_MONOTONIC) - w0) / frames);
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string midi = argc > 1 && *argv[1] ? argv[1] : VDRUM_EXAMPLE_MIDI;
  const int frames = argc > 2 ? std::atoi(argv[2]) : 60;
  int w = 1280, h = 720;
  if (argc > 3 && std::sscanf(argv[3], "%dx%d", &w, &h) != 2) return std::fprintf(stderr, "bad size %s\n", argv[3]), 2;
  // As vdrum-visualizer render does: keep llvmpipe's per-frame buffers in the process.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  const anim::Animation a = anim::Animation::plan(anim::load_drummer(), read_smf(midi).notes);
  render::OffscreenContext ctx;
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  const render::CameraDirector director(a.hits(), scene.kit_centre(), a.duration_s());
  std::printf("%s, %dx%d, %zu triangles, %d frames, LP_NUM_THREADS=%s\n", ctx.renderer_name().c_str(), w, h,
              scene.triangle_count(), frames, std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "(default)");
  anim::Frame frame;
  std::vector<render::DrawItem> items;
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  // Frames spread over the first 20 s (what bench/render_speed.sh renders): every camera shot.
  const double span_s = std::min(20.0, a.duration_s());
  auto t_of = [&](int i) { return span_s * (i + 0.5) / frames; };
  const Cost pose = measure(frames, [&](int i) {
    a.sample(t_of(i), frame);
    scene.pose(frame, items);
  });
  std::printf("  sample + pose                 %6.2f ms cpu\n", pose.cpu_ms);
  {
    size_t fixed = 0, moving = 0, fixed_tri = 0, moving_tri = 0;
    for (const render::DrawItem& it : items) {
      (it.fixed ? fixed : moving)++;
      (it.fixed ? fixed_tri : moving_tri) += it.index_count / 3;
    }
    std::printf("  parts: %zu fixed (%zu triangles), %zu moving (%zu triangles)\n", fixed, fixed_tri, moving, moving_tri);
  }
  struct Setting {
    const char* name;
    int samples;
    bool fxaa;
    int shadow;
    bool yuv = false;
  };
  const int shadow = render::RenderOptions{}.shadow_size;
  const char* only = std::getenv("STAGE_ONLY");  // run only the settings whose name starts so
  for (const Setting s : {Setting{"FXAA, YUV (video)", 0, true, shadow, true}, Setting{"FXAA, RGB (PNG)", 0, true, shadow},
                          Setting{"no anti-aliasing", 1, false, shadow},
                          Setting{"MSAA 4x", 4, false, shadow}, Setting{"FXAA, shadow 1024", 0, true, 1024}}) {
    if (only && std::string(s.name).rfind(only, 0) != 0) continue;
    render::RenderOptions ro;
    ro.samples = s.samples;
    ro.fxaa = s.fxaa;
    ro.shadow_size = s.shadow;
    ro.yuv420 = s.yuv;
    render::Renderer r(scene, ro);
    r.set_offscreen_size(w, h);
    auto draw = [&](int i) {
      a.sample(t_of(i), frame);
      scene.pose(frame, items);
      r.draw_offscreen(items, director.at(t_of(i)));
      glFinish();
    };
    draw(0);  // compiles the shaders' variants, draws the fixed shadow
    const Cost d = measure(frames, draw);
    const Cost rb = measure(frames, [&](int) { s.yuv ? r.read_yuv420(rgb.data()) : r.read_rgb(rgb.data()); });
    std::printf("  %-19s draw %6.2f ms cpu %6.2f ms wall, read back %5.2f ms cpu %5.2f ms wall\n", s.name, d.cpu_ms,
                d.wall_ms, rb.cpu_ms, rb.wall_ms);
  }
  return 0;
}
