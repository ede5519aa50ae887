// A tiny JACK audio file player for tests: plays a sound file (mixed to mono) once into a port.
//   jack_file_player FILE TARGET_PORT... [--wait-s S] [--timing OUT.tsv]
// Connects its output to every TARGET_PORT, waits S seconds (default 1), plays, then prints
//   started_steady_s=T frames=N rate=R
// where T is the steady-clock time (std::chrono::steady_clock, seconds) at which frame 0 sounded.
// --timing writes, per JACK cycle, the file position at the cycle's start and the cycle's start and
// end on the steady clock: a dummy JACK server's clock runs a little slower than the wall clock, so
// the time a given frame sounded is read from there, not computed from the start time.
#include <jack/jack.h>
#include <sndfile.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Player {
  jack_client_t* client = nullptr;
  jack_port_t* out = nullptr;
  std::vector<float> audio;
  std::atomic<bool> play{false};
  std::atomic<bool> done{false};
  size_t pos = 0;
  std::atomic<jack_nframes_t> start_frame{0};
  struct Cycle {
    size_t pos;
    jack_time_t begin_usecs, end_usecs;
  };
  std::vector<Cycle> cycles;  // reserved before activation: the callback only writes into it
  std::atomic<size_t> cycle_count{0};
};

int process(jack_nframes_t n, void* arg) {
  auto* p = static_cast<Player*>(arg);
  auto* buf = static_cast<float*>(jack_port_get_buffer(p->out, n));
  std::memset(buf, 0, n * sizeof(float));
  if (!p->play.load() || p->done.load()) return 0;
  if (p->pos == 0) p->start_frame = jack_last_frame_time(p->client);
  jack_nframes_t frames;
  jack_time_t now_us, next_us;
  float period_us;
  const size_t c = p->cycle_count.load();
  if (c < p->cycles.size() && jack_get_cycle_times(p->client, &frames, &now_us, &next_us, &period_us) == 0) {
    p->cycles[c] = {p->pos, now_us, next_us};
    p->cycle_count = c + 1;
  }
  const size_t left = p->audio.size() - p->pos, k = left < n ? left : n;
  std::memcpy(buf, p->audio.data() + p->pos, k * sizeof(float));
  p->pos += k;
  if (p->pos >= p->audio.size()) p->done = true;
  return 0;
}

double steady_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: jack_file_player FILE TARGET_PORT... [--wait-s S]\n");
    return 2;
  }
  double wait_s = 1.0;
  std::vector<std::string> targets;
  std::string timing;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--wait-s" && i + 1 < argc) wait_s = std::atof(argv[++i]);
    else if (std::string(argv[i]) == "--timing" && i + 1 < argc) timing = argv[++i];
    else targets.push_back(argv[i]);
  }
  SF_INFO info{};
  SNDFILE* f = sf_open(argv[1], SFM_READ, &info);
  if (!f) {
    std::fprintf(stderr, "jack_file_player: cannot read %s: %s\n", argv[1], sf_strerror(nullptr));
    return 1;
  }
  Player p;
  std::vector<float> inter(size_t(info.frames) * size_t(info.channels));
  sf_readf_float(f, inter.data(), info.frames);
  sf_close(f);
  p.audio.resize(size_t(info.frames));
  for (size_t i = 0; i < p.audio.size(); ++i) {
    float s = 0.0f;
    for (int c = 0; c < info.channels; ++c) s += inter[i * size_t(info.channels) + size_t(c)];
    p.audio[i] = s / float(info.channels);
  }
  p.cycles.resize(p.audio.size() / 16 + 16);
  jack_status_t status;
  p.client = jack_client_open("vdrum-file-player", JackNoStartServer, &status);
  if (!p.client) {
    std::fprintf(stderr, "jack_file_player: no JACK server\n");
    return 1;
  }
  if (int(jack_get_sample_rate(p.client)) != info.samplerate)
    std::fprintf(stderr, "jack_file_player: warning: file at %d Hz, JACK at %u Hz\n", info.samplerate, jack_get_sample_rate(p.client));
  p.out = jack_port_register(p.client, "out", JACK_DEFAULT_AUDIO_TYPE, JackPortIsOutput, 0);
  jack_set_process_callback(p.client, process, &p);
  if (jack_activate(p.client) != 0) {
    std::fprintf(stderr, "jack_file_player: cannot activate\n");
    return 1;
  }
  for (const std::string& t : targets)
    if (jack_connect(p.client, jack_port_name(p.out), t.c_str()) != 0) {
      std::fprintf(stderr, "jack_file_player: cannot connect to %s\n", t.c_str());
      return 1;
    }
  std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
  // Both clocks are monotonic: their offset, measured once, maps JACK's frame times to steady time.
  const double steady_minus_jack = steady_s() - double(jack_get_time()) * 1e-6;
  p.play = true;
  while (!p.done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const double start = double(jack_frames_to_time(p.client, p.start_frame.load())) * 1e-6 + steady_minus_jack;
  if (!timing.empty()) {
    FILE* t = std::fopen(timing.c_str(), "w");
    if (!t) return 1;
    for (size_t i = 0; i < p.cycle_count.load(); ++i)
      std::fprintf(t, "%zu\t%.6f\t%.6f\n", p.cycles[i].pos, double(p.cycles[i].begin_usecs) * 1e-6 + steady_minus_jack,
                   double(p.cycles[i].end_usecs) * 1e-6 + steady_minus_jack);
    std::fclose(t);
  }
  std::printf("started_steady_s=%.6f frames=%zu rate=%u\n", start, p.audio.size(), jack_get_sample_rate(p.client));
  std::fflush(stdout);
  jack_deactivate(p.client);
  jack_client_close(p.client);
  return 0;
}
