#include "note_verifier.hpp"

#include <algorithm>

namespace vdrum::transcribe {

std::array<float, dsp::kGroupCount> NoteVerifier::hear(const float* frames, size_t n_frames, int64_t onset_frame) const {
  const std::vector<float> p = net_.run(frames, n_frames, onset_frame);
  std::array<float, dsp::kGroupCount> out{};
  std::copy_n(p.begin(), out.size(), out.begin());
  return out;
}

}  // namespace vdrum::transcribe
