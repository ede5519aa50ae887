#include <algorithm>
#include <cstdio>
#include <tuple>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <deque>

#include "vdrum/smf.hpp"

namespace vdrum {
namespace {

std::string hex(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFFu);
  return buf;
}

struct RawEvent {
  int64_t tick;
  int track;
  int order;
  uint8_t status;  // 0x80 or 0x90 (note-on with velocity 0 is already turned into 0x80)
  uint8_t channel;
  uint8_t note;
  uint8_t velocity;
};

struct RawTempo {
  int64_t tick;
  int track;
  int order;
  uint32_t us_per_quarter;
};

// Reads bytes of one chunk, refusing to step past its end.
class Cursor {
 public:
  Cursor(const uint8_t* data, size_t begin, size_t end, int track) : d_(data), pos_(begin), end_(end), track_(track) {}
  bool done() const { return pos_ >= end_; }
  size_t pos() const { return pos_; }
  uint8_t byte() {
    if (pos_ >= end_) fail_truncated();
    return d_[pos_++];
  }
  uint8_t peek() const {
    if (pos_ >= end_) fail_truncated();
    return d_[pos_];
  }
  // A variable-length quantity: at most four bytes, 28 bits, as the standard says.
  uint32_t vlq() {
    const size_t start = pos_;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const uint8_t b = byte();
      v = (v << 7) | (b & 0x7Fu);
      if (!(b & 0x80u)) return v;
    }
    throw SmfError("track " + std::to_string(track_) + ": variable-length number longer than 4 bytes", start);
  }
  void skip(uint32_t n, const char* what) {
    if (n > end_ - pos_)
      throw SmfError("track " + std::to_string(track_) + ": " + what + " of " + std::to_string(n) +
                         " bytes runs past the end of the track (" + std::to_string(end_ - pos_) + " left)",
                     pos_);
    pos_ += n;
  }
  const uint8_t* here() const { return d_ + pos_; }

 private:
  [[noreturn]] void fail_truncated() const {
    throw SmfError("track " + std::to_string(track_) + " is truncated: an event runs past the end of the track", pos_);
  }
  const uint8_t* d_;
  size_t pos_, end_;
  int track_;
};

uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }
uint16_t be16(const uint8_t* p) { return uint16_t(p[0] << 8 | p[1]); }

// Parses one MTrk chunk; returns the tick of its last event.
int64_t parse_track(const uint8_t* data, size_t begin, size_t end, int track, std::vector<RawEvent>& events,
                    std::vector<RawTempo>& tempos) {
  Cursor c(data, begin, end, track);
  int64_t tick = 0;
  uint8_t running = 0;
  int order = 0;
  while (!c.done()) {
    tick += c.vlq();
    const size_t at = c.pos();
    uint8_t status = c.peek();
    if (status & 0x80u) {
      c.byte();
    } else {
      if (!running)
        throw SmfError("track " + std::to_string(track) + ": data byte " + hex(status) + " with no running status", at);
      status = running;
    }
    if (status == 0xFF) {  // meta event: does not touch running status
      const uint8_t type = c.byte();
      const uint32_t len = c.vlq();
      const uint8_t* payload = c.here();
      c.skip(len, "meta event");
      if (type == 0x51 && len == 3) {
        const uint32_t us = uint32_t(payload[0]) << 16 | uint32_t(payload[1]) << 8 | payload[2];
        if (us > 0) tempos.push_back({tick, track, order++, us});
      } else if (type == 0x2F) {
        return tick;  // end of track; anything after it in the chunk is padding
      }
      continue;
    }
    if (status == 0xF0 || status == 0xF7) {  // sysex, or an escape: skipped whole
      c.skip(c.vlq(), "sysex event");
      running = 0;
      continue;
    }
    if (status >= 0xF0)
      throw SmfError("track " + std::to_string(track) + ": status byte " + hex(status) +
                         " is not allowed in a MIDI file",
                     at);
    running = status;
    const uint8_t kind = status & 0xF0u;
    const int nbytes = (kind == 0xC0 || kind == 0xD0) ? 1 : 2;
    uint8_t d[2] = {0, 0};
    for (int i = 0; i < nbytes; ++i) {
      d[i] = c.byte();
      if (d[i] & 0x80u)
        throw SmfError("track " + std::to_string(track) + ": data byte " + hex(d[i]) + " of a " + hex(status) +
                           " message has its top bit set",
                       c.pos() - 1);
    }
    if (kind == 0x90 || kind == 0x80) {
      const bool on = kind == 0x90 && d[1] > 0;
      events.push_back({tick, track, order++, uint8_t(on ? 0x90 : 0x80), uint8_t(status & 0x0Fu), d[0], d[1]});
    }
  }
  return tick;  // no end-of-track event: tolerated, as most readers do
}

}  // namespace

SmfError::SmfError(const std::string& what, size_t offset)
    : std::runtime_error(what + " (at byte " + std::to_string(offset) + ")"), reason_(what), offset_(offset) {}

double MidiSong::seconds_at(int64_t tick) const {
  if (ticks_per_quarter == 0) return double(tick) / ticks_per_second;
  auto it = std::upper_bound(tempo_map.begin(), tempo_map.end(), tick,
                             [](int64_t t, const TempoChange& c) { return t < c.tick; });
  const TempoChange& c = it == tempo_map.begin() ? tempo_map.front() : *std::prev(it);
  return c.time_s + double(tick - c.tick) * c.us_per_quarter * 1e-6 / ticks_per_quarter;
}

MidiSong parse_smf(const uint8_t* data, size_t size) {
  size_t pos = 0;
  // A RIFF "RMID" wrapper holds a plain SMF in its "data" chunk.
  if (size >= 20 && !std::memcmp(data, "RIFF", 4) && !std::memcmp(data + 8, "RMID", 4)) {
    size_t p = 12;
    while (p + 8 <= size && std::memcmp(data + p, "data", 4)) {
      const uint32_t len = uint32_t(data[p + 4]) | uint32_t(data[p + 5]) << 8 | uint32_t(data[p + 6]) << 16 |
                           uint32_t(data[p + 7]) << 24;
      p += 8 + size_t(len) + (len & 1u);
    }
    if (p + 8 > size) throw SmfError("RIFF MIDI file has no 'data' chunk", 12);
    pos = p + 8;
  }
  if (size - pos < 14)
    throw SmfError("not a Standard MIDI File: " + std::to_string(size - pos) + " bytes is too short for a header",
                   pos);
  if (std::memcmp(data + pos, "MThd", 4)) throw SmfError("not a Standard MIDI File: no 'MThd' header", pos);
  const uint32_t hlen = be32(data + pos + 4);
  if (hlen < 6) throw SmfError("header chunk length " + std::to_string(hlen) + " is shorter than 6", pos + 4);
  if (hlen > size - pos - 8) throw SmfError("header chunk length " + std::to_string(hlen) + " runs past the end of the file", pos + 4);

  MidiSong song;
  song.format = be16(data + pos + 8);
  const int announced = be16(data + pos + 10);
  const uint16_t division = be16(data + pos + 12);
  if (song.format > 2) throw SmfError("unknown MIDI file format " + std::to_string(song.format), pos + 8);
  if (announced == 0) throw SmfError("header announces no tracks", pos + 10);
  if (division & 0x8000u) {
    const int fps = -int(int8_t(division >> 8));
    const int per_frame = division & 0xFF;
    if ((fps != 24 && fps != 25 && fps != 29 && fps != 30) || per_frame == 0)
      throw SmfError("invalid SMPTE division " + hex(division >> 8) + hex(division & 0xFF), pos + 12);
    song.ticks_per_quarter = 0;
    song.ticks_per_second = (fps == 29 ? 29.97 : fps) * per_frame;
  } else {
    if (division == 0) throw SmfError("division of 0 ticks per quarter note", pos + 12);
    song.ticks_per_quarter = division;
  }

  std::vector<RawEvent> events;
  std::vector<RawTempo> tempos;
  int64_t last_tick = 0;
  pos += 8 + hlen;
  int found = 0;
  while (found < announced) {
    if (pos >= size)
      throw SmfError("file is truncated: the header announces " + std::to_string(announced) +
                         " tracks and the file holds " + std::to_string(found),
                     pos);
    if (size - pos < 8) throw SmfError("file is truncated inside a chunk header", pos);
    const uint32_t len = be32(data + pos + 4);
    if (len > size - pos - 8)
      throw SmfError("chunk " + std::to_string(found) + " claims " + std::to_string(len) +
                         " bytes, past the end of the file (" + std::to_string(size - pos - 8) + " left)",
                     pos + 4);
    if (!std::memcmp(data + pos, "MTrk", 4)) {
      last_tick = std::max(last_tick, parse_track(data, pos + 8, pos + 8 + len, found, events, tempos));
      ++found;
    }  // chunks of other types are skipped, as the standard asks
    pos += 8 + size_t(len);
  }

  std::sort(tempos.begin(), tempos.end(), [](const RawTempo& a, const RawTempo& b) {
    return std::tie(a.tick, a.track, a.order) < std::tie(b.tick, b.track, b.order);
  });
  song.tempo_map.push_back({0, 0.0, 500000});
  for (const RawTempo& t : tempos) {
    if (t.tick == song.tempo_map.back().tick) {
      song.tempo_map.back().us_per_quarter = t.us_per_quarter;
      continue;
    }
    const double time = song.seconds_at(t.tick);
    song.tempo_map.push_back({t.tick, time, t.us_per_quarter});
  }

  std::stable_sort(events.begin(), events.end(), [](const RawEvent& a, const RawEvent& b) {
    return std::tie(a.tick, a.track, a.order) < std::tie(b.tick, b.track, b.order);
  });
  std::map<int, std::deque<size_t>> sounding;  // channel * 128 + note -> notes waiting for their note-off
  song.notes.reserve(events.size());
  for (const RawEvent& e : events) {
    const double t = song.seconds_at(e.tick);
    const int key = e.channel * 128 + e.note;
    if (e.status == 0x90) {
      sounding[key].push_back(song.notes.size());
      song.notes.push_back({t, e.tick, 0.0, e.channel, e.note, e.velocity});
    } else {
      auto it = sounding.find(key);
      if (it == sounding.end() || it->second.empty()) {
        ++song.unmatched_note_offs;
        continue;
      }
      NoteEvent& n = song.notes[it->second.front()];
      it->second.pop_front();
      n.duration_s = t - n.time_s;
    }
  }
  song.duration_s = song.seconds_at(last_tick);
  song.track_count = found;
  return song;
}

MidiSong read_smf(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  f.seekg(0, std::ios::end);
  const std::streamoff len = f.tellg();
  if (len < 0) throw std::runtime_error(path + ": cannot read (not a regular file?)");
  if (size_t(len) > kSmfMaxFileBytes)
    throw std::runtime_error(path + ": " + std::to_string(len) + " bytes is too large for a MIDI file");
  f.seekg(0);
  std::vector<uint8_t> bytes(static_cast<size_t>(len));
  if (len && !f.read(reinterpret_cast<char*>(bytes.data()), len)) throw std::runtime_error(path + ": read error");
  try {
    return parse_smf(bytes.data(), bytes.size());
  } catch (const SmfError& e) {
    throw SmfError(path + ": " + e.reason(), e.offset());
  }
}

}  // namespace vdrum
