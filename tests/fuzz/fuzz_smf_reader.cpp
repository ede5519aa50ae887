// libFuzzer entry: any bytes are either a MIDI file or an SmfError, never a crash,
// a hang or a huge allocation (run with -rss_limit_mb and -malloc_limit_mb).
#include <cstdint>
#include <cstdlib>

#include "vdrum/smf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const vdrum::MidiSong s = vdrum::parse_smf(data, size);
    // What was read must hold together.
    double last = 0.0;
    for (const vdrum::NoteEvent& n : s.notes) {
      if (n.time_s < last || n.note > 127 || n.velocity == 0 || n.channel > 15 || n.duration_s < 0) std::abort();
      last = n.time_s;
    }
    if (s.tempo_map.empty() || s.tempo_map.front().tick != 0) std::abort();
  } catch (const vdrum::SmfError&) {
  }
  return 0;
}
