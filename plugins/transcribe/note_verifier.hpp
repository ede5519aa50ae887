#pragma once
// A second look at a note over the whole recording's frames: the note verifier (vdrum/dsp/note_verifier.hpp)
// hears 280 ms around it and gives one sigmoid per group (kick, snare, hi-hat, tom, cymbal);
// note_verification.hpp drops the notes of the song pass it does not hear.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "vdrum/dsp/hit_network.hpp"
#include "vdrum/dsp/note_verifier.hpp"
#include "vdrum/dsp/onset_network.hpp"

namespace vdrum::transcribe {

class NoteVerifier {
 public:
  static constexpr dsp::HitNetworkFormat kFormat = dsp::kNoteVerifierFormat;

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
  dsp::HitNetwork net_{kFormat};
};

}  // namespace vdrum::transcribe
