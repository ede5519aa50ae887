#pragma once
// Shared by the animation tests: the shipped drummers (loaded once) and the openmsx songs.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "vdrum/animation/animation.hpp"
#include "vdrum/gm_drums.hpp"
#include "vdrum/smf.hpp"

namespace vdrum::anim::test {

inline const Drummer& drummer(const std::string& kit = "default") {
  static std::vector<std::pair<std::string, Drummer>> cache;
  for (auto& [k, d] : cache)
    if (k == kit) return d;
  cache.emplace_back(kit, load_drummer(data_file("kits/" + kit + ".toml"), default_poses_path()));
  return cache.back().second;
}

// Debian openttd-openmsx; empty when the package is not installed.
inline std::vector<std::string> openmsx_songs() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(VDRUM_OPENMSX_DIR, ec))
    if (e.path().extension() == ".mid") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

inline NoteEvent note(double t, DrumEvent e, uint8_t velocity = 100) {
  NoteEvent n;
  n.time_s = t;
  n.note = gm_note_of(e);
  n.velocity = velocity;
  n.channel = kGmDrumChannel;
  return n;
}

// A steady rock groove with fills: hi-hat eighths, kick on 1 and 3, snare on 2 and 4, a tom fill
// and a crash every 8 bars. `bars` of 4/4 at `bpm`.
inline std::vector<NoteEvent> groove(int bars, double bpm, double start_s = 0.5) {
  std::vector<NoteEvent> n;
  const double beat = 60.0 / bpm;
  for (int b = 0; b < bars; ++b) {
    const double t0 = start_s + b * 4 * beat;
    const bool fill = b % 8 == 7;
    for (int e = 0; e < 8; ++e) {
      const double t = t0 + e * beat / 2;
      if (!fill || e < 4) n.push_back(note(t, e == 7 && b % 4 == 3 ? DrumEvent::HiHatOpen : DrumEvent::HiHatClosed, 80));
      if (e == 0 || e == 4) n.push_back(note(t, DrumEvent::Bass, 110));
      if ((e == 2 || e == 6) && !(fill && e == 6)) n.push_back(note(t, DrumEvent::Snare, 110));
    }
    if (fill) {
      const DrumEvent toms[4] = {DrumEvent::TomHigh, DrumEvent::TomHigh, DrumEvent::TomMid, DrumEvent::TomFloor};
      for (int s = 0; s < 8; ++s) n.push_back(note(t0 + 2 * beat + s * beat / 4, toms[s / 2], 100));
    }
    if (b % 8 == 0) n.push_back(note(t0, DrumEvent::Crash, 120));
  }
  std::stable_sort(n.begin(), n.end(), [](const NoteEvent& a, const NoteEvent& b) { return a.time_s < b.time_s; });
  return n;
}

}  // namespace vdrum::anim::test
