#pragma once
// Offline, the whole song's sure kicks make the template (vdrum/dsp/kick_profile.hpp): a kick the
// model is not sure of, whose low end rises unlike theirs, is dropped. The profile and the
// thresholds were chosen on kits no network heard (scripts/train/README.md, "The song's own kick").
#include <cstddef>
#include <vector>

#include "song_pass.hpp"
#include "vdrum/dsp/kick_profile.hpp"

namespace vdrum::transcribe {

inline constexpr int kKickGroup = 0;  // the kicks' group in dsp::kDrumGroups
inline constexpr double kKickWindowS = 4096.0 / 44100.0;  // before and after the onset
inline constexpr float kKickMinSimilarity = 0.5f;         // cosine to the song's template
inline constexpr size_t kKickMinCount = 8;                // fewer kicks in the song: all kept
inline constexpr size_t kKickMinSure = dsp::KickTemplate::kMinSure;  // fewer sure ones: every kick makes the template

// Drops from `notes` the kicks (kKickGroup) below dsp::kKickSureStrength whose profile's cosine to
// the song's template is below kKickMinSimilarity; the template is the median of the sure
// kicks' profiles. Keeps the order of the rest; returns how many it dropped.
size_t drop_unlike_kicks(std::vector<Candidate>& notes, const std::vector<float>& mono, double sample_rate);

}  // namespace vdrum::transcribe
