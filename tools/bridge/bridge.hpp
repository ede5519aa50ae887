#pragma once
// vdrum-bridge: JACK MIDI to OSC and OSC to JACK MIDI, so that one plugin can drive
// visualizers on many machines.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vdrum/jack_midi.hpp"
#include "vdrum/osc_receiver.hpp"
#include "vdrum/osc_sender.hpp"

namespace vdrum::bridge {

struct Destination {
  std::string host;
  int port = 0;
};

struct BridgeConfig {
  std::string client_name = "vdrum-bridge";
  std::vector<Destination> destinations;  // JACK MIDI in -> OSC to each of these
  osc::OscNoteFormat format = osc::OscNoteFormat::Note;
  double schedule_ahead_ms = 0;  // > 0: timetagged bundles this far ahead of the event
  int multicast_ttl = 1;
  int listen_port = -1;          // >= 0: OSC in -> JACK MIDI out (0: any free port)
  std::string listen_address = "127.0.0.1";
  std::string multicast_group;
};

struct BridgeStats {
  uint64_t jack_to_osc = 0;
  uint64_t osc_to_jack = 0;
  uint64_t send_failures = 0;
};

class Bridge {
 public:
  explicit Bridge(const BridgeConfig& config);  // throws std::runtime_error
  // Moves what arrived since the last call; returns true if anything moved.
  bool pump();
  int listen_port() const;
  const BridgeStats& stats() const { return stats_; }
  osc::OscDecodeStats osc_stats() const;
  std::string summary() const;

 private:
  BridgeConfig config_;
  std::unique_ptr<jack::JackMidiClient> jack_;
  std::vector<std::unique_ptr<osc::OscNoteSender>> senders_;
  std::unique_ptr<osc::OscNoteReceiver> receiver_;
  std::vector<jack::TimedMidi> midi_;
  std::vector<osc::ReceivedNote> notes_;
  BridgeStats stats_;
};

}  // namespace vdrum::bridge
