// A small JACK client: plays a preloaded clip (no allocation, lock or I/O in the process callback)
// and reports the position as heard: frames played + frames since the cycle began - output latency.
#include <atomic>
#include <cstring>

#include <jack/jack.h>
#include <jack/transport.h>

#include "vdrum/media/audio_output.hpp"

namespace vdrum::media {
namespace {

class JackOutput final : public AudioOutput {
 public:
  JackOutput(jack_client_t* c, bool follow) : client_(c), follow_(follow) {
    rate_ = static_cast<double>(jack_get_sample_rate(c));
  }
  ~JackOutput() override {
    jack_deactivate(client_);
    jack_client_close(client_);
  }

  bool init(const std::string& audio_path, std::string& why) {
    if (!audio_path.empty()) clip_ = load_stereo(audio_path, static_cast<int>(rate_));
    ports_[0] = jack_port_register(client_, "out_l", JACK_DEFAULT_AUDIO_TYPE, JackPortIsOutput, 0);
    ports_[1] = jack_port_register(client_, "out_r", JACK_DEFAULT_AUDIO_TYPE, JackPortIsOutput, 0);
    if (!ports_[0] || !ports_[1]) {
      why = "cannot register ports";
      return false;
    }
    jack_set_process_callback(client_, &JackOutput::process_cb, this);
    if (jack_activate(client_) != 0) {
      why = "cannot activate the client";
      return false;
    }
    // Connect to the first two physical outputs, if there are any.
    if (const char** phys = jack_get_ports(client_, nullptr, JACK_DEFAULT_AUDIO_TYPE, JackPortIsPhysical | JackPortIsInput)) {
      for (int i = 0; i < 2 && phys[i]; ++i) jack_connect(client_, jack_port_name(ports_[i]), phys[i]);
      jack_free(phys);
    }
    jack_latency_range_t range{};
    jack_port_get_latency_range(ports_[0], JackPlaybackLatency, &range);
    latency_frames_ = range.max;
    return true;
  }

  void start() override { playing_.store(true); }
  std::string name() const override { return follow_ ? "JACK (following transport)" : "JACK"; }
  std::vector<std::string> port_names() const override { return {jack_port_name(ports_[0]), jack_port_name(ports_[1])}; }

  bool rolling() const override {
    if (follow_) return jack_transport_query(client_, nullptr) == JackTransportRolling;
    return playing_.load();
  }

  double position_s() const override {
    if (follow_) return static_cast<double>(jack_get_current_transport_frame(client_)) / rate_;
    const int64_t base = cycle_frame_.load();
    const double since = static_cast<double>(jack_frames_since_cycle_start(client_));
    return (static_cast<double>(base) + since - latency_frames_) / rate_;
  }

 private:
  static int process_cb(jack_nframes_t n, void* arg) { return static_cast<JackOutput*>(arg)->process(n); }

  int process(jack_nframes_t n) {
    auto* l = static_cast<float*>(jack_port_get_buffer(ports_[0], n));
    auto* r = static_cast<float*>(jack_port_get_buffer(ports_[1], n));
    int64_t at = -1;
    if (follow_) {
      jack_position_t pos;
      if (jack_transport_query(client_, &pos) == JackTransportRolling) at = pos.frame;
    } else if (playing_.load()) {
      at = next_frame_;
      cycle_frame_.store(at);
      next_frame_ = at + n;
    }
    const int64_t total = clip_.frames();
    for (jack_nframes_t i = 0; i < n; ++i) {
      const int64_t f = at < 0 ? -1 : at + i;
      if (f >= 0 && f < total) {
        l[i] = clip_.stereo[static_cast<size_t>(f) * 2];
        r[i] = clip_.stereo[static_cast<size_t>(f) * 2 + 1];
      } else {
        l[i] = r[i] = 0.0f;
      }
    }
    return 0;
  }

  jack_client_t* client_;
  bool follow_;
  double rate_ = 48000.0;
  jack_port_t* ports_[2] = {nullptr, nullptr};
  AudioClip clip_;
  std::atomic<bool> playing_{false};
  std::atomic<int64_t> cycle_frame_{0};  // frame played at the start of the current cycle
  int64_t next_frame_ = 0;               // audio thread only
  double latency_frames_ = 0.0;
};

void quiet(const char*) {}

}  // namespace

std::unique_ptr<AudioOutput> open_jack_output(const std::string& audio_path, bool follow_transport, std::string& why) {
  // libjack prints several lines when no server runs; the caller reports it in one.
  jack_set_error_function(quiet);
  jack_set_info_function(quiet);
  jack_status_t status{};
  jack_client_t* c = jack_client_open("vdrum-visualizer", JackNoStartServer, &status);
  if (!c) {
    why = "no JACK server running";
    return nullptr;
  }
  auto out = std::make_unique<JackOutput>(c, follow_transport);
  if (!out->init(audio_path, why)) return nullptr;
  return out;
}

}  // namespace vdrum::media
