#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <tuple>

#include "vdrum/smf.hpp"

namespace vdrum {
namespace {

void put_vlq(std::vector<uint8_t>& out, uint32_t v) {
  uint8_t buf[4];
  int n = 0;
  do {
    buf[n++] = uint8_t(v & 0x7Fu);
    v >>= 7;
  } while (v && n < 4);
  while (n--) out.push_back(uint8_t(buf[n] | (n ? 0x80u : 0u)));
}

void put_be32(std::vector<uint8_t>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

void put_meta(std::vector<uint8_t>& trk, uint8_t type, const std::vector<uint8_t>& payload) {
  trk.push_back(0x00);
  trk.push_back(0xFF);
  trk.push_back(type);
  put_vlq(trk, uint32_t(payload.size()));
  trk.insert(trk.end(), payload.begin(), payload.end());
}

void put_chunk(std::vector<uint8_t>& out, const std::vector<uint8_t>& trk) {
  out.insert(out.end(), {'M', 'T', 'r', 'k'});
  put_be32(out, uint32_t(trk.size()));
  out.insert(out.end(), trk.begin(), trk.end());
}

struct Wire {
  int64_t tick;
  int kind;  // 0: note-off, 1: note-on; note-offs first at equal ticks, so a re-strike sounds
  uint8_t channel, note, velocity;
};

}  // namespace

std::vector<uint8_t> encode_smf(const std::vector<NoteEvent>& notes, const SmfWriteOptions& opt) {
  if (opt.format != 0 && opt.format != 1) throw std::invalid_argument("SMF format must be 0 or 1");
  if (opt.ticks_per_quarter < 1 || opt.ticks_per_quarter > 0x7FFF)
    throw std::invalid_argument("ticks per quarter must be within 1..32767");
  if (!(opt.bpm >= 1.0 && opt.bpm <= 1000.0)) throw std::invalid_argument("tempo must be within 1..1000 bpm");
  if (opt.channel < -1 || opt.channel > 15) throw std::invalid_argument("channel must be within 0..15");

  const uint32_t us_per_quarter = uint32_t(std::lround(60e6 / opt.bpm));
  const double ticks_per_s = opt.ticks_per_quarter * 1e6 / us_per_quarter;
  std::vector<Wire> wire;
  wire.reserve(notes.size() * 2);
  for (const NoteEvent& n : notes) {
    if (!(n.time_s >= 0.0) || !std::isfinite(n.time_s) || n.note > 127 || n.velocity == 0 || n.velocity > 127)
      throw std::invalid_argument("note out of range: time " + std::to_string(n.time_s) + " s, note " +
                                  std::to_string(n.note) + ", velocity " + std::to_string(n.velocity));
    const uint8_t ch = uint8_t(opt.channel >= 0 ? opt.channel : (n.channel & 0x0F));
    const int64_t on = int64_t(std::llround(n.time_s * ticks_per_s));
    const double dur = n.duration_s > 0.0 ? n.duration_s : opt.default_duration_s;
    const int64_t off = std::max<int64_t>(on + 1, int64_t(std::llround((n.time_s + dur) * ticks_per_s)));
    wire.push_back({on, 1, ch, n.note, n.velocity});
    wire.push_back({off, 0, ch, n.note, 0});
  }
  std::stable_sort(wire.begin(), wire.end(),
                   [](const Wire& a, const Wire& b) { return std::tie(a.tick, a.kind) < std::tie(b.tick, b.kind); });

  std::vector<uint8_t> tempo_track;
  put_meta(tempo_track, 0x03, std::vector<uint8_t>(opt.track_name.begin(), opt.track_name.end()));
  put_meta(tempo_track, 0x51, {uint8_t(us_per_quarter >> 16), uint8_t(us_per_quarter >> 8), uint8_t(us_per_quarter)});
  put_meta(tempo_track, 0x58, {4, 2, 24, 8});

  std::vector<uint8_t> note_track;
  std::vector<uint8_t>& trk = opt.format == 0 ? tempo_track : note_track;
  if (opt.format == 1) put_meta(note_track, 0x03, std::vector<uint8_t>(opt.track_name.begin(), opt.track_name.end()));
  int64_t now = 0;
  uint8_t running = 0;
  for (const Wire& w : wire) {
    const int64_t delta = w.tick - now;
    if (delta > 0x0FFFFFFF) throw std::invalid_argument("song too long for a MIDI file at this resolution");
    put_vlq(trk, uint32_t(delta));
    now = w.tick;
    // Note-offs are written as note-on with velocity 0, so running status carries through.
    const uint8_t status = uint8_t(0x90 | w.channel);
    if (status != running) trk.push_back(status);
    running = status;
    trk.push_back(w.note);
    trk.push_back(w.velocity);
  }
  put_vlq(trk, 0);
  trk.insert(trk.end(), {0xFF, 0x2F, 0x00});
  if (opt.format == 1) tempo_track.insert(tempo_track.end(), {0x00, 0xFF, 0x2F, 0x00});

  std::vector<uint8_t> out{'M', 'T', 'h', 'd', 0, 0, 0, 6, 0, uint8_t(opt.format), 0, uint8_t(opt.format == 0 ? 1 : 2),
                           uint8_t(opt.ticks_per_quarter >> 8), uint8_t(opt.ticks_per_quarter)};
  put_chunk(out, tempo_track);
  if (opt.format == 1) put_chunk(out, note_track);
  return out;
}

void write_smf(const std::string& path, const std::vector<NoteEvent>& notes, const SmfWriteOptions& opt) {
  const std::vector<uint8_t> bytes = encode_smf(notes, opt);
  const std::string tmp = path + ".part";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot write");
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    f.close();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot move the finished file into place");
  }
}

}  // namespace vdrum
