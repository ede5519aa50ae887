#include "vdrum/media/audio_output.hpp"

namespace vdrum::media {

void SilentOutput::start() {
  start_s_ = monotonic_s();
  started_ = true;
}

double SilentOutput::position_s() const { return started_ ? monotonic_s() - start_s_ : 0.0; }

OutputChoice open_audio_output(const std::string& audio_path, bool follow_transport) {
  if (!audio_path.empty()) probe_audio(audio_path);  // a bad file is an error, whatever plays it
  OutputChoice c;
  std::string why_jack, why_alsa;
  c.output = open_jack_output(audio_path, follow_transport, why_jack);
  if (c.output) return c;
  if (follow_transport) {
    c.warning = "--transport needs a running JACK server (" + why_jack + "); playing on the system clock";
  }
  if (!audio_path.empty()) {
    c.output = open_alsa_output(audio_path, why_alsa);
    if (c.output) return c;
    c.warning = "no audio output (JACK: " + why_jack + "; ALSA: " + why_alsa + "): playing silently";
  }
  c.output = std::make_unique<SilentOutput>();
  return c;
}

}  // namespace vdrum::media
