#pragma once
// OSC packets made by liblo, as other programs would send them.
#include <lo/lo.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace osc_packets {

using Bytes = std::vector<uint8_t>;

inline Bytes serialise(lo_message m, const char* path) {
  size_t n = 0;
  void* p = lo_message_serialise(m, path, nullptr, &n);
  Bytes b(static_cast<uint8_t*>(p), static_cast<uint8_t*>(p) + n);
  std::free(p);
  lo_message_free(m);
  return b;
}

inline Bytes note(int channel, int note, int velocity) {
  lo_message m = lo_message_new();
  lo_message_add_int32(m, channel);
  lo_message_add_int32(m, note);
  lo_message_add_int32(m, velocity);
  return serialise(m, "/note");
}

inline Bytes midi(uint8_t status, uint8_t d1, uint8_t d2) {
  lo_message m = lo_message_new();
  uint8_t bytes[4] = {0, status, d1, d2};
  lo_message_add_midi(m, bytes);
  return serialise(m, "/midi");
}

// A bundle of /note messages at one timetag.
inline Bytes bundle(uint64_t timetag, const std::vector<std::array<int, 3>>& notes) {
  lo_bundle b = lo_bundle_new({uint32_t(timetag >> 32), uint32_t(timetag)});
  for (const auto& n : notes) {
    lo_message m = lo_message_new();
    for (int v : n) lo_message_add_int32(m, v);
    lo_bundle_add_message(b, "/note", m);
  }
  size_t size = 0;
  void* p = lo_bundle_serialise(b, nullptr, &size);
  Bytes out(static_cast<uint8_t*>(p), static_cast<uint8_t*>(p) + size);
  std::free(p);
  lo_bundle_free_recursive(b);
  return out;
}

}  // namespace osc_packets
