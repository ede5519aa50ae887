#include "vdrum/jack_midi.hpp"

#include <jack/jack.h>
#include <jack/midiport.h>
#include <jack/ringbuffer.h>
#include <jack/transport.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace vdrum::jack {
namespace {

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Events cross the ring buffers as JACK microseconds (jack_get_time's clock), which the
// process callback can compare with frame times without any clock call of its own.
struct WireEvent {
  jack_time_t usecs;
  uint8_t size;
  uint8_t bytes[3];
};

}  // namespace

struct JackMidiClient::Impl {
  jack_client_t* client = nullptr;
  jack_port_t* in = nullptr;
  jack_port_t* out = nullptr;
  jack_ringbuffer_t* in_ring = nullptr;
  jack_ringbuffer_t* out_ring = nullptr;
  std::atomic<uint32_t> input_latency{0};
  std::atomic<uint64_t> dropped_in{0}, dropped_out{0}, xruns{0};
  double steady_minus_jack_s = 0;  // both clocks are monotonic; their offset is fixed
  bool have_pending = false;       // an output event read from the ring but not yet due
  WireEvent pending{};

  static int process(jack_nframes_t n, void* arg) { return static_cast<Impl*>(arg)->run(n); }

  int run(jack_nframes_t n) {
    jack_nframes_t cycle_start;
    jack_time_t cycle_usecs, next_usecs;
    float period_usecs;
    if (jack_get_cycle_times(client, &cycle_start, &cycle_usecs, &next_usecs, &period_usecs) != 0) return 0;
    if (in) {
      void* buf = jack_port_get_buffer(in, n);
      const uint32_t count = jack_midi_get_event_count(buf);
      for (uint32_t i = 0; i < count; ++i) {
        jack_midi_event_t ev;
        if (jack_midi_event_get(&ev, buf, i) != 0 || ev.size == 0 || ev.size > 3 || ev.buffer[0] < 0x80 ||
            ev.buffer[0] >= 0xF0)
          continue;
        WireEvent w{jack_frames_to_time(client, cycle_start + ev.time), uint8_t(ev.size), {0, 0, 0}};
        for (size_t b = 0; b < ev.size; ++b) w.bytes[b] = ev.buffer[b];
        if (jack_ringbuffer_write_space(in_ring) < sizeof w) {
          dropped_in.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        jack_ringbuffer_write(in_ring, reinterpret_cast<const char*>(&w), sizeof w);
      }
    }
    if (out) {
      void* buf = jack_port_get_buffer(out, n);
      jack_midi_clear_buffer(buf);
      // Bounded: at most what the ring holds now.
      size_t budget = jack_ringbuffer_read_space(out_ring) / sizeof(WireEvent) + 1;
      while (budget--) {
        if (!have_pending) {
          if (jack_ringbuffer_read_space(out_ring) < sizeof pending) break;
          jack_ringbuffer_read(out_ring, reinterpret_cast<char*>(&pending), sizeof pending);
          have_pending = true;
        }
        if (pending.usecs >= next_usecs) break;  // due in a later cycle
        jack_nframes_t offset = 0;
        if (pending.usecs > cycle_usecs)
          offset = jack_nframes_t(double(pending.usecs - cycle_usecs) / period_usecs * n);
        if (offset >= n) offset = n - 1;
        if (jack_midi_event_write(buf, offset, pending.bytes, pending.size) != 0)
          dropped_out.fetch_add(1, std::memory_order_relaxed);
        have_pending = false;
      }
    }
    return 0;
  }

  static int xrun(void* arg) {
    static_cast<Impl*>(arg)->xruns.fetch_add(1, std::memory_order_relaxed);
    return 0;
  }

  static void latency(jack_latency_callback_mode_t mode, void* arg) {
    Impl* self = static_cast<Impl*>(arg);
    if (mode != JackPlaybackLatency || !self->in) return;
    // What we add after the input counts as playback latency upstream of us.
    const jack_nframes_t l = self->input_latency.load();
    jack_latency_range_t r{l, l};
    jack_port_set_latency_range(self->in, JackPlaybackLatency, &r);
  }
};

JackMidiClient::JackMidiClient(const JackMidiConfig& config) : impl_(std::make_unique<Impl>()) {
  jack_status_t status;
  const int options = JackNoStartServer | (config.server_name.empty() ? 0 : JackServerName);
  impl_->client = config.server_name.empty()
                      ? jack_client_open(config.client_name.c_str(), jack_options_t(options), &status)
                      : jack_client_open(config.client_name.c_str(), jack_options_t(options), &status,
                                         config.server_name.c_str());
  if (!impl_->client)
    throw std::runtime_error("JACK: cannot connect to a server" +
                             (config.server_name.empty() ? std::string() : " named '" + config.server_name + "'") +
                             " (is jackd running?)");
  auto fail = [this](const std::string& what) {
    jack_client_close(impl_->client);
    impl_->client = nullptr;
    throw std::runtime_error("JACK: " + what);
  };
  const size_t ring_bytes = config.ring_events * sizeof(WireEvent);
  if (!config.input_port.empty()) {
    impl_->in = jack_port_register(impl_->client, config.input_port.c_str(), JACK_DEFAULT_MIDI_TYPE, JackPortIsInput, 0);
    if (!impl_->in) fail("cannot register port " + config.input_port);
    impl_->in_ring = jack_ringbuffer_create(ring_bytes);
  }
  if (!config.output_port.empty()) {
    impl_->out =
        jack_port_register(impl_->client, config.output_port.c_str(), JACK_DEFAULT_MIDI_TYPE, JackPortIsOutput, 0);
    if (!impl_->out) fail("cannot register port " + config.output_port);
    impl_->out_ring = jack_ringbuffer_create(ring_bytes);
  }
  impl_->input_latency = config.input_playback_latency_frames;
  impl_->steady_minus_jack_s = steady_now_s() - double(jack_get_time()) * 1e-6;
  jack_set_process_callback(impl_->client, &Impl::process, impl_.get());
  jack_set_latency_callback(impl_->client, &Impl::latency, impl_.get());
  jack_set_xrun_callback(impl_->client, &Impl::xrun, impl_.get());
  if (jack_activate(impl_->client) != 0) fail("cannot activate the client");
}

JackMidiClient::~JackMidiClient() {
  if (impl_->client) {
    jack_deactivate(impl_->client);
    jack_client_close(impl_->client);
  }
  if (impl_->in_ring) jack_ringbuffer_free(impl_->in_ring);
  if (impl_->out_ring) jack_ringbuffer_free(impl_->out_ring);
}

std::string JackMidiClient::client_name() const { return jack_get_client_name(impl_->client); }
std::string JackMidiClient::input_port_name() const { return impl_->in ? jack_port_name(impl_->in) : ""; }
std::string JackMidiClient::output_port_name() const { return impl_->out ? jack_port_name(impl_->out) : ""; }
uint32_t JackMidiClient::sample_rate() const { return jack_get_sample_rate(impl_->client); }
uint32_t JackMidiClient::buffer_size() const { return jack_get_buffer_size(impl_->client); }

size_t JackMidiClient::drain_input(std::vector<TimedMidi>& out) {
  if (!impl_->in_ring) return 0;
  size_t n = 0;
  WireEvent w;
  while (jack_ringbuffer_read_space(impl_->in_ring) >= sizeof w) {
    jack_ringbuffer_read(impl_->in_ring, reinterpret_cast<char*>(&w), sizeof w);
    TimedMidi ev;
    ev.time_s = double(w.usecs) * 1e-6 + impl_->steady_minus_jack_s;
    ev.size = w.size;
    for (int b = 0; b < 3; ++b) ev.bytes[b] = w.bytes[b];
    out.push_back(ev);
    ++n;
  }
  return n;
}

bool JackMidiClient::send(const TimedMidi& ev) {
  if (!impl_->out_ring || ev.size == 0 || ev.size > 3) return false;
  const double usecs = std::max(0.0, (ev.time_s - impl_->steady_minus_jack_s) * 1e6);
  WireEvent w{jack_time_t(usecs), ev.size, {ev.bytes[0], ev.bytes[1], ev.bytes[2]}};
  if (jack_ringbuffer_write_space(impl_->out_ring) < sizeof w) {
    impl_->dropped_out.fetch_add(1);
    return false;
  }
  jack_ringbuffer_write(impl_->out_ring, reinterpret_cast<const char*>(&w), sizeof w);
  return true;
}

void JackMidiClient::set_input_playback_latency(uint32_t frames) {
  impl_->input_latency = frames;
  jack_recompute_total_latencies(impl_->client);
}

bool JackMidiClient::connect(const std::string& from_port, const std::string& to_port) {
  const int r = jack_connect(impl_->client, from_port.c_str(), to_port.c_str());
  return r == 0 || r == EEXIST;
}

TransportState JackMidiClient::transport() const {
  jack_position_t pos;
  const jack_transport_state_t st = jack_transport_query(impl_->client, &pos);
  TransportState t;
  t.rolling = st == JackTransportRolling;
  t.position_s = pos.frame_rate ? double(pos.frame) / pos.frame_rate : 0.0;
  return t;
}

uint64_t JackMidiClient::dropped_input() const { return impl_->dropped_in.load(); }
uint64_t JackMidiClient::dropped_output() const { return impl_->dropped_out.load(); }
uint64_t JackMidiClient::xruns() const { return impl_->xruns.load(); }

double JackMidiClient::steady_s_of_frames(uint32_t frames) const {
  return double(jack_frames_to_time(impl_->client, frames)) * 1e-6 + impl_->steady_minus_jack_s;
}

}  // namespace vdrum::jack
