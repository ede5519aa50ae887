#pragma once
// The note event both halves speak: the recogniser writes them, the drummer reads them.
#include <cstdint>
#include <vector>

namespace vdrum {

// MIDI channels are 0-based on the wire; General MIDI's drum channel "10" is 9.
inline constexpr uint8_t kGmDrumChannel = 9;

struct NoteEvent {
  double time_s = 0.0;      // onset, seconds from the start of the song
  int64_t tick = -1;        // onset in file ticks, -1 where not known (live input, audio)
  double duration_s = 0.0;  // until the matching note-off; 0 where none was seen
  uint8_t channel = kGmDrumChannel;  // 0..15
  uint8_t note = 0;                  // 0..127
  uint8_t velocity = 0;              // 1..127 (a note-on with velocity 0 is a note-off)
};

// Notes of one channel, in time order.
std::vector<NoteEvent> notes_on_channel(const std::vector<NoteEvent>& notes, uint8_t channel);

}  // namespace vdrum
