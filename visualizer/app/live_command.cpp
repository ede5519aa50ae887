// vdrum-visualizer live: the drummer plays what comes in now, from JACK MIDI (port midi_in) and OSC
// (/note ,iii, /midi ,m, timetagged bundles; see README "Live input: JACK MIDI and OSC").
// Planning runs on the session's thread; the render loop (or nothing, --headless) only samples.
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include <unistd.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "commands.hpp"
#include "vdrum/live/live_session.hpp"
#include "vdrum/osc_receiver.hpp"
#include "vdrum/render/camera.hpp"
#include "vdrum/render/gl_context.hpp"
#include "vdrum/render/renderer.hpp"

namespace vdrum::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

void key_quits(GLFWwindow* w, int key, int, int action, int) {
  if (action == GLFW_PRESS && (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q)) glfwSetWindowShouldClose(w, GLFW_TRUE);
}

}  // namespace

void register_live(CLI::App& app) {
  struct Args {
    double lookahead_ms = 40.0, seconds = 0.0;
    live::SessionOptions session;
    bool headless = false, no_jack = false, quiet = false;
    std::string size = "1280x720", camera = "front";
    DrummerOptions drummer;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("live", "Play live input (JACK MIDI, OSC) on the drummer");
  cmd->add_option("--lookahead", a->lookahead_ms,
                  "Milliseconds the picture runs behind the input, so strokes wind up before they hit "
                  "(reported as the JACK input's latency); 0: reactive strokes")
      ->default_val(a->lookahead_ms)->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--osc-port", a->session.osc_port, "UDP port of the OSC server (0: any free port)")
      ->default_val(a->session.osc_port)->check(CLI::Range(0, 65535));
  cmd->add_option("--osc-listen", a->session.osc_listen, "Address the OSC server binds (0.0.0.0: every interface)")
      ->default_val(a->session.osc_listen);
  cmd->add_option("--osc-multicast", a->session.osc_multicast, "Multicast group to join, e.g. 239.255.0.1");
  cmd->add_flag("--no-jack", a->no_jack, "Do not connect to JACK (OSC only)");
  cmd->add_option("--jack-name", a->session.jack_client, "JACK client name")->default_val(a->session.jack_client);
  cmd->add_flag("--any-channel", a->session.planner.any_channel, "Treat notes on every MIDI channel as drums (default: channel 10)");
  cmd->add_flag("--headless", a->headless, "No window (servers, tests)");
  cmd->add_option("--log-events", a->session.log_path, "Write one JSON line per note received, and a summary on exit");
  cmd->add_option("--seconds", a->seconds, "Stop after this many seconds (default: on SIGINT/SIGTERM)")->check(CLI::PositiveNumber);
  cmd->add_option("--size", a->size, "Window size WxH")->default_val(a->size);
  cmd->add_option("--camera", a->camera, "front, drummer, overhead or side")->default_val(a->camera);
  cmd->add_flag("-q,--quiet", a->quiet, "No messages but errors");
  a->drummer.add_to(*cmd);
  cmd->callback([a] {
    const auto preset = render::parse_preset(a->camera);
    if (!preset) throw std::runtime_error("--camera " + a->camera + ": expected front, drummer, overhead or side");
    int width = 0, height = 0;
    if (std::sscanf(a->size.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16 || width > 8192 || height > 8192)
      throw std::runtime_error("--size " + a->size + ": expected WxH, e.g. 1280x720");
    a->session.planner.lookahead_s = a->lookahead_ms / 1000.0;
    a->session.use_jack = !a->no_jack;
    const anim::Drummer drummer = anim::load_drummer(a->drummer.kit_path, a->drummer.poses_path);
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);

    // A window first (when asked for), so that no OpenGL fails after the inputs are open.
    std::unique_ptr<render::WindowContext> win;
    if (!a->headless) win = std::make_unique<render::WindowContext>(width, height, "vdrum live");
    live::LiveSession session(drummer, a->session);
    if (!session.warning().empty()) std::fprintf(stderr, "vdrum-visualizer: warning: %s\n", session.warning().c_str());
    // One line on stdout when ready, for scripts: where to send notes.
    std::printf("ready pid=%d osc_port=%d jack_port=%s lookahead_ms=%g\n", int(getpid()), session.osc_port(),
                session.has_jack() ? session.jack_port().c_str() : "none", a->lookahead_ms);
    std::fflush(stdout);
    const double started = osc::steady_now_s();
    auto done = [&] { return g_stop || (a->seconds > 0 && osc::steady_now_s() - started >= a->seconds); };
    if (!win) {
      while (!done()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } else {
      const render::DrummerScene scene(drummer.kit, drummer.poses.skeleton);
      render::Renderer renderer(scene);
      const render::Camera camera = render::preset_camera(*preset, scene.kit_centre());
      glfwSetKeyCallback(win->window(), key_quits);
      anim::Frame frame;
      std::vector<render::DrawItem> items;
      while (!done() && !win->should_close()) {
        session.picture()->sample(osc::steady_now_s(), frame);
        scene.pose(frame, items);
        int w = 0, h = 0;
        win->framebuffer_size(w, h);
        if (w > 0 && h > 0) renderer.draw_to_window(items, camera, w, h);
        win->swap_and_poll();
        session.count_frame();
      }
    }
    const live::SessionSummary s = session.stop();
    if (!a->quiet) std::fprintf(stderr, "vdrum-visualizer: %s\n", live::LiveSession::summary_json(s).c_str());
  });
}

}  // namespace vdrum::app
