#pragma once
// Standard MIDI Files: reading (formats 0, 1 and 2) and writing (formats 0 and 1).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "vdrum/note_event.hpp"

namespace vdrum {

// A file the reader refuses: what is wrong, and the byte offset where it was found.
class SmfError : public std::runtime_error {
 public:
  SmfError(const std::string& what, size_t offset);
  size_t offset() const { return offset_; }
  const std::string& reason() const { return reason_; }  // the message without the offset

 private:
  std::string reason_;
  size_t offset_;
};

struct TempoChange {
  int64_t tick = 0;
  double time_s = 0.0;
  uint32_t us_per_quarter = 500000;  // 120 bpm, the default before any tempo event
};

struct MidiSong {
  int format = 1;
  int track_count = 0;
  int ticks_per_quarter = 480;     // 0 when the file counts SMPTE frames instead
  double ticks_per_second = 0.0;   // set for SMPTE division
  std::vector<TempoChange> tempo_map;  // at least one entry, at tick 0
  std::vector<NoteEvent> notes;        // every note-on of every channel, in time order
  double duration_s = 0.0;             // time of the last event of any kind
  int unmatched_note_offs = 0;         // note-offs with no sounding note (harmless, counted)

  // Seconds at a tick, through the tempo map.
  double seconds_at(int64_t tick) const;
};

// Limits that keep a hostile file from costing much: the reader never allocates
// more than a small multiple of the file size.
inline constexpr size_t kSmfMaxFileBytes = 256u << 20;

MidiSong read_smf(const std::string& path);
MidiSong parse_smf(const uint8_t* data, size_t size);

struct SmfWriteOptions {
  int format = 0;                  // 0: one track; 1: a tempo track and a note track
  int ticks_per_quarter = 960;
  double bpm = 120.0;              // a single tempo; times are converted exactly at it
  std::string track_name = "vdrum";
  int channel = -1;                // -1: keep each note's channel; 0..15: force that channel
  double default_duration_s = 0.05;  // note-off after this when a note has no duration
};

std::vector<uint8_t> encode_smf(const std::vector<NoteEvent>& notes, const SmfWriteOptions& opt = {});
// Writes atomically (a temporary file renamed into place); throws std::runtime_error.
void write_smf(const std::string& path, const std::vector<NoteEvent>& notes, const SmfWriteOptions& opt = {});

}  // namespace vdrum
