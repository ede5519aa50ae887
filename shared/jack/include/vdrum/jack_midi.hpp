#pragma once
// A JACK client with a MIDI input and/or output port. The process callback only moves
// events between JACK's buffers and lock-free ring buffers; everything else happens on
// the caller's thread.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vdrum::jack {

struct JackMidiConfig {
  std::string client_name = "vdrum";
  std::string server_name;          // empty: the default server ($JACK_DEFAULT_SERVER)
  std::string input_port = "midi_in";   // empty: no input port
  std::string output_port;              // empty: no output port
  uint32_t input_playback_latency_frames = 0;  // what the consumer adds after the input (reported to JACK)
  size_t ring_events = 8192;
};

struct TimedMidi {
  double time_s = 0;   // steady clock seconds (std::chrono::steady_clock) when the event sounds
  uint8_t size = 0;
  uint8_t bytes[3] = {0, 0, 0};
};

struct TransportState {
  bool rolling = false;
  double position_s = 0;
};

class JackMidiClient {
 public:
  explicit JackMidiClient(const JackMidiConfig& config);  // throws std::runtime_error (e.g. no server)
  ~JackMidiClient();
  JackMidiClient(const JackMidiClient&) = delete;
  JackMidiClient& operator=(const JackMidiClient&) = delete;

  std::string client_name() const;
  std::string input_port_name() const;   // "client:midi_in"
  std::string output_port_name() const;
  uint32_t sample_rate() const;
  uint32_t buffer_size() const;

  // Input: every channel message received since the last call (sysex and longer are skipped).
  size_t drain_input(std::vector<TimedMidi>& out);
  // Output: queues an event to be written in the cycle that covers ev.time_s (at once if past).
  bool send(const TimedMidi& ev);
  // The latency the consumer adds to the input port, announced to the graph at once.
  void set_input_playback_latency(uint32_t frames);
  bool connect(const std::string& from_port, const std::string& to_port);
  TransportState transport() const;

  uint64_t dropped_input() const;
  uint64_t dropped_output() const;
  // Cycles the server reported late since the client started (any client's: a loaded machine).
  uint64_t xruns() const;

  // Seconds on the steady clock at a JACK frame time, and back.
  double steady_s_of_frames(uint32_t frames) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdrum::jack
