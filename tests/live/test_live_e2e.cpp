// End to end, all real programs on a dummy JACK server (the jackd fixture): a drum pattern written
// here and rendered by fluidsynth (FluidR3) is played by jack_file_player into percussion-detect.lv2
// hosted in jalv; its MIDI output drives `vdrum-visualizer live --headless`. The event log must show
// the pattern's kicks, snares and hi-hats, arriving from JACK within a bounded delay.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <map>
#include <tuple>

#include "live_app.hpp"
#include "vdrum/jack_midi.hpp"
#include "vdrum/smf.hpp"

namespace {

const std::string kUri = "https://github.com/vdrum/vdrum/lv2/percussion-detect";

// A child whose stdin is a pipe we hold: jalv's console runs until its stdin closes.
struct PipedChild {
  pid_t pid = -1;
  int stdin_fd = -1;
  explicit PipedChild(const std::vector<std::string>& argv) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(fds[0], 0);
      close(fds[0]);
      close(fds[1]);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);  // jalv prints every control; not needed
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
    close(fds[0]);
    stdin_fd = fds[1];
  }
  ~PipedChild() { stop(); }
  void stop() {
    if (pid <= 0) return;
    close(stdin_fd);  // jalv: end of commands, it exits
    int st = 0;
    for (int i = 0; i < 100 && waitpid(pid, &st, WNOHANG) == 0; ++i) usleep(20000);
    if (waitpid(pid, &st, WNOHANG) == 0) {
      kill(pid, SIGTERM);
      waitpid(pid, &st, 0);
    }
    pid = -1;
  }
};

std::string run_output(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  return out;
}

bool wait_for_port(const std::string& port, double timeout_s) {
  const double end = live_app::steady_s() + timeout_s;
  while (live_app::steady_s() < end) {
    if (run_output("jack_lsp 2>/dev/null").find(port) != std::string::npos) return true;
    usleep(100000);
  }
  return false;
}

vdrum::NoteEvent drum(double t, uint8_t note, uint8_t vel) {
  vdrum::NoteEvent e;
  e.time_s = t;
  e.note = note;
  e.velocity = vel;
  e.duration_s = 0.1;
  return e;
}

// When the player's file position `frame` sounded, on the steady clock (from its --timing file).
struct PlayerTiming {
  struct Row {
    double pos, begin_s, end_s;
  };
  std::vector<Row> rows;
  explicit PlayerTiming(const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "r");
    Row r;
    while (f && std::fscanf(f, "%lf %lf %lf", &r.pos, &r.begin_s, &r.end_s) == 3) rows.push_back(r);
    if (f) std::fclose(f);
  }
  double at(double frame) const {
    for (size_t i = 0; i + 1 < rows.size(); ++i)
      if (frame < rows[i + 1].pos) {
        const double u = (frame - rows[i].pos) / (rows[i + 1].pos - rows[i].pos);
        return rows[i].begin_s + u * (rows[i].end_s - rows[i].begin_s);
      }
    return rows.empty() ? 0.0 : rows.back().end_s;
  }
};

}  // namespace

TEST_CASE("end to end: fluidsynth audio -> jalv percussion-detect.lv2 -> JACK MIDI -> vdrum-visualizer live",
          "[live][jack][e2e]") {
  const std::string dir = VDRUM_TEST_OUT_DIR;
  // Four bars of 2 s: kick, hi-hat, snare, hi-hat every 250 ms, well apart so each onset is clear.
  std::vector<vdrum::NoteEvent> pattern;
  for (int bar = 0; bar < 4; ++bar)
    for (int beat = 0; beat < 8; ++beat) {
      const double t = 1.0 + bar * 2.0 + beat * 0.25;
      const uint8_t note = beat % 2 ? 42 : beat % 4 == 0 ? 36 : 38;
      pattern.push_back(drum(t, note, 110));
    }
  vdrum::write_smf(dir + "/e2e_pattern.mid", pattern);
  const std::string wav = dir + "/e2e_pattern.wav";
  const std::string render = std::string(FLUIDSYNTH) + " -ni -q -g 0.5 -r 48000 -F " + wav +
                             " /usr/share/sounds/sf2/FluidR3_GM.sf2 " + dir + "/e2e_pattern.mid >/dev/null 2>&1";
  REQUIRE(std::system(render.c_str()) == 0);

  const std::string log = dir + "/live_e2e.jsonl";
  live_app::Running app = live_app::start(log, {"--osc-port", "0", "--jack-name", "vdrum-live-e2e", "--lookahead", "40"});
  REQUIRE(app.jack_port == "vdrum-live-e2e:midi_in");
  // The lookahead is the input's playback latency: 40 ms at the fixture's 48 kHz.
  CHECK(run_output("jack_lsp -l vdrum-live-e2e:midi_in").find("port playback latency = [ 1920 1920 ]") != std::string::npos);

  setenv("LV2_PATH", VDRUM_LV2_DIR, 1);
  PipedChild jalv({JALV, "-n", "vdrum-detect-e2e", "-x", kUri});
  REQUIRE(wait_for_port("vdrum-detect-e2e:midi_out", 20.0));
  REQUIRE(std::system("jack_connect vdrum-detect-e2e:midi_out vdrum-live-e2e:midi_in") == 0);
  // A second listener on the plugin's output: what the visualizer must have received.
  vdrum::jack::JackMidiConfig spy_cfg;
  spy_cfg.client_name = "vdrum-e2e-spy";
  vdrum::jack::JackMidiClient spy(spy_cfg);
  REQUIRE(spy.connect("vdrum-detect-e2e:midi_out", spy.input_port_name()));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double spy_from = live_app::steady_s();  // what the plugin sends from here on, both see

  const std::string timing_path = dir + "/e2e_player_timing.tsv";
  Subprocess player({JACK_FILE_PLAYER, wav, "vdrum-detect-e2e:in_left", "vdrum-detect-e2e:in_right", "--wait-s", "0.5",
                     "--timing", timing_path});
  const std::string played = player.read_line(60.0);
  double start = 0.0;
  unsigned rate = 0;
  size_t frames = 0;
  REQUIRE(std::sscanf(played.c_str(), "started_steady_s=%lf frames=%zu rate=%u", &start, &frames, &rate) == 3);
  player.read_line(10.0);  // its exit (end of output)
  const PlayerTiming timing(timing_path);
  REQUIRE(timing.rows.size() > 100);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const double observed_until = live_app::steady_s();  // the visualizer stops listening after this
  CHECK(app.proc->stop() == 0);
  jalv.stop();
  std::vector<vdrum::jack::TimedMidi> sent;
  spy.drain_input(sent);

  const auto lines = live_app::read_log(log);
  std::vector<nlohmann::json> notes;
  for (const auto& j : lines)
    if (j.is_object() && j.value("type", "") == "note" && j["source"] == "jack" && j["velocity"].get<int>() > 0)
      notes.push_back(j);
  // Each pattern hit matched with the first logged note of its class after it (within 150 ms).
  std::map<int, int> expected, found;
  std::vector<double> delays;
  std::vector<bool> used(notes.size(), false);
  int late = 0;
  for (const auto& p : pattern) {
    ++expected[p.note];
    const double sounds = timing.at(p.time_s * rate);
    for (size_t i = 0; i < notes.size(); ++i) {
      const double d = notes[i]["arrival_s"].get<double>() - sounds;
      if (!used[i] && notes[i]["note"] == p.note && d > -0.01 && d < 0.150) {
        used[i] = true;
        ++found[p.note];
        delays.push_back(d);
        CHECK(notes[i]["limb"].is_string());
        // The lookahead exactly, unless the input was read after its contact time had passed (a loaded machine).
        const double ahead = notes[i]["contact_s"].get<double>() - notes[i]["arrival_s"].get<double>();
        // An xrun resets each client's JACK clock filter on its own, so around one a time may
        // move by a fraction of a period (a loaded machine); without xruns, exact.
        if (notes[i].value("late", false)) CHECK(ahead > 0.040);
        else CHECK(ahead == Approx(0.040).margin(spy.xruns() > 0 ? 0.006 : 1e-6));
        late += notes[i].value("late", false);
        break;
      }
    }
  }
  const long extra = std::count(used.begin(), used.end(), false);
  std::sort(delays.begin(), delays.end());
  const double median = delays.empty() ? -1 : delays[delays.size() / 2], worst = delays.empty() ? -1 : delays.back();
  std::fprintf(stderr, "e2e: %zu jack notes logged (%d late); kick %d/%d snare %d/%d hihat %d/%d; %ld unmatched; delay median %.1f ms, max %.1f ms\n",
               notes.size(), late, found[36], expected[36], found[38], expected[38], found[42], expected[42], extra, median * 1e3,
               worst * 1e3);
  for (int n : {36, 38, 42}) CHECK(found[n] >= expected[n] * 9 / 10);
  // (Extra notes are the recogniser's business, reported but not asserted here: its accuracy has its own tests.)
  REQUIRE_FALSE(delays.empty());
  // The plugin reports about 430 frames (9.0 ms at 48 kHz) of latency; a 256-frame period adds up to 5.3 ms.
  CHECK(median < 0.040);
  CHECK(worst < 0.100);
  CHECK(late <= int(pattern.size()) / 4);  // a loaded machine may read a few late; not most
  // Everything the plugin sent reached the visualizer: same notes, velocities and times.
  std::vector<nlohmann::json> all_jack;
  for (const auto& j : lines)
    if (j.is_object() && j.value("type", "") == "note" && j["source"] == "jack") all_jack.push_back(j);
  // The log is written in the order notes are decided (note-offs at once, strokes when they start).
  using Key = std::tuple<double, int, int, int>;  // time, note, velocity, channel
  std::vector<Key> logged_keys, sent_keys;
  for (const auto& j : all_jack)
    if (j["arrival_s"].get<double>() >= spy_from && j["arrival_s"].get<double>() < observed_until - 0.1) logged_keys.emplace_back(j["arrival_s"].get<double>(), j["note"].get<int>(), j["velocity"].get<int>(), j["channel"].get<int>());
  for (const auto& m : sent)
    if (m.time_s >= spy_from && m.time_s < observed_until - 0.1) sent_keys.emplace_back(m.time_s, m.bytes[1], (m.bytes[0] & 0xF0) == 0x80 ? 0 : m.bytes[2], (m.bytes[0] & 0x0F) + 1);
  std::sort(logged_keys.begin(), logged_keys.end());
  std::sort(sent_keys.begin(), sent_keys.end());
  // Matched one to one, not by sorted position: notes of one frame (a kick with a snare) may
  // sort either way once the two clocks round their times.
  int same = 0;
  std::vector<bool> taken(logged_keys.size(), false), sent_matched(sent_keys.size(), false);
  for (size_t si = 0; si < sent_keys.size(); ++si)
    for (size_t i = 0; i < logged_keys.size(); ++i) {
      const Key& k = sent_keys[si];
      const Key& l = logged_keys[i];
      if (taken[i] || std::get<1>(l) != std::get<1>(k) || std::get<2>(l) != std::get<2>(k) || std::get<3>(l) != std::get<3>(k) ||
          std::abs(std::get<0>(l) - std::get<0>(k)) >= 0.0005)
        continue;
      taken[i] = sent_matched[si] = true;
      ++same;
      break;
    }
  const auto s = live_app::summary_of(lines);
  REQUIRE(s.is_object());
  std::fprintf(stderr, "e2e: the plugin sent %zu MIDI notes while observed, the visualizer logged %zu; xruns seen by the spy %llu, by the visualizer %lld\n",
               sent_keys.size(), logged_keys.size(), static_cast<unsigned long long>(spy.xruns()), s.value("jack_xruns", -1LL));
  // What one side has and the other lacks, to tell a lost cycle from a wrong time.
  auto print_key = [](const char* side, const Key& k) {
    std::fprintf(stderr, "e2e: only %s: t=%.6f note %d velocity %d channel %d\n", side, std::get<0>(k), std::get<1>(k), std::get<2>(k), std::get<3>(k));
  };
  for (size_t i = 0; i < sent_keys.size(); ++i)
    if (!sent_matched[i]) print_key("sent", sent_keys[i]);
  for (size_t i = 0; i < logged_keys.size(); ++i)
    if (!taken[i]) print_key("logged", logged_keys[i]);
  CHECK(logged_keys.size() == sent_keys.size());
  // Every note arrives; with xruns a few may carry another time on either side (see above).
  CHECK(same >= int(sent_keys.size()) - (spy.xruns() > 0 ? int(sent_keys.size()) / 10 : 0));
  // The summary counts them as JACK notes.
  CHECK(s["received"]["jack"].get<long>() >= long(notes.size()));
}
