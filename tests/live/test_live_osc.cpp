// vdrum-visualizer live over OSC, the running program: /note, /midi (sent by oscsend, liblo-tools),
// timetagged bundles (liblo), malformed packets; what the event log says; it stays up and serves.
// And a flood: 10,000 notes a second for ten seconds, every note accounted for, memory bounded.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>

#include <sys/wait.h>

#include "live_app.hpp"
#include "osc_packets.hpp"
#include "vdrum/osc_notes.hpp"

namespace {

std::string log_path(const std::string& name) { return std::string(VDRUM_TEST_OUT_DIR) + "/" + name + ".jsonl"; }

bool oscsend(int port, const std::string& args) {
  const std::string cmd = std::string(OSCSEND) + " 127.0.0.1 " + std::to_string(port) + " " + args;
  return std::system(cmd.c_str()) == 0;
}

}  // namespace

TEST_CASE("OSC: /note, /midi and timetagged bundles are played, malformed packets counted, and it keeps serving",
          "[live][osc]") {
  const std::string log = log_path("live_osc");
  live_app::Running app = live_app::start(log, {"--no-jack", "--osc-port", "0", "--lookahead", "40"});
  REQUIRE(app.osc_port > 0);
  const live_app::UdpSender udp(app.osc_port);

  // /note ,iii from oscsend: channel 10, snare.
  const double t_note = live_app::steady_s();
  REQUIRE(oscsend(app.osc_port, "/note iii 10 38 100"));
  const auto snare = live_app::wait_for_note(log, [](auto& j) { return j["note"] == 38; }, 5.0);
  REQUIRE(snare.is_object());
  CHECK(snare["source"] == "osc");
  CHECK(snare["channel"] == 10);
  CHECK(snare["velocity"] == 100);
  CHECK(snare["event"] == "SNARE");
  CHECK(snare["limb"] == "left_arm");
  CHECK(snare["contact_s"].get<double>() - snare["arrival_s"].get<double>() == Approx(0.040).margin(1e-6));
  CHECK(snare["arrival_s"].get<double>() - t_note > 0.0);
  CHECK(snare["arrival_s"].get<double>() - t_note < 0.5);  // oscsend's own start-up included

  // /midi ,m from oscsend: port 0, note-on channel 10 (0x99), kick (36), velocity 0x64.
  REQUIRE(oscsend(app.osc_port, "/midi m 00992464"));
  const auto kick = live_app::wait_for_note(log, [](auto& j) { return j["note"] == 36; }, 5.0);
  REQUIRE(kick.is_object());
  CHECK(kick["event"] == "BASS");
  CHECK(kick["limb"] == "right_leg");
  CHECK(kick["velocity"] == 100);

  // A note-off is received and logged, not played.
  REQUIRE(oscsend(app.osc_port, "/note iii 10 42 0"));
  const auto off = live_app::wait_for_note(log, [](auto& j) { return j["note"] == 42; }, 5.0);
  REQUIRE(off.is_object());
  CHECK(off["reason"] == "note_off");
  CHECK(off["limb"].is_null());

  // A bundle timetagged 300 ms ahead: played at its timetag + the lookahead, not at arrival.
  const uint64_t tt = vdrum::osc::timetag_add_s(vdrum::osc::timetag_now(), 0.3);
  REQUIRE(udp.send(osc_packets::bundle(tt, {{10, 49, 110}, {10, 46, 90}})));
  const auto crash = live_app::wait_for_note(log, [](auto& j) { return j["note"] == 49; }, 5.0);
  const auto open_hh = live_app::wait_for_note(log, [](auto& j) { return j["note"] == 46; }, 5.0);
  REQUIRE(crash.is_object());
  REQUIRE(open_hh.is_object());
  for (const auto& j : {crash, open_hh}) {
    CHECK(j["contact_s"].get<double>() == Approx(j["timetag_s"].get<double>() + 0.040).margin(1e-6));
    const double ahead = j["contact_s"].get<double>() - j["arrival_s"].get<double>();
    CHECK(ahead > 0.30);
    CHECK(ahead < 0.345);
  }
  CHECK(crash["limb"] != open_hh["limb"]);  // two hand events at once: one hand each

  // Malformed and wrong packets: counted, ignored.
  const std::vector<uint8_t> garbage{0xde, 0xad, 0xbe, 0xef, 0x00, 0x01};
  std::vector<uint8_t> truncated = osc_packets::note(10, 38, 90);
  truncated.resize(truncated.size() - 3);
  std::vector<uint8_t> bad_bundle = osc_packets::bundle(vdrum::osc::kTimetagImmediately, {{10, 38, 90}});
  bad_bundle[19] = 0x7f;  // the element size points past the end
  for (int i = 0; i < 50; ++i) REQUIRE(udp.send(garbage));
  REQUIRE(udp.send(truncated));
  REQUIRE(udp.send(bad_bundle));
  REQUIRE(udp.send({}));
  REQUIRE(oscsend(app.osc_port, "/note ii 10 38"));        // wrong types
  REQUIRE(oscsend(app.osc_port, "/note iii 10 200 100"));  // out of range
  REQUIRE(oscsend(app.osc_port, "/tempo f 120.0"));        // unknown path
  REQUIRE(oscsend(app.osc_port, "/midi m 0099b064"));      // note-on with a data byte >= 128: out of range or not a note
  REQUIRE(oscsend(app.osc_port, "/midi m 00b90740"));      // a controller: not a note

  // Still serving: a note after all that is played.
  REQUIRE(oscsend(app.osc_port, "/note iii 10 45 77"));
  const auto tom = live_app::wait_for_note(log, [](auto& j) { return j["note"] == 45; }, 5.0);
  REQUIRE(tom.is_object());
  CHECK(tom["limb"].is_string());
  CHECK(app.proc->running());

  CHECK(app.proc->stop() == 0);  // SIGTERM: a clean exit, with the summary
  const auto lines = live_app::read_log(log);
  const auto summary = live_app::summary_of(lines);
  REQUIRE(summary.is_object());
  CHECK(summary["received"]["osc"] == 6);
  CHECK(summary["logged_notes"] == 6);
  CHECK(summary["played"] == 5);
  CHECK(summary["not_played"]["note_off"] == 1);
  CHECK(summary["rejected_packets"]["malformed"].get<int>() >= 53);
  CHECK(summary["rejected_packets"]["wrong_types"] == 1);
  CHECK(summary["rejected_packets"]["unknown_path"] == 1);
  CHECK(summary["rejected_packets"]["out_of_range"].get<int>() + summary["rejected_packets"]["not_a_note"].get<int>() == 3);
  CHECK(summary["dropped"]["kernel"] == 0);
  int note_lines = 0;
  for (const auto& j : lines) note_lines += j.is_object() && j.value("type", "") == "note";
  CHECK(note_lines == 6);
}

TEST_CASE("OSC flood: 10,000 notes a second for ten seconds, every note accounted for, memory bounded",
          "[live][osc][flood]") {
  const std::string log = log_path("live_flood");
  live_app::Running app = live_app::start(log, {"--no-jack", "--osc-port", "0"});
  REQUIRE(app.osc_port > 0);
  REQUIRE(app.pid > 0);
  const live_app::UdpSender udp(app.osc_port);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> note(35, 81), vel(1, 127);
  constexpr int kRate = 10000, kSeconds = 10, kPerBurst = 20;
  long sent = 0, rss_after_1s = 0, rss_max = 0;
  const double start = live_app::steady_s();
  for (int burst = 0; burst < kRate * kSeconds / kPerBurst; ++burst) {
    const double due = start + double(burst * kPerBurst) / kRate;
    while (live_app::steady_s() < due) std::this_thread::sleep_for(std::chrono::microseconds(200));
    for (int k = 0; k < kPerBurst; ++k) sent += udp.send(osc_packets::note(10, note(rng), vel(rng)));
    if (burst % 250 == 0) {  // every half second
      const long rss = live_app::rss_kb(app.pid);
      rss_max = std::max(rss_max, rss);
      if (live_app::steady_s() - start >= 1.0 && rss_after_1s == 0) rss_after_1s = rss;
    }
  }
  const double elapsed = live_app::steady_s() - start;
  // Still serving after the flood.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  REQUIRE(udp.send(osc_packets::note(10, 38, 33)));
  ++sent;
  const auto last = live_app::wait_for_note(log, [](auto& j) { return j["note"] == 38 && j["velocity"] == 33; }, 10.0);
  CHECK(last.is_object());
  REQUIRE(app.proc->running());
  CHECK(app.proc->stop() == 0);

  const auto lines = live_app::read_log(log);
  const auto s = live_app::summary_of(lines);
  REQUIRE(s.is_object());
  long note_lines = 0, played_lines = 0;
  for (const auto& j : lines)
    if (j.is_object() && j.value("type", "") == "note") {
      ++note_lines;
      played_lines += j["limb"].is_string();
    }
  const long received = s["received"]["osc"], kernel = s["dropped"]["kernel"], queue_full = s["dropped"]["queue_full"];
  long not_played = 0;
  for (const auto& [k, v] : s["not_played"].items()) not_played += v.get<long>();
  std::fprintf(stderr,
               "flood: sent %ld notes in %.2f s; received %ld, kernel drops %ld, queue-full drops %ld; logged %ld "
               "(played %ld, not played %ld); RSS after 1 s %ld kB, max %ld kB\n",
               sent, elapsed, received, kernel, queue_full, note_lines, played_lines, not_played, rss_after_1s, rss_max);
  CHECK(elapsed < kSeconds * 1.1);
  // Every note sent is received or counted as dropped by the kernel; every note received is logged
  // or counted as dropped from the full queue; every note logged is played or has its reason.
  CHECK(received + kernel == sent);
  CHECK(note_lines + queue_full == received);
  CHECK(s["logged_notes"].get<long>() == note_lines);
  CHECK(s["played"].get<long>() == played_lines);
  CHECK(played_lines + not_played == note_lines);
  CHECK(played_lines > 1000);  // as much as two hands and two feet can play
  // Memory: bounded, not growing with the notes received.
  CHECK(rss_max < rss_after_1s + 16 * 1024);
  CHECK(rss_max < 256 * 1024);
}

#ifdef XVFB_RUN
TEST_CASE("with a window (GLFW under Xvfb): draws frames while notes are played", "[live][osc][window]") {
  const std::string log = log_path("live_window");
  const int port = 40000 + int(getpid() % 20000);
  Subprocess app({XVFB_RUN, "-a", "-s", "-screen 0 1280x720x24", VDRUM_VISUALIZER, "live", "--no-jack", "--osc-port",
                  std::to_string(port), "--seconds", "4", "--size", "640x360", "--log-events", log});
  REQUIRE(app.read_line(20.0).rfind("ready", 0) == 0);
  const live_app::UdpSender udp(port);
  for (int i = 0; i < 10; ++i) {
    REQUIRE(udp.send(osc_packets::note(10, i % 2 ? 38 : 42, 100)));
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
  }
  app.read_line(20.0);  // end of its output: it stopped after --seconds
  const auto lines = live_app::read_log(log);
  const auto s = live_app::summary_of(lines);
  REQUIRE(s.is_object());
  CHECK(s["played"] == 10);
  // llvmpipe draws this scene at 640x360 far faster on an idle machine; shared CI cores may not.
  CHECK(s["frames_drawn"].get<long>() >= 4);
  std::fprintf(stderr, "window: %ld frames drawn in 4 s\n", s["frames_drawn"].get<long>());
}
#endif

TEST_CASE("bad options and unusable outputs: a one-line error and a non-zero exit, and without JACK a warning and OSC only",
          "[live][cli]") {
  const std::string err = std::string(VDRUM_TEST_OUT_DIR) + "/live_cli_err.txt";
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string(VDRUM_VISUALIZER) + " live --headless " + args + " >/dev/null 2>" + err;
    const int rc = std::system(cmd.c_str());
    std::ifstream f(err);
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return std::make_pair(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text);
  };
  for (const std::string bad : {"--lookahead -3", "--osc-port 70000", "--no-jack --osc-listen 1.2.3.4 --osc-port 0",
                                "--no-jack --osc-port 0 --log-events /nonexistent-dir/x.jsonl", "--frobnicate"}) {
    const auto [rc, text] = run(bad);
    INFO(bad << ": " << text);
    CHECK(rc != 0);
    CHECK(text.rfind("vdrum-visualizer: error: ", 0) == 0);
    CHECK(std::count(text.begin(), text.end(), '\n') == 1);
  }
  setenv("JACK_DEFAULT_SERVER", "vdrum-no-such-server", 1);  // (this test case runs in a process of its own)
  setenv("JACK_NO_START_SERVER", "1", 1);
  const auto [rc, text] = run("--osc-port 0 --seconds 0.5 -q");
  CHECK(rc == 0);
  CHECK(text.find("vdrum-visualizer: warning: no JACK") != std::string::npos);
}
