// The play path's audio on a real JACK server (jackd -d dummy, the `jackd` CTest fixture): the
// clip reaches the output ports, the reported position follows the server's clock, and with
// --transport the position follows JACK transport (locate, start, stop).
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <jack/jack.h>
#include <jack/transport.h>

#include "vdrum/media/audio_output.hpp"
#include "vdrum/media/playback_sync.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::string make_wav(double seconds) {
  const std::string path = (fs::temp_directory_path() / ("vdrum-jack-test-" + std::to_string(getpid()) + ".wav")).string();
  const std::string cmd = "ffmpeg -loglevel error -y -f lavfi -i sine=frequency=440:duration=" + std::to_string(seconds) +
                          " -ac 2 -ar 44100 '" + path + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  return path;
}

// A client of our own: listens to the visualizer's left output and controls the transport.
struct Listener {
  jack_client_t* client = nullptr;
  jack_port_t* in = nullptr;
  std::atomic<float> peak{0.0f};
  Listener() {
    client = jack_client_open("vdrum-test-listener", JackNoStartServer, nullptr);
    REQUIRE(client);
    in = jack_port_register(client, "in", JACK_DEFAULT_AUDIO_TYPE, JackPortIsInput, 0);
    jack_set_process_callback(client, [](jack_nframes_t n, void* arg) {
      auto* self = static_cast<Listener*>(arg);
      const auto* buf = static_cast<const float*>(jack_port_get_buffer(self->in, n));
      float p = self->peak.load();
      for (jack_nframes_t i = 0; i < n; ++i) p = std::max(p, std::abs(buf[i]));
      self->peak.store(p);
      return 0;
    }, this);
    REQUIRE(jack_activate(client) == 0);
  }
  ~Listener() {
    jack_deactivate(client);
    jack_client_close(client);
  }
};

}  // namespace

TEST_CASE("JACK: the clip plays and the position follows the server's clock", "[jack][play]") {
  const std::string wav = make_wav(5.0);
  Listener listener;
  std::string why;
  auto out = vdrum::media::open_jack_output(wav, false, why);
  REQUIRE(out);
  CHECK(out->name() == "JACK");
  // By the names the server gave: another test may run a client of the same name at the same time
  // (the server then renames ours), and connecting to its silent port found no sine.
  const std::vector<std::string> ports = out->port_names();
  REQUIRE(ports.size() == 2);
  CHECK(ports[0].find(":out_l") != std::string::npos);
  REQUIRE(jack_connect(listener.client, ports[0].c_str(), jack_port_name(listener.in)) == 0);
  CHECK_FALSE(out->rolling());
  vdrum::media::PlaybackSync sync;
  const double t0 = vdrum::media::monotonic_s();
  out->start();
  {
    vdrum::media::SyncThread feeder(sync, *out);
    std::this_thread::sleep_for(1500ms);
    const double now = vdrum::media::monotonic_s();
    const double elapsed_s = now - t0;
    CHECK(out->rolling());
    // The position is what our client has played since start(), less the output latency, in
    // seconds of the server's rate: never ahead of the wall clock, and behind it only by cycles
    // the unprivileged dummy server runs late on a loaded machine. (The exact sync arithmetic is
    // tested on a simulated clock.)
    CHECK(out->position_s() <= elapsed_s + 0.01);
    CHECK(out->position_s() > 0.5 * elapsed_s);
    // However erratic the clock, the sync never lets the picture stray beyond its snap threshold.
    CHECK(std::abs(sync.anim_time(now) - out->position_s()) < vdrum::media::PlaybackSync::Params{}.jump_threshold_s + 0.02);
  }
  CHECK(listener.peak.load() > 0.05f);  // the sine (ffmpeg makes it at 1/8 full scale) came out of the port
  std::remove(wav.c_str());
}

namespace {
// The dummy server applies a transport request at its next cycle, which on a loaded machine may
// come late, and a start waits for every slow-sync client: poll, with a bound.
template <typename Pred>
bool within_s(double timeout_s, Pred pred) {
  const double until = vdrum::media::monotonic_s() + timeout_s;
  while (!pred()) {
    if (vdrum::media::monotonic_s() > until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}
}  // namespace

TEST_CASE("JACK --transport: the position follows locate, start and stop", "[jack][play]") {
  Listener control;
  std::string why;
  auto out = vdrum::media::open_jack_output("", true, why);
  REQUIRE(out);
  out->start();
  jack_transport_stop(control.client);
  jack_transport_locate(control.client, 48000 * 10);
  CHECK(within_s(2.0, [&] { return !out->rolling() && std::abs(out->position_s() - 10.0) <= 0.01; }));
  std::this_thread::sleep_for(200ms);  // stopped, it stays where it was put
  CHECK_FALSE(out->rolling());
  CHECK(out->position_s() == Approx(10.0).margin(0.01));
  jack_transport_start(control.client);
  REQUIRE(within_s(3.0, [&] { return out->rolling(); }));
  // Rolling, it advances with the clock from where it started.
  const double p0 = out->position_s(), t0 = vdrum::media::monotonic_s();
  CHECK(p0 == Approx(10.0).margin(0.1));
  std::this_thread::sleep_for(700ms);
  CHECK(out->rolling());
  CHECK(out->position_s() - p0 == Approx(vdrum::media::monotonic_s() - t0).margin(0.1));
  jack_transport_locate(control.client, 48000 * 30);  // relocate while rolling
  CHECK(within_s(2.0, [&] { return out->position_s() >= 30.0; }));
  std::this_thread::sleep_for(200ms);
  CHECK(out->position_s() == Approx(30.2).margin(0.15));
  jack_transport_stop(control.client);
  CHECK(within_s(2.0, [&] { return !out->rolling(); }));
}

namespace {
struct LoggedFrame {
  double clock_s, audio_s, anim_s;  // audio_s: the transport position the player read
  bool rolling;
};
std::vector<LoggedFrame> read_frame_log(const std::string& path) {
  std::vector<LoggedFrame> v;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    LoggedFrame fr{};
    char rolling[8] = {};
    if (std::sscanf(line.c_str(), R"({"type":"frame","clock_s":%lf,"audio_s":%lf,"rolling":%5[a-z],"anim_s":%lf})", &fr.clock_s,
                    &fr.audio_s, rolling, &fr.anim_s) == 4) {
      fr.rolling = std::string(rolling) == "true";
      v.push_back(fr);
    }
  }
  return v;
}
}  // namespace

TEST_CASE("play --transport: the drummer's time follows JACK transport (locate, start, relocate, stop)", "[jack][play][window]") {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
    WARN("xvfb-run not installed: play --transport is not tested");
    return;
  }
  const std::string log = (fs::temp_directory_path() / ("vdrum-transport-" + std::to_string(getpid()) + ".jsonl")).string();
  std::remove(log.c_str());
  Listener control;  // our client moves the transport, as a DAW would
  jack_transport_stop(control.client);
  jack_transport_locate(control.client, 48000 * 10);
  // The player under Xvfb, on the fixture's server (JACK_DEFAULT_SERVER is inherited).
  const std::string cmd = std::string("xvfb-run -a -s '-screen 0 640x480x24' '") + VDRUM_VISUALIZER + "' play '" +
                          VDRUM_EXAMPLE_MIDI + "' --transport --seconds 12 --size 160x120 --max-fps 25 -q --log-frames '" + log + "'";
  std::atomic<int> status{-1};
  std::thread player([&] { status = std::system(cmd.c_str()); });
  // Wait until it draws.
  const double give_up = vdrum::media::monotonic_s() + 20.0;
  while (read_frame_log(log).size() < 3 && vdrum::media::monotonic_s() < give_up) std::this_thread::sleep_for(50ms);
  const bool drawing = read_frame_log(log).size() >= 3;
  auto now = [] { return vdrum::media::monotonic_s(); };
  double t_start = 0, t_relocate = 0, t_stop = 0, t_end = 0;
  const double t_stopped = now();
  if (drawing) {
    std::this_thread::sleep_for(800ms);
    t_start = now();
    jack_transport_start(control.client);
    std::this_thread::sleep_for(1500ms);
    t_relocate = now();
    jack_transport_locate(control.client, 48000 * 30);  // relocate while rolling
    std::this_thread::sleep_for(1500ms);
    t_stop = now();
    jack_transport_stop(control.client);
    std::this_thread::sleep_for(1000ms);
    t_end = now();
  }
  player.join();
  REQUIRE(drawing);
  CHECK(status == 0);
  const std::vector<LoggedFrame> frames = read_frame_log(log);
  std::remove(log.c_str());
  // The frames of each phase, leaving the sync 0.3 s to settle after each change.
  auto phase = [&](double from, double to) {
    std::vector<LoggedFrame> v;
    for (const LoggedFrame& f : frames)
      if (f.clock_s >= from + 0.3 && f.clock_s < to) v.push_back(f);
    return v;
  };
  const auto stopped = phase(t_stopped, t_start), rolling = phase(t_start, t_relocate),
             relocated = phase(t_relocate, t_stop), stopped_again = phase(t_stop, t_end);
  REQUIRE(stopped.size() >= 2);
  REQUIRE(rolling.size() >= 2);
  REQUIRE(relocated.size() >= 2);
  REQUIRE(stopped_again.size() >= 2);
  // The drummer's time is the transport's (within what the sync lets stray before it snaps),
  // and the transport did what our client told it. Against the transport, not the wall clock:
  // the unprivileged dummy server runs late on a loaded machine.
  const double stray_s = vdrum::media::PlaybackSync::Params{}.jump_threshold_s + 0.02;
  for (const auto* ph : {&stopped, &rolling, &relocated, &stopped_again})
    for (const LoggedFrame& f : *ph) CHECK(std::abs(f.anim_s - f.audio_s) < stray_s);
  for (const LoggedFrame& f : stopped) {  // parked at the located 10 s
    CHECK_FALSE(f.rolling);
    CHECK(f.anim_s == Approx(10.0).margin(0.02));
  }
  for (const LoggedFrame& f : rolling) {  // playing on from 10 s, never ahead of the wall clock
    CHECK(f.rolling);
    CHECK(f.audio_s >= 10.0);
    CHECK(f.audio_s <= 10.0 + (f.clock_s - t_start) + 0.05);
  }
  CHECK(rolling.back().audio_s - rolling.front().audio_s > 0.5 * (rolling.back().clock_s - rolling.front().clock_s));
  for (const LoggedFrame& f : relocated) {  // jumped to 30 s and playing on
    CHECK(f.rolling);
    CHECK(f.audio_s >= 30.0);
    CHECK(f.audio_s <= 30.0 + (f.clock_s - t_relocate) + 0.05);
  }
  CHECK(relocated.back().audio_s - relocated.front().audio_s >
        0.5 * (relocated.back().clock_s - relocated.front().clock_s));
  const double held = stopped_again.front().anim_s;  // stopped: the picture holds still, past 30 s
  CHECK(held > 30.2);
  for (const LoggedFrame& f : stopped_again) {
    CHECK_FALSE(f.rolling);
    CHECK(f.anim_s == Approx(held).margin(0.02));
  }
}

TEST_CASE("no JACK server: open_jack_output says so and returns nothing", "[jack]") {
  setenv("JACK_DEFAULT_SERVER", "vdrum-no-such-server", 1);
  std::string why;
  auto out = vdrum::media::open_jack_output("", false, why);
  CHECK_FALSE(out);
  CHECK(why == "no JACK server running");
  const char* srv = std::getenv("VDRUM_TEST_JACK_SERVER_NAME");
  setenv("JACK_DEFAULT_SERVER", srv ? srv : "vdrum-ctest", 1);
}
