#include "bridge.hpp"

#include <sstream>

namespace vdrum::bridge {

Bridge::Bridge(const BridgeConfig& config) : config_(config) {
  jack::JackMidiConfig jc;
  jc.client_name = config.client_name;
  jc.input_port = config.destinations.empty() ? "" : "midi_in";
  jc.output_port = config.listen_port >= 0 ? "midi_out" : "";
  if (jc.input_port.empty() && jc.output_port.empty())
    throw std::runtime_error("nothing to bridge: give --send HOST:PORT and/or --listen PORT");
  for (const Destination& d : config.destinations)
    senders_.push_back(std::make_unique<osc::OscNoteSender>(d.host, d.port, config.multicast_ttl));
  if (config.listen_port >= 0) {
    osc::OscReceiverConfig rc;
    rc.port = config.listen_port;
    rc.listen_address = config.listen_address;
    rc.multicast_group = config.multicast_group;
    receiver_ = std::make_unique<osc::OscNoteReceiver>(rc);
  }
  jack_ = std::make_unique<jack::JackMidiClient>(jc);
}

int Bridge::listen_port() const { return receiver_ ? receiver_->port() : -1; }

osc::OscDecodeStats Bridge::osc_stats() const { return receiver_ ? receiver_->stats() : osc::OscDecodeStats{}; }

bool Bridge::pump() {
  midi_.clear();
  jack_->drain_input(midi_);
  const double now_s = osc::steady_now_s();
  const uint64_t now_tt = osc::timetag_now();
  for (const jack::TimedMidi& ev : midi_) {
    const uint8_t kind = ev.bytes[0] & 0xF0;
    if ((kind != 0x90 && kind != 0x80) || ev.size < 3) continue;  // notes only
    const uint8_t velocity = kind == 0x90 ? ev.bytes[2] : 0;
    uint64_t tt = osc::kTimetagImmediately;
    if (config_.schedule_ahead_ms > 0)  // the event's own time, plus the agreed delay
      tt = osc::timetag_add_s(now_tt, ev.time_s - now_s + config_.schedule_ahead_ms * 1e-3);
    for (auto& s : senders_) {
      if (s->send(ev.bytes[0] & 0x0F, ev.bytes[1], velocity, config_.format, tt))
        ++stats_.jack_to_osc;
      else
        ++stats_.send_failures;
    }
  }
  notes_.clear();
  if (receiver_) receiver_->drain(notes_);
  for (const osc::ReceivedNote& n : notes_) {
    jack::TimedMidi ev;
    ev.size = 3;
    ev.bytes[0] = uint8_t((n.osc.note_off ? 0x80 : 0x90) | n.osc.note.channel);
    ev.bytes[1] = n.osc.note.note;
    ev.bytes[2] = n.osc.note.velocity;
    ev.time_s = n.osc.timetag == osc::kTimetagImmediately
                    ? now_s
                    : now_s + osc::timetag_diff_s(now_tt, n.osc.timetag);
    if (jack_->send(ev))
      ++stats_.osc_to_jack;
    else
      ++stats_.send_failures;
  }
  return !midi_.empty() || !notes_.empty();
}

std::string Bridge::summary() const {
  const osc::OscDecodeStats o = osc_stats();
  std::ostringstream s;
  s << "jack->osc " << stats_.jack_to_osc << ", osc->jack " << stats_.osc_to_jack << ", send failures "
    << stats_.send_failures << ", osc packets " << o.packets << ", rejected " << o.rejected()
    << ", jack input dropped " << jack_->dropped_input();
  return s.str();
}

}  // namespace vdrum::bridge
