// CPU cost of live planning: how long one re-plan of the sliding window takes, on the planner
// thread of `vdrum-visualizer live` (simulated clock, 2 ms ticks, lookahead 40 ms).
// Build: cmake --build build --target live_plan_bench; run: build/bin/live_plan_bench
// Scenarios: a groove at 120 bpm; 30 notes a second on each of the four limbs; a flood of
// 10,000 notes a second (nearly all refused as too dense: the window stays bounded).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <vector>

#include "vdrum/live/live_planner.hpp"

using namespace vdrum;

static double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static void run(const char* name, const anim::Drummer& d, double seconds,
                const std::function<void(double now, std::vector<live::LiveNote>&)>& notes_at) {
  live::LiveConfig cfg;
  live::LivePlanner p(d, cfg);
  std::vector<double> plan_ms;
  std::vector<live::LiveNote> fresh;
  std::vector<live::NoteOutcome> out;
  uint64_t id = 0;
  size_t biggest = 0;
  const double t0 = 1000.0;
  for (double now = t0; now < t0 + seconds; now += 0.002) {
    fresh.clear();
    notes_at(now - t0, fresh);
    const double c0 = cpu_ms();
    for (live::LiveNote& n : fresh) {
      n.id = ++id;
      n.arrival_s = n.due_s = now;
      p.add(n, now);
    }
    const bool planned = p.update(now);
    const double c1 = cpu_ms();
    if (planned) plan_ms.push_back(c1 - c0);
    biggest = std::max(biggest, p.window_size());
    out.clear();
    p.take_outcomes(out);
  }
  std::sort(plan_ms.begin(), plan_ms.end());
  double sum = 0;
  for (double x : plan_ms) sum += x;
  const auto pct = [&](double q) { return plan_ms.empty() ? 0.0 : plan_ms[size_t(q * double(plan_ms.size() - 1))]; };
  std::printf("%-28s %6zu plans in %4.0f s; per plan CPU ms: mean %.2f  p50 %.2f  p99 %.2f  max %.2f; busiest %.1f%% of a core; window <= %zu\n",
              name, plan_ms.size(), seconds, plan_ms.empty() ? 0.0 : sum / double(plan_ms.size()), pct(0.5), pct(0.99),
              plan_ms.empty() ? 0.0 : plan_ms.back(), 100.0 * sum / (seconds * 1e3), biggest);
}

int main() {
  const anim::Drummer d = anim::load_drummer();
  auto note = [](uint8_t n, uint8_t v) {
    live::LiveNote x;
    x.note = n;
    x.velocity = v;
    return x;
  };
  run("groove 120 bpm", d, 20.0, [&](double t, std::vector<live::LiveNote>& out) {
    const int tick = int(t / 0.002 + 0.5);
    if (tick % 125 == 0) {  // eighths
      out.push_back(note(42, 80));
      const int e = (tick / 125) % 8;
      if (e == 0 || e == 4) out.push_back(note(36, 110));
      if (e == 2 || e == 6) out.push_back(note(38, 110));
    }
  });
  run("30/s on every limb", d, 20.0, [&](double t, std::vector<live::LiveNote>& out) {
    const int tick = int(t / 0.002 + 0.5);
    if (tick % 17 == 0) out.insert(out.end(), {note(51, 90), note(36, 100)});
    if (tick % 17 == 8) out.insert(out.end(), {note(38, 90), note(44, 90)});
  });
  run("flood 10,000/s", d, 10.0, [&](double t, std::vector<live::LiveNote>& out) {
    const int tick = int(t / 0.002 + 0.5);
    for (int k = 0; k < 20; ++k) out.push_back(note(uint8_t(35 + (tick * 20 + k) % 47), uint8_t(1 + (tick + k) % 127)));
  });
  return 0;
}
