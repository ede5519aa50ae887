#pragma once
// Builds MIDI files byte by byte, for tests that need files no writer of ours would make.
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace smf_bytes {

using Bytes = std::vector<uint8_t>;

inline Bytes header(int format, int tracks, int division) {
  return {'M', 'T', 'h', 'd', 0, 0, 0, 6, 0, uint8_t(format), uint8_t(tracks >> 8), uint8_t(tracks),
          uint8_t(division >> 8), uint8_t(division)};
}

inline Bytes track(std::initializer_list<uint8_t> events) {
  Bytes b{'M', 'T', 'r', 'k'};
  const uint32_t n = uint32_t(events.size());
  for (int s = 24; s >= 0; s -= 8) b.push_back(uint8_t(n >> s));
  b.insert(b.end(), events);
  return b;
}

inline Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace smf_bytes
