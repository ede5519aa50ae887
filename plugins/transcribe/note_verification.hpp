#pragma once
// Offline, last: the notes the note verifier (note_verifier.hpp) does not hear are dropped. It was
// trained on the transcriber's own notes, so its "no" is the detector's kind of false note.
#include <cstddef>
#include <vector>

#include "note_verifier.hpp"
#include "song_pass.hpp"

namespace vdrum::transcribe {

// Drops the notes (time order, kept so) whose group the verifier hears below `threshold`;
// frames: hit_network_frames() of the recording. Returns how many were dropped.
size_t verify_notes(std::vector<Candidate>& notes, const NoteVerifier& verifier, const std::vector<float>& frames,
                    double sample_rate, float threshold = dsp::kNoteVerifierThreshold);

}  // namespace vdrum::transcribe
