#pragma once
// Drum notes over OSC: what vdrum accepts, documented in the README.
//   /note ,iii   channel (1..16), note (0..127), velocity (0..127; 0 is a note-off)
//   /midi ,m     a raw MIDI message (OSC's MIDI type: port, status, data1, data2)
//   #bundle      with a timetag saying when its notes are to sound (nested bundles too)
// Anything else is counted and ignored.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vdrum/note_event.hpp"

namespace vdrum::osc {

// OSC time: NTP format, seconds since 1900 in 32.32 fixed point. 1 means "now".
inline constexpr uint64_t kTimetagImmediately = 1;

struct OscNote {
  NoteEvent note;          // channel 0-based; time_s is left 0 (the receiver stamps arrival)
  bool note_off = false;   // velocity-0 note-on or a MIDI note-off
  uint64_t timetag = kTimetagImmediately;  // of the enclosing bundle
};

struct OscDecodeStats {
  uint64_t packets = 0;        // datagrams looked at
  uint64_t messages = 0;       // messages inside them (bundles unpacked)
  uint64_t notes = 0;          // notes accepted
  uint64_t malformed = 0;      // not OSC: bad padding, sizes, strings, bundles
  uint64_t unknown_path = 0;   // well-formed, but not /note or /midi
  uint64_t wrong_types = 0;    // /note without ,iii or /midi without ,m
  uint64_t out_of_range = 0;   // channel, note or velocity outside its range
  uint64_t not_a_note = 0;     // /midi carrying a message that is no note
  uint64_t rejected() const { return malformed + unknown_path + wrong_types + out_of_range + not_a_note; }
  void add(const OscDecodeStats& o);
};

// Decodes one datagram, appending its notes to out. Never throws; bad parts are counted.
void decode_osc_packet(const uint8_t* data, size_t size, std::vector<OscNote>& out, OscDecodeStats& stats);

// Seconds from one timetag to another (b - a).
double timetag_diff_s(uint64_t a, uint64_t b);
uint64_t timetag_add_s(uint64_t t, double seconds);
uint64_t timetag_now();  // the system clock as an OSC timetag

}  // namespace vdrum::osc
