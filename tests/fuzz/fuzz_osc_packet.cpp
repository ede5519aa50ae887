// libFuzzer entry: any datagram decodes to notes in range, or is counted as rejected.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "vdrum/osc_notes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<vdrum::osc::OscNote> notes;
  vdrum::osc::OscDecodeStats stats;
  vdrum::osc::decode_osc_packet(data, size, notes, stats);
  if (stats.packets != 1 || notes.size() != stats.notes) std::abort();
  for (const auto& n : notes)
    if (n.note.channel > 15 || n.note.note > 127 || n.note.velocity > 127 || n.note_off != (n.note.velocity == 0))
      std::abort();
  return 0;
}
