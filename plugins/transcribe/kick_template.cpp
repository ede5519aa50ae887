#include "kick_template.hpp"

namespace vdrum::transcribe {

size_t drop_unlike_kicks(std::vector<Candidate>& notes, const std::vector<float>& mono, double sample_rate) {
  std::vector<size_t> kicks;
  for (size_t i = 0; i < notes.size(); ++i)
    if (notes[i].group == kKickGroup) kicks.push_back(i);
  if (kicks.size() < kKickMinCount) return 0;
  dsp::KickProfiler profiler;
  profiler.init(sample_rate, kKickWindowS);
  auto sample = [&](int64_t i) { return size_t(i) < mono.size() ? mono[size_t(i)] : 0.f; };
  std::vector<dsp::KickProfile> profiles, sure;
  for (const size_t i : kicks) {
    profiles.push_back(profiler.profile(sample, int64_t(notes[i].note.time_s * sample_rate)));
    if (notes[i].strength >= dsp::kKickSureStrength) sure.push_back(profiles.back());
  }
  const std::vector<dsp::KickProfile>& base = sure.size() >= kKickMinSure ? sure : profiles;
  std::vector<float> scratch(base.size());
  const dsp::KickProfile tpl = dsp::median_profile(base.data(), base.size(), scratch.data());
  std::vector<bool> drop(notes.size(), false);
  size_t dropped = 0;
  for (size_t k = 0; k < kicks.size(); ++k) {
    if (notes[kicks[k]].strength < dsp::kKickSureStrength && dsp::cosine(tpl, profiles[k]) < kKickMinSimilarity) {
      drop[kicks[k]] = true;
      ++dropped;
    }
  }
  size_t kept = 0;
  for (size_t i = 0; i < notes.size(); ++i)
    if (!drop[i]) notes[kept++] = notes[i];
  notes.resize(kept);
  return dropped;
}

}  // namespace vdrum::transcribe
