// Planning time of a 5-minute song of 3000 notes (the target: under 100 ms).
// Build: cmake --build build --target animation_plan_bench; run: build/bin/animation_plan_bench [MIDI...]
// Without arguments it plans a synthetic song: a groove with fills, rolls and crashes, 3000 notes
// over 300 s. Loading the drummer (kit, IK, tables) is timed separately: it happens once.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "vdrum/animation/animation.hpp"
#include "vdrum/smf.hpp"

using namespace vdrum;
using Clock = std::chrono::steady_clock;

static double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
// CPU time of this thread: what planning costs, independent of other load on the machine.
static double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static std::vector<NoteEvent> synthetic_song() {
  std::vector<NoteEvent> n;
  auto add = [&](double t, DrumEvent e, int v) {
    NoteEvent x;
    x.time_s = t;
    x.note = gm_note_of(e);
    x.velocity = static_cast<uint8_t>(v);
    n.push_back(x);
  };
  const double beat = 60.0 / 126.0;
  for (int bar = 0; n.size() < 3000; ++bar) {
    const double t0 = 0.5 + bar * 4 * beat;
    for (int s = 0; s < 8; ++s) {
      const double t = t0 + s * beat / 2;
      if (bar % 8 != 7 || s < 4) add(t, s == 7 && bar % 2 ? DrumEvent::HiHatOpen : DrumEvent::HiHatClosed, 70 + 7 * (s % 3));
      if (s == 0 || s == 3 || s == 4) add(t, DrumEvent::Bass, 110);
      if (s == 2 || s == 6) add(t, DrumEvent::Snare, 115);
    }
    if (bar % 8 == 7)
      for (int s = 0; s < 8; ++s)
        add(t0 + 2 * beat + s * beat / 4, s < 3 ? DrumEvent::TomHigh : s < 6 ? DrumEvent::TomMid : DrumEvent::TomFloor, 100);
    if (bar % 8 == 0) add(t0, DrumEvent::Crash, 120);
  }
  n.resize(3000);
  const double scale = 300.0 / n.back().time_s;  // 3000 notes in 5 minutes
  for (NoteEvent& x : n) x.time_s *= scale;
  std::stable_sort(n.begin(), n.end(), [](const NoteEvent& a, const NoteEvent& b) { return a.time_s < b.time_s; });
  return n;
}

int main(int argc, char** argv) {
  const auto l0 = Clock::now();
  const anim::Drummer drummer = anim::load_drummer();
  const auto l1 = Clock::now();
  std::printf("load drummer (kit, pose IK, hand tables): %.1f ms\n", ms(l0, l1));
  std::vector<std::pair<std::string, std::vector<NoteEvent>>> songs;
  if (argc < 2) songs.emplace_back("synthetic 3000 notes", synthetic_song());
  for (int i = 1; i < argc; ++i) songs.emplace_back(argv[i], read_smf(argv[i]).notes);
  for (const auto& [name, notes] : songs) {
    std::vector<double> t, cpu;
    double duration = 0.0;
    size_t hits = 0;
    int repairs = 0;
    for (int rep = 0; rep < 15; ++rep) {
      const auto a = Clock::now();
      const double c0 = cpu_ms();
      const anim::Animation plan = anim::Animation::plan(drummer, notes);
      cpu.push_back(cpu_ms() - c0);
      const auto b = Clock::now();
      t.push_back(ms(a, b));
      duration = plan.duration_s();
      hits = plan.hits().size();
      repairs = plan.report().repairs;
    }
    std::sort(t.begin(), t.end());
    std::sort(cpu.begin(), cpu.end());
    std::printf("%s: %zu notes, %zu events, %.0f s: plan median %.2f ms wall, %.2f ms CPU (max %.2f ms wall), %d re-planning rounds\n",
                name.c_str(), notes.size(), hits, duration, t[t.size() / 2], cpu[cpu.size() / 2], t.back(), repairs);
    anim::Frame f;
    const anim::Animation plan = anim::Animation::plan(drummer, notes);
    const auto s0 = Clock::now();
    const int samples = 100000;
    for (int i = 0; i < samples; ++i) plan.sample(duration * i / samples, f);
    std::printf("  sample(): %.2f us per frame\n", ms(s0, Clock::now()) * 1000.0 / samples);
  }
}
