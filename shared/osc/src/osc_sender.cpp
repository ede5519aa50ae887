#include "vdrum/osc_sender.hpp"

#include <lo/lo.h>

#include <cstdlib>
#include <stdexcept>

namespace vdrum::osc {

OscNoteSender::OscNoteSender(const std::string& host, int port, int multicast_ttl) {
  if (port < 1 || port > 65535) throw std::runtime_error("OSC port must be within 1..65535");
  lo_address a = lo_address_new(host.c_str(), std::to_string(port).c_str());
  if (!a) throw std::runtime_error("OSC: cannot make an address of " + host + ":" + std::to_string(port));
  lo_address_set_ttl(a, multicast_ttl);
  address_ = a;
}

OscNoteSender::~OscNoteSender() { lo_address_free(static_cast<lo_address>(address_)); }

bool OscNoteSender::send(uint8_t channel, uint8_t note, uint8_t velocity, OscNoteFormat format, uint64_t timetag) {
  lo_address a = static_cast<lo_address>(address_);
  lo_message m = lo_message_new();
  const char* path = "/note";
  if (format == OscNoteFormat::Note) {
    lo_message_add_int32(m, channel + 1);
    lo_message_add_int32(m, note);
    lo_message_add_int32(m, velocity);
  } else {
    path = "/midi";
    uint8_t midi[4] = {0, uint8_t(0x90 | (channel & 0x0F)), uint8_t(note & 0x7F), uint8_t(velocity & 0x7F)};
    lo_message_add_midi(m, midi);
  }
  if (timetag == kTimetagImmediately) {
    const int r = lo_send_message(a, path, m);
    lo_message_free(m);
    return r >= 0;
  }
  lo_timetag tt{uint32_t(timetag >> 32), uint32_t(timetag)};
  lo_bundle b = lo_bundle_new(tt);
  lo_bundle_add_message(b, path, m);  // the bundle holds a reference to the message now
  const int r = lo_send_bundle(a, b);
  lo_bundle_free_recursive(b);
  return r >= 0;
}

std::string OscNoteSender::url() const {
  char* u = lo_address_get_url(static_cast<lo_address>(address_));
  std::string s = u ? u : "";
  std::free(u);
  return s;
}

}  // namespace vdrum::osc
