// percussion-detect.lv2: the LV2 face of vdrum::dsp::PercussionDetector. It only moves
// data: audio in, control values to the engine, hits out as MIDI note-on/note-off.
// run() never allocates, locks or does I/O; everything is sized in instantiate().
#include <lv2/atom/atom.h>
#include <lv2/atom/forge.h>
#include <lv2/core/lv2.h>
#include <lv2/log/log.h>
#include <lv2/log/logger.h>
#include <lv2/midi/midi.h>
#include <lv2/urid/urid.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "note_off_queue.hpp"
#include "port_layout.hpp"
#include "vdrum/dsp/denormal_guard.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

#ifndef VDRUM_MODEL_FILE_NAME
#define VDRUM_MODEL_FILE_NAME ""
#endif
#ifndef VDRUM_RENDER_MODEL_FILE_NAME
#define VDRUM_RENDER_MODEL_FILE_NAME ""
#endif

namespace {

using vdrum::dsp::DrumHit;
using vdrum::dsp::Param;
using vdrum::dsp::PercussionDetector;
namespace lv2 = vdrum::lv2;

// The engine is fed at most this many frames at a time, which bounds the hits of one call.
constexpr uint32_t kChunkFrames = 512;
constexpr uint32_t kMaxHitsPerChunk = 128;
constexpr int kMaxPendingNoteOffs = 128;

struct Urids {
  LV2_URID atom_sequence;
  LV2_URID midi_event;
};

float param_value(const float* port, int index) {
  const auto info = vdrum::dsp::param_info(index);
  const float v = port ? *port : info.def;
  return std::isfinite(v) ? std::clamp(v, info.min, info.max) : info.def;
}

struct Plugin {
  PercussionDetector detector;
  double sample_rate = 44100.0;
  Urids urids{};
  LV2_Atom_Forge forge{};
  LV2_Atom_Forge_Frame seq_frame{};  // the forge points at it while run() writes
  LV2_Log_Logger logger{};

  const float* audio_in[2] = {nullptr, nullptr};
  LV2_Atom_Sequence* midi_out = nullptr;
  float* latency_out = nullptr;
  std::array<const float*, vdrum::dsp::kParamCount> param_ports{};
  std::array<float, vdrum::dsp::kParamCount> applied{};  // last value given to the engine

  uint64_t block_start = 0;  // absolute frame of the current block's first frame
  bool out_full = false;     // the atom buffer of this block has no room left
  uint64_t dropped_notes = 0;
  std::array<DrumHit, kMaxHitsPerChunk> hits{};
  lv2::NoteOffQueue<kMaxPendingNoteOffs> note_offs;

  bool write_midi(uint64_t abs_frame, uint8_t status, uint8_t note, uint8_t velocity) {
    if (out_full) return false;
    const uint8_t msg[3] = {status, note, velocity};
    const int64_t frame = int64_t(std::max(abs_frame, block_start) - block_start);
    if (!lv2_atom_forge_frame_time(&forge, frame) ||
        !lv2_atom_forge_atom(&forge, sizeof(msg), urids.midi_event) || !lv2_atom_forge_write(&forge, msg, sizeof(msg))) {
      out_full = true;
      return false;
    }
    return true;
  }
  bool send_note_off(const lv2::PendingNoteOff* off, uint64_t abs_frame) {
    if (!write_midi(abs_frame, uint8_t(LV2_MIDI_MSG_NOTE_OFF | off->channel), off->note, 0)) return false;
    note_offs.remove(off);
    return true;
  }
  // Every note-off due at or before abs_frame; late ones (no room last block) go out first.
  void flush_note_offs(uint64_t abs_frame) {
    while (const auto* off = note_offs.earliest()) {
      if (off->due_frame > abs_frame || !send_note_off(off, off->due_frame)) return;
    }
  }
  void send_hit(const DrumHit& hit, uint64_t abs_frame, uint8_t channel, uint64_t length_frames) {
    flush_note_offs(abs_frame);
    // The same note still sounding, or no room to remember another note-off: end one now.
    if (const auto* same = note_offs.find(channel, hit.note)) send_note_off(same, abs_frame);
    if (note_offs.full()) send_note_off(note_offs.earliest(), abs_frame);
    if (note_offs.full() || !write_midi(abs_frame, uint8_t(LV2_MIDI_MSG_NOTE_ON | channel), hit.note, hit.velocity)) {
      ++dropped_notes;
      return;
    }
    note_offs.push({abs_frame + length_frames, channel, hit.note});
  }

  void run(uint32_t n_frames) {
    const vdrum::dsp::DenormalGuard denormal_guard;
    for (int i = 0; i < vdrum::dsp::kParamCount; ++i) {
      const float v = param_value(param_ports[size_t(i)], i);
      if (v != applied[size_t(i)]) detector.set_param(i, applied[size_t(i)] = v);
    }
    const auto channel = uint8_t(std::lround(applied[size_t(Param::Channel)]) - 1);
    const auto length_frames =
        uint64_t(std::max(1.0, std::round(applied[size_t(Param::NoteLengthMs)] * sample_rate / 1000.0)));
    if (latency_out) *latency_out = float(detector.latency_frames());

    // The host sets atom.size to the buffer's capacity; the forge never writes past it.
    out_full = true;
    if (midi_out) {
      const uint32_t capacity = midi_out->atom.size;
      lv2_atom_forge_set_buffer(&forge, reinterpret_cast<uint8_t*>(midi_out), capacity);
      out_full = !lv2_atom_forge_sequence_head(&forge, &seq_frame, 0);
    }

    const uint32_t channels = audio_in[1] ? 2 : 1;
    for (uint32_t offset = 0; offset < n_frames; offset += kChunkFrames) {
      const uint32_t len = std::min(kChunkFrames, n_frames - offset);
      const float* in[2] = {audio_in[0] + offset, audio_in[1] ? audio_in[1] + offset : nullptr};
      const uint32_t count = detector.process(in, channels, len, hits.data(), kMaxHitsPerChunk);
      // Hits of one chunk in frame order (insertion sort: a handful of items).
      for (uint32_t i = 1; i < count; ++i)
        for (uint32_t k = i; k > 0 && hits[k].frame < hits[k - 1].frame; --k) std::swap(hits[k], hits[k - 1]);
      for (uint32_t i = 0; i < count; ++i)
        send_hit(hits[i], block_start + offset + hits[i].frame, channel, length_frames);
    }
    if (n_frames > 0) flush_note_offs(block_start + n_frames - 1);
    if (midi_out && forge.stack) lv2_atom_forge_pop(&forge, &seq_frame);
    block_start += n_frames;
  }
};

LV2_Handle instantiate(const LV2_Descriptor*, double rate, const char* bundle_path, const LV2_Feature* const* features) {
  LV2_URID_Map* map = nullptr;
  LV2_Log_Log* log = nullptr;
  for (int i = 0; features && features[i]; ++i) {
    if (!std::strcmp(features[i]->URI, LV2_URID__map)) map = static_cast<LV2_URID_Map*>(features[i]->data);
    if (!std::strcmp(features[i]->URI, LV2_LOG__log)) log = static_cast<LV2_Log_Log*>(features[i]->data);
  }
  LV2_Log_Logger logger{};
  lv2_log_logger_init(&logger, map, log);
  if (!map) {
    lv2_log_error(&logger, "percussion-detect: the host does not provide urid:map\n");
    return nullptr;
  }
  if (rate < 22050.0 || rate > 192000.0) {
    lv2_log_error(&logger, "percussion-detect: sample rate %.0f Hz outside 22050..192000\n", rate);
    return nullptr;
  }
  Plugin* self = new (std::nothrow) Plugin;
  if (!self) return nullptr;
  self->logger = logger;
  self->sample_rate = rate;
  self->urids = {map->map(map->handle, LV2_ATOM__Sequence), map->map(map->handle, LV2_MIDI__MidiEvent)};
  lv2_atom_forge_init(&self->forge, map);
  try {
    std::string dir = bundle_path ? bundle_path : "";  // hosts give it with a trailing slash, or not
    if (!dir.empty() && dir.back() != '/') dir += '/';
    // The live model, the offline one that the "Render" look-ahead runs, Render's second opinion,
    // and the metal namer and note verifier that Render's notes wait for.
    if (*VDRUM_MODEL_FILE_NAME) self->detector.load_model(dir + VDRUM_MODEL_FILE_NAME);
    if (*VDRUM_RENDER_MODEL_FILE_NAME) self->detector.load_render_model(dir + VDRUM_RENDER_MODEL_FILE_NAME);
    if (*VDRUM_CONFIRM_MODEL_FILE_NAME) self->detector.load_confirm_model(dir + VDRUM_CONFIRM_MODEL_FILE_NAME);
    if (*VDRUM_METAL_NAMER_FILE_NAME) self->detector.load_metal_namer(dir + VDRUM_METAL_NAMER_FILE_NAME);
    if (*VDRUM_NOTE_VERIFIER_FILE_NAME) self->detector.load_note_verifier(dir + VDRUM_NOTE_VERIFIER_FILE_NAME);
    self->detector.init(rate);
    for (int i = 0; i < vdrum::dsp::kParamCount; ++i) self->detector.set_param(i, self->applied[size_t(i)] = vdrum::dsp::param_info(i).def);
  } catch (const std::exception& e) {
    lv2_log_error(&logger, "percussion-detect: %s\n", e.what());
    delete self;
    return nullptr;
  }
  return self;
}

void connect_port(LV2_Handle handle, uint32_t port, void* data) {
  auto* self = static_cast<Plugin*>(handle);
  switch (port) {
    case lv2::kPortAudioInLeft: self->audio_in[0] = static_cast<const float*>(data); break;
    case lv2::kPortAudioInRight: self->audio_in[1] = static_cast<const float*>(data); break;
    case lv2::kPortMidiOut: self->midi_out = static_cast<LV2_Atom_Sequence*>(data); break;
    case lv2::kPortLatency: self->latency_out = static_cast<float*>(data); break;
    default:
      if (port >= lv2::kPortFirstParam && port < lv2::kPortCount)
        self->param_ports[port - lv2::kPortFirstParam] = static_cast<const float*>(data);
  }
}

void activate(LV2_Handle handle) {
  auto* self = static_cast<Plugin*>(handle);
  self->detector.reset();
  self->note_offs.clear();
  self->block_start = 0;
}

void run(LV2_Handle handle, uint32_t n_frames) {
  auto* self = static_cast<Plugin*>(handle);
  if (!self->audio_in[0]) return;
  self->run(n_frames);
}

void cleanup(LV2_Handle handle) { delete static_cast<Plugin*>(handle); }

const void* extension_data(const char*) { return nullptr; }

const LV2_Descriptor kDescriptor = {lv2::kPluginUri, instantiate, connect_port, activate, run, nullptr, cleanup, extension_data};

}  // namespace

LV2_SYMBOL_EXPORT const LV2_Descriptor* lv2_descriptor(uint32_t index) { return index == 0 ? &kDescriptor : nullptr; }
