#pragma once
// The note verifier's file format and threshold: a hit network (hit_network.hpp) that hears 280 ms
// around a note and gives one sigmoid per group (kick, snare, hi-hat, tom, cymbal), how likely a
// hit of that group sounded there. A note whose own group's sigmoid is below the threshold is
// dropped: by the detector's Render look-ahead as its notes are decided (percussion_detector.hpp,
// load_note_verifier()), and by vdrum-transcribe after its song pass (plugins/transcribe). Trained
// on the transcriber's own notes of kits made from the dev kits, so its "no" is the detector's
// kind of false note: a bass or piano note taken for a tom, a cymbal's ring for a hi-hat, a
// snare's echo. Made by scripts/train/train_note_verifier.py (scripts/train/README.md, "The note
// verifier").
#include "vdrum/dsp/hit_network.hpp"
#include "vdrum/dsp/onset_network.hpp"

namespace vdrum::dsp {

inline constexpr HitNetworkFormat kNoteVerifierFormat{"note verifier", "vdrum-note-verifier", "groups", "group", kGroupCount};
// Chosen on kits no network heard (scripts/train/README.md, "The note verifier").
inline constexpr float kNoteVerifierThreshold = 0.3f;

}  // namespace vdrum::dsp
