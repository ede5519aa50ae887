#pragma once
// The rendered test material (CTest fixture vdrum_rendered_pattern) and helpers to score
// what the plugin made of it.
#include <string>
#include <vector>

#include "audio_file.hpp"
#include "lv2_test_host.hpp"
#include "note_tsv.hpp"
#include "vdrum/onset_score.hpp"

#ifndef VDRUM_TEST_MATERIAL_DIR
#error "VDRUM_TEST_MATERIAL_DIR must name the rendered material's directory"
#endif

namespace vdrum::test {

inline std::string material(const std::string& name) { return std::string(VDRUM_TEST_MATERIAL_DIR) + "/" + name; }

// kit: FluidR3 or TimGM6mb; part: drums, mix or acc (the mix's piano alone); rate: 44100 or 48000.
inline dsp::tools::AudioFile pattern_audio(const std::string& kit = "FluidR3", const std::string& part = "drums",
                                       int rate = 44100) {
  return dsp::tools::read_audio_file(material(kit + "_" + part + "_" + std::to_string(rate) + ".wav"));
}
inline std::vector<NoteEvent> pattern_truth() { return transcribe::read_drum_notes(material("pattern.tsv")); }

// Note-ons as notes at the time of the hit they stand for (latency compensated).
inline std::vector<NoteEvent> notes_of(const RunResult& r, double rate) {
  std::vector<NoteEvent> notes;
  for (const MidiOut& m : r.note_ons()) {
    NoteEvent e;
    e.time_s = (double(m.frame) - double(r.latency_frames)) / rate;
    e.note = m.data1;
    e.velocity = m.data2;
    e.channel = uint8_t(m.status & 0x0F);
    notes.push_back(e);
  }
  return notes;
}

inline TranscriptionScore score_at(const std::vector<NoteEvent>& est, double window_s = 0.05) {
  ScoreOptions opt;
  opt.window_s = window_s;
  return score_transcription(pattern_truth(), est, opt);
}

}  // namespace vdrum::test
