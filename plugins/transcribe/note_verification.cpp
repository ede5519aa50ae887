#include "note_verification.hpp"

#include <algorithm>

#include "hit_network_frames.hpp"

namespace vdrum::transcribe {

size_t verify_notes(std::vector<Candidate>& notes, const NoteVerifier& verifier, const std::vector<float>& frames,
                    double sample_rate, float threshold) {
  const auto bands = size_t(verifier.bands());
  const size_t n_frames = bands ? frames.size() / bands : 0;
  const size_t before = notes.size();
  notes.erase(std::remove_if(notes.begin(), notes.end(),
                             [&](const Candidate& c) {
                               const auto p = verifier.hear(frames.data(), n_frames, hit_network_frame(c.note.time_s, sample_rate));
                               return p[size_t(c.group)] < threshold;
                             }),
              notes.end());
  return before - notes.size();
}

}  // namespace vdrum::transcribe
