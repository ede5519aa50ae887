#pragma once
// Sends drum notes as OSC, through liblo, to a unicast or multicast address.
#include <cstdint>
#include <string>

#include "vdrum/osc_notes.hpp"

namespace vdrum::osc {

enum class OscNoteFormat { Note, Midi };  // /note ,iii or /midi ,m

class OscNoteSender {
 public:
  // host: a name or IPv4 address (multicast groups too); ttl applies to multicast.
  OscNoteSender(const std::string& host, int port, int multicast_ttl = 1);  // throws std::runtime_error
  ~OscNoteSender();
  OscNoteSender(const OscNoteSender&) = delete;
  OscNoteSender& operator=(const OscNoteSender&) = delete;

  // channel 0-based, velocity 0 sends a note-off. A timetag other than
  // kTimetagImmediately wraps the message in a bundle that says when it sounds.
  bool send(uint8_t channel, uint8_t note, uint8_t velocity, OscNoteFormat format = OscNoteFormat::Note,
            uint64_t timetag = kTimetagImmediately);
  std::string url() const;

 private:
  void* address_;  // lo_address
};

}  // namespace vdrum::osc
