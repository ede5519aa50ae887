#include "vdrum/osc_notes.hpp"

#include <lo/lo.h>

#include <chrono>
#include <cmath>
#include <cstring>

namespace vdrum::osc {
namespace {

constexpr int kMaxBundleDepth = 8;

uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// Length of the padded OSC string at p, or 0 if it is not one within size.
size_t padded_string_size(const uint8_t* p, size_t size) {
  const void* nul = std::memchr(p, 0, size);
  if (!nul) return 0;
  const size_t padded = ((static_cast<const uint8_t*>(nul) - p) / 4 + 1) * 4;
  return padded <= size ? padded : 0;
}

// liblo's argument pointers are only 4-byte aligned: read them as bytes.
int32_t int_arg(const lo_arg* a) {
  int32_t v;
  std::memcpy(&v, a, sizeof v);
  return v;
}

void decode_midi_bytes(uint8_t status, uint8_t d1, uint8_t d2, uint64_t timetag, std::vector<OscNote>& out,
                       OscDecodeStats& stats) {
  const uint8_t kind = status & 0xF0u;
  if (kind != 0x90 && kind != 0x80) {
    ++stats.not_a_note;
    return;
  }
  if ((d1 | d2) & 0x80u) {
    ++stats.out_of_range;
    return;
  }
  OscNote n;
  n.note.channel = status & 0x0Fu;
  n.note.note = d1;
  n.note.velocity = kind == 0x90 ? d2 : 0;
  n.note_off = n.note.velocity == 0;
  n.timetag = timetag;
  out.push_back(n);
  ++stats.notes;
}

void decode_message(uint8_t* data, size_t size, uint64_t timetag, std::vector<OscNote>& out, OscDecodeStats& stats) {
  ++stats.messages;
  const size_t path_size = padded_string_size(data, size);
  if (!path_size || data[0] != '/') {
    ++stats.malformed;
    return;
  }
  const std::string path(reinterpret_cast<const char*>(data));
  int result = 0;
  lo_message m = lo_message_deserialise(data, size, &result);
  if (!m) {
    ++stats.malformed;
    return;
  }
  const char* types = lo_message_get_types(m);
  lo_arg** argv = lo_message_get_argv(m);
  const std::string typespec = types ? types : "";
  if (path == "/note") {
    if (typespec != "iii") {
      ++stats.wrong_types;
    } else {
      const int32_t channel = int_arg(argv[0]), note = int_arg(argv[1]), velocity = int_arg(argv[2]);
      if (channel < 1 || channel > 16 || note < 0 || note > 127 || velocity < 0 || velocity > 127)
        ++stats.out_of_range;
      else
        decode_midi_bytes(uint8_t(0x90 | (channel - 1)), uint8_t(note), uint8_t(velocity), timetag, out, stats);
    }
  } else if (path == "/midi") {
    if (typespec != "m") {
      ++stats.wrong_types;
    } else {
      // OSC's MIDI type: port id, status byte, data1, data2.
      uint8_t midi[4];
      std::memcpy(midi, argv[0], sizeof midi);
      decode_midi_bytes(midi[1], midi[2], midi[3], timetag, out, stats);
    }
  } else {
    ++stats.unknown_path;
  }
  lo_message_free(m);
}

void decode_element(uint8_t* data, size_t size, uint64_t timetag, int depth, std::vector<OscNote>& out,
                    OscDecodeStats& stats) {
  if (size < 4 || size % 4) {
    ++stats.malformed;
    return;
  }
  if (size >= 8 && !std::memcmp(data, "#bundle\0", 8)) {
    if (size < 16 || depth >= kMaxBundleDepth) {
      ++stats.malformed;
      return;
    }
    const uint64_t tt = uint64_t(be32(data + 8)) << 32 | be32(data + 12);
    size_t pos = 16;
    while (pos < size) {
      if (size - pos < 4) {
        ++stats.malformed;
        return;
      }
      const uint32_t len = be32(data + pos);
      pos += 4;
      if (len > size - pos) {
        ++stats.malformed;
        return;
      }
      decode_element(data + pos, len, tt, depth + 1, out, stats);
      pos += len;
    }
    return;
  }
  decode_message(data, size, timetag, out, stats);
}

}  // namespace

void OscDecodeStats::add(const OscDecodeStats& o) {
  packets += o.packets;
  messages += o.messages;
  notes += o.notes;
  malformed += o.malformed;
  unknown_path += o.unknown_path;
  wrong_types += o.wrong_types;
  out_of_range += o.out_of_range;
  not_a_note += o.not_a_note;
}

void decode_osc_packet(const uint8_t* data, size_t size, std::vector<OscNote>& out, OscDecodeStats& stats) {
  ++stats.packets;
  // liblo swaps arguments to host order in place: work on a copy, the caller's bytes stay.
  std::vector<uint8_t> copy(data, data + size);
  decode_element(copy.data(), copy.size(), kTimetagImmediately, 0, out, stats);
}

double timetag_diff_s(uint64_t a, uint64_t b) {
  return (double(int64_t(b - a))) / 4294967296.0;
}

uint64_t timetag_add_s(uint64_t t, double seconds) { return t + uint64_t(int64_t(std::llround(seconds * 4294967296.0))); }

uint64_t timetag_now() {
  using namespace std::chrono;
  constexpr uint64_t kNtpUnixOffset_s = 2208988800ull;  // 1900 to 1970
  const auto ns = duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count();
  const uint64_t sec = uint64_t(ns / 1000000000) + kNtpUnixOffset_s;
  const uint64_t frac = (uint64_t(ns % 1000000000) << 32) / 1000000000u;
  return sec << 32 | frac;
}

}  // namespace vdrum::osc
