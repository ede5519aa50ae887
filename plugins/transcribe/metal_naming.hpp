#pragma once
// Offline, after the song pass: each hi-hat and cymbal note is named by the metal namer, which
// hears 280 ms of the hit (metal_namer.hpp). The margin was chosen on kits no network or namer
// heard (scripts/train/README.md, "The metal namer").
#include <array>
#include <cstddef>
#include <vector>

#include "metal_namer.hpp"
#include "song_pass.hpp"

namespace vdrum::transcribe {

// A note moves to the other group (hi-hats, cymbals) where the namer's likeliest sound of that
// group beats its own group's likeliest by this much.
inline constexpr float kMetalGroupMargin = 0.2f;

struct MetalNaming {
  size_t moved = 0;    // notes that changed group
  size_t renamed = 0;  // notes that kept their group and changed sound
  size_t merged = 0;   // notes dropped: within min_interval_s of an earlier note of their new group
};

// The front end's frames (feature version 1) of a whole recording, mono: what the namer reads.
std::vector<float> metal_namer_frames(const std::vector<float>& mono, double sample_rate);

// Names each hi-hat and cymbal note of `notes` (time order) by the namer: its group by all five
// sounds, with kMetalGroupMargin, then its sound, the group's likeliest enabled one (where the
// group has none enabled, the note is left as it is). class_notes: each class's MIDI note. A hi-hat or cymbal note within
// min_interval_s of an earlier note of its group is then dropped: a hit is named once.
MetalNaming name_metals(std::vector<Candidate>& notes, const MetalNamer& namer, const std::vector<float>& frames,
                        double sample_rate, const std::array<uint8_t, dsp::kDrumClassCount>& class_notes,
                        const std::array<bool, dsp::kDrumClassCount>& enabled, double min_interval_s);

}  // namespace vdrum::transcribe
