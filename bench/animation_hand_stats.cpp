// How the hands share fast passages: per song, the strokes one hand plays less than 80 ms after
// its own previous stroke (a single hand faster than 12.5 strokes a second), the hand-played
// notes less than 80 ms apart, and what the planner reported (too fast, collisions).
// Build: cmake --build build --target animation_hand_stats
// Run:   build/bin/animation_hand_stats [--kit FILE] [-v] MIDI...   (-v: every same-hand stroke under 80 ms)
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "vdrum/animation/animation.hpp"
#include "vdrum/smf.hpp"

using namespace vdrum;

int main(int argc, char** argv) {
  std::string kit;
  bool verbose = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--kit") == 0 && i + 1 < argc) kit = argv[++i];
    else if (std::strcmp(argv[i], "-v") == 0) verbose = true;
    else files.emplace_back(argv[i]);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: animation_hand_stats [--kit FILE] [-v] MIDI...\n");
    return 2;
  }
  const anim::Drummer drummer = anim::load_drummer(kit);
  constexpr double kFast_s = 0.08;
  long all_fast_pairs = 0, all_same_hand = 0, all_single = 0, all_hand_notes = 0, all_too_fast = 0, all_collisions = 0;
  for (const std::string& path : files) {
    const anim::Animation a = anim::Animation::plan(drummer, read_smf(path).notes);
    double last[2] = {-1e9, -1e9}, prev_any = -1e9;
    long same_hand = 0, same_hand_single = 0, fast_pairs = 0, hand_notes = 0;
    const auto& hits = a.hits();
    for (size_t i = 0; i < hits.size(); ++i) {
      const anim::PlannedHit& h = hits[i];
      if (h.limb != 0 && h.limb != 1) continue;
      // A single note: no stroke of the other hand within 20 ms (it could have taken this one).
      bool single = true;
      for (size_t j = i; j-- > 0 && h.time_s - hits[j].time_s < 0.02;) single &= hits[j].limb != 1 - h.limb;
      for (size_t j = i + 1; j < hits.size() && hits[j].time_s - h.time_s < 0.02; ++j) single &= hits[j].limb != 1 - h.limb;
      ++hand_notes;
      if (h.time_s - prev_any < kFast_s && h.time_s - prev_any > 0.02) ++fast_pairs;  // not chords
      if (h.time_s - last[h.limb] < kFast_s) {
        ++same_hand;
        same_hand_single += single;
        if (verbose)
          std::printf("  %.3f s: %s by the %s hand, %.0f ms after its previous stroke%s\n", h.time_s,
                      std::string(drum_event_name(h.event)).c_str(), h.limb ? "right" : "left", (h.time_s - last[h.limb]) * 1e3, single ? "" : " (both hands busy)");
      }
      last[h.limb] = h.time_s;
      prev_any = h.time_s;
    }
    const char* name = std::strrchr(path.c_str(), '/');
    std::printf("%-28s hand notes %6ld  <80ms apart %5ld  same hand <80ms %5ld (single notes %4ld)  too fast %3zu  collisions %zu\n",
                name ? name + 1 : path.c_str(), hand_notes, fast_pairs, same_hand, same_hand_single, a.report().too_fast.size(),
                a.report().collisions.size());
    all_fast_pairs += fast_pairs;
    all_same_hand += same_hand;
    all_single += same_hand_single;
    all_hand_notes += hand_notes;
    all_too_fast += static_cast<long>(a.report().too_fast.size());
    all_collisions += static_cast<long>(a.report().collisions.size());
  }
  std::printf("total: %zu songs, %ld hand notes, %ld less than 80 ms after the previous, %ld played by the same hand "
              "less than 80 ms after its previous stroke (%ld of them single notes, the other hand free), %ld reported too fast, %ld collisions\n",
              files.size(), all_hand_notes, all_fast_pairs, all_same_hand, all_single, all_too_fast, all_collisions);
}
