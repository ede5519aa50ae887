#pragma once
// Playing the song's audio, and the clock the picture follows: a JACK client when a JACK server
// runs (optionally following JACK transport), otherwise ALSA's default device, otherwise nothing
// (the monotonic clock, with a warning when there was audio to play).
#include <memory>
#include <string>
#include <vector>

#include "vdrum/media/audio_file.hpp"
#include "vdrum/media/playback_sync.hpp"

namespace vdrum::media {

class AudioOutput : public AudioClock {
 public:
  virtual void start() = 0;  // play from the beginning (transport mode: follow the transport)
  virtual std::string name() const = 0;
  // The output's ports as the server names them ("client:port"), for connecting to; empty when
  // not JACK. The server may have renamed the client (another one of the same name runs).
  virtual std::vector<std::string> port_names() const { return {}; }
};

// Plays nothing: the clock runs from start().
class SilentOutput final : public AudioOutput {
 public:
  void start() override;
  double position_s() const override;
  bool rolling() const override { return started_; }
  std::string name() const override { return "none"; }

 private:
  double start_s_ = 0.0;
  bool started_ = false;
};

// A JACK client; nullptr when no server runs. clip may be empty (transport following only).
// The clip is resampled to the server's rate by the caller with load_stereo(path, jack_rate).
std::unique_ptr<AudioOutput> open_jack_output(const std::string& audio_path, bool follow_transport, std::string& why);
// ALSA "default"; nullptr when there is no such device.
std::unique_ptr<AudioOutput> open_alsa_output(const std::string& audio_path, std::string& why);

struct OutputChoice {
  std::unique_ptr<AudioOutput> output;
  std::string warning;  // set when the audio could not be played (or transport not followed)
};
// JACK, then ALSA, then silent; an audio path that cannot be read throws (one line).
OutputChoice open_audio_output(const std::string& audio_path, bool follow_transport);

}  // namespace vdrum::media
