// vdrum-visualizer play IN.mid [--audio IN.wav] [--transport]: the drummer in a window, with the
// audio, the picture locked to the audio clock (PlaybackSync fed by a separate thread).
// Mouse: drag to orbit, wheel to zoom. Keys: 1-4 presets, A automatic camera, Esc/Q quit.
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <stdexcept>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "commands.hpp"
#include "render_job.hpp"
#include "vdrum/media/audio_output.hpp"
#include "vdrum/media/playback_sync.hpp"
#include "vdrum/render/gl_context.hpp"
#include "vdrum/render/renderer.hpp"

namespace vdrum::app {
namespace {

struct ViewState {
  render::Orbit orbit;
  bool user_camera = false;           // the mouse took over
  int preset = -1;                    // -1: automatic
  bool dragging = false;
  double last_x = 0, last_y = 0;
  render::Camera current;             // what was drawn last (the orbit starts from it)
};

ViewState& state(GLFWwindow* w) { return *static_cast<ViewState*>(glfwGetWindowUserPointer(w)); }

void on_button(GLFWwindow* w, int button, int action, int) {
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  ViewState& s = state(w);
  s.dragging = action == GLFW_PRESS;
  glfwGetCursorPos(w, &s.last_x, &s.last_y);
  if (s.dragging && !s.user_camera) {
    s.orbit = render::Orbit::from(s.current);
    s.user_camera = true;
  }
}

void on_cursor(GLFWwindow* w, double x, double y) {
  ViewState& s = state(w);
  if (!s.dragging) return;
  s.orbit.drag(static_cast<float>(x - s.last_x), static_cast<float>(y - s.last_y));
  s.last_x = x;
  s.last_y = y;
}

void on_scroll(GLFWwindow* w, double, double dy) {
  ViewState& s = state(w);
  if (!s.user_camera) {
    s.orbit = render::Orbit::from(s.current);
    s.user_camera = true;
  }
  s.orbit.zoom(static_cast<float>(dy));
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS) return;
  ViewState& s = state(w);
  if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) glfwSetWindowShouldClose(w, GLFW_TRUE);
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_4) {
    s.preset = key - GLFW_KEY_1;
    s.user_camera = false;
  }
  if (key == GLFW_KEY_A) {
    s.preset = -1;
    s.user_camera = false;
  }
}

}  // namespace

void register_play(CLI::App& app) {
  struct Args {
    std::string input, audio, log_frames;
    bool transport = false, quiet = false;
    double max_seconds = 0.0;
    double max_fps = 0.0;
    PictureOptions picture;
    DrummerOptions drummer;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("play", "Play a MIDI drum track on the drummer in a window, with its audio");
  cmd->add_option("input", a->input, "Standard MIDI File")->required()->check(CLI::ExistingFile);
  cmd->add_option("--audio", a->audio, "Audio to play along (JACK, else the default output)")->check(CLI::ExistingFile);
  cmd->add_flag("--transport", a->transport, "Follow JACK transport (start, stop, relocate) instead of playing from the start");
  cmd->add_option("--seconds", a->max_seconds, "Close the window after this many seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--max-fps", a->max_fps, "Draw at most this many frames a second (where there is no vsync, e.g. Xvfb)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--log-frames", a->log_frames,
                  "Write one JSON line per frame drawn: the clock, the audio position, rolling, the drummer's time");
  cmd->add_flag("-q,--quiet", a->quiet, "No messages");
  a->picture.add_to(*cmd);
  a->drummer.add_to(*cmd);
  cmd->callback([a] {
    a->picture.resolve();
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(nullptr, std::fclose);
    if (!a->log_frames.empty()) {
      log.reset(std::fopen(a->log_frames.c_str(), "w"));
      if (!log) throw std::runtime_error(a->log_frames + ": cannot write the frame log");
    }
    const anim::Animation anim = plan_song(a->input, a->drummer, a->quiet);
    media::OutputChoice out = media::open_audio_output(a->audio, a->transport);
    if (!out.warning.empty()) std::fprintf(stderr, "vdrum-visualizer: warning: %s\n", out.warning.c_str());
    // A window is anti-aliased by MSAA (its default framebuffer), not by the offscreen FXAA pass.
    render::WindowContext win(a->picture.width, a->picture.height, "vdrum: " + a->input,
                              a->picture.samples == 0 ? 4 : a->picture.samples);
    const render::DrummerScene scene(anim.kit(), anim.poses().skeleton);
    render::Renderer renderer(scene);
    const render::CameraDirector director = make_director(anim, a->picture.camera);
    const glm::vec3 centre = scene.kit_centre();

    ViewState view;
    view.current = director.at(0.0);
    glfwSetWindowUserPointer(win.window(), &view);
    glfwSetMouseButtonCallback(win.window(), on_button);
    glfwSetCursorPosCallback(win.window(), on_cursor);
    glfwSetScrollCallback(win.window(), on_scroll);
    glfwSetKeyCallback(win.window(), on_key);

    media::PlaybackSync sync;
    out.output->start();
    const media::SyncThread feeder(sync, *out.output);
    if (!a->quiet) std::fprintf(stderr, "vdrum-visualizer: playing %s (audio: %s)\n", a->input.c_str(), out.output->name().c_str());
    const double end_s = a->audio.empty() ? anim.duration_s() + 1.0 : media::probe_audio(a->audio).duration_s();
    const double started = media::monotonic_s();
    anim::Frame frame;
    std::vector<render::DrawItem> items;
    long frames = 0;
    while (!win.should_close()) {
      const double now = media::monotonic_s();
      const double t = sync.anim_time(now);
      const double audio_s = log ? out.output->position_s() : 0.0;  // for the log: all read at `now`
      const bool rolling = log && out.output->rolling();
      if (a->max_seconds > 0 && now - started >= a->max_seconds) break;
      if (!a->transport && t > end_s) break;
      anim.sample(t, frame);
      scene.pose(frame, items);
      if (view.user_camera) view.current = view.orbit.camera();
      else if (view.preset >= 0) view.current = render::preset_camera(static_cast<render::CameraPreset>(view.preset), centre);
      else view.current = director.at(t);
      int w = 0, h = 0;
      win.framebuffer_size(w, h);
      if (w > 0 && h > 0) renderer.draw_to_window(items, view.current, w, h);
      win.swap_and_poll();
      ++frames;
      if (a->max_fps > 0) {  // sleep off the rest of the frame's share
        const double next = now + 1.0 / a->max_fps - media::monotonic_s();
        if (next > 0) std::this_thread::sleep_for(std::chrono::duration<double>(next));
      }
      if (log)  // clock_s on the steady clock (CLOCK_MONOTONIC), like the live command's log
        std::fprintf(log.get(), "{\"type\":\"frame\",\"clock_s\":%.6f,\"audio_s\":%.6f,\"rolling\":%s,\"anim_s\":%.6f}\n",
                     now, audio_s, rolling ? "true" : "false", t);
    }
    const double el = media::monotonic_s() - started;
    if (!a->quiet) std::fprintf(stderr, "vdrum-visualizer: %ld frames in %.1f s (%.1f fps)\n", frames, el, frames / std::max(el, 1e-6));
  });
}

}  // namespace vdrum::app
