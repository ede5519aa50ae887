#pragma once
// Runs the percussion detector over a whole recording, the way the plugin runs it in a
// host, and turns its hits into notes whose times line up with the audio.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "audio_file.hpp"
#include "metal_naming.hpp"
#include "vdrum/dsp/parameters.hpp"
#include "vdrum/note_event.hpp"

namespace vdrum::transcribe {

struct TranscribeOptions {
  std::array<float, dsp::kParamCount> params{};  // every parameter of the table, by index
  std::string model_path;                        // empty: the engine needs none
  std::string render_model_path;                 // the lookahead parameter's Render model (optional)
  std::string confirm_model_path;                // the second opinion's model (optional; else model_path)
  std::string metal_namer_path;                  // names the song pass's hi-hats and cymbals (optional)
  std::string note_verifier_path;                // a second look at the song pass's notes (optional)
  std::function<void(double fraction_done)> progress;  // optional, called now and then
  // The whole song decides the weak peaks (song_pass.hpp), where the model reports them (the
  // offline model); off, each hit is decided alone, as the plugin decides it.
  bool song_pass = true;
  // Kicks the model is not sure of, unlike the song's own, are dropped (kick_template.hpp; without
  // the song pass, the detector's own template of the sure kicks so far).
  bool kick_template = true;
  // With the song pass and a metal namer file, how the namer, which hears 280 ms of each hit,
  // names the hi-hat and cymbal notes (metal_naming.hpp; scripts/train/README.md, "The metal
  // namer's cymbals alone").
  MetalNamerUse metal_namer = MetalNamerUse::KeepHiHats;
  // With a note verifier file, the notes the verifier does not hear are dropped: after the song
  // pass (note_verification.hpp), or without it by the detector's Render as each is decided.
  bool verify_notes = true;
};

struct Transcription {
  std::vector<NoteEvent> notes;  // onsets compensated by the detector's latency
  uint32_t latency_frames = 0;
  uint64_t dropped_hits = 0;
  size_t unlike_kicks = 0;  // kicks the kick template dropped
  MetalNaming metals;       // what the metal namer did
  size_t unheard_notes = 0; // notes the note verifier dropped
};

Transcription transcribe(const dsp::tools::AudioFile& audio, const TranscribeOptions& options);

// The table's defaults.
std::array<float, dsp::kParamCount> default_params();

}  // namespace vdrum::transcribe
