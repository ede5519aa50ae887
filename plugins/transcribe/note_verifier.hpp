#pragma once
// A second look at a note: a hit network (hit_network.hpp) hears 280 ms around it and gives one
// sigmoid per group (kick, snare, hi-hat, tom, cymbal): how likely a hit of that group sounded
// there; note_verification.hpp drops the notes it does not hear. Trained on the transcriber's own
// notes of kits made from the dev kits, so its "no" is the detector's kind of false note: a bass
// or piano note taken for a tom, a cymbal's ring for a hi-hat, a snare's echo. Made by
// scripts/train/train_note_verifier.py (scripts/train/README.md, "The note verifier").
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "hit_network.hpp"
#include "vdrum/dsp/onset_network.hpp"

namespace vdrum::transcribe {

class NoteVerifier {
 public:
  static constexpr HitNetworkFormat kFormat{"note verifier", "vdrum-note-verifier", "groups", "group", dsp::kGroupCount};

  // Throws std::runtime_error("note verifier FILE: line N: what") on any problem.
  void load(const std::string& path) { net_.load(path); }
  void parse(std::string_view text, const std::string& name = "note verifier") { net_.parse(text, name); }
  bool loaded() const { return net_.loaded(); }
  int bands() const { return net_.bands(); }

  // The sigmoids of the groups (dsp::kDrumGroups order) for a note whose onset lies in frame
  // `onset_frame` of `frames` (HitNetwork::run).
  std::array<float, dsp::kGroupCount> hear(const float* frames, size_t n_frames, int64_t onset_frame) const {
    return net_.run_fixed<dsp::kGroupCount>(frames, n_frames, onset_frame);
  }

 private:
  HitNetwork net_{kFormat};
};

}  // namespace vdrum::transcribe
