#pragma once
// Offline, after the song pass: the hi-hat and cymbal notes are named again by the metal namer,
// which hears 280 ms of the hit (metal_namer.hpp). The margin was chosen on kits no network or
// namer heard (scripts/train/README.md, "The metal namer", "The metal namer's cymbals alone").
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "metal_namer.hpp"
#include "song_pass.hpp"

namespace vdrum::transcribe {

// How vdrum-transcribe uses the namer.
enum class MetalNamerUse : uint8_t {
  Off,
  // Hi-hat notes keep their group: one named closed or open is named the namer's likelier of the
  // two (a pedal one is left as it is), and where the namer hears a cymbal on one (its likeliest
  // cymbal beats its likeliest hi-hat by dsp::kMetalGroupMargin), a cymbal note is added beside it.
  // A cymbal note where it hears a hi-hat (the other way round) is dropped, and the others are
  // named the likeliest cymbal (dsp::keep_hi_hats_verdict(), which the plugin's Render runs too).
  // The kicks, snares and toms, and where the hi-hats are, stay the detector's.
  KeepHiHats,
  // Every hi-hat and cymbal note is named by the namer: its group by all five sounds, with
  // dsp::kMetalGroupMargin, then its sound, the group's likeliest enabled one (where the group has none
  // enabled, the note is left as it is).
  All,
};

struct MetalNaming {
  size_t moved = 0;    // notes that changed group (All)
  size_t added = 0;    // cymbal notes added on hi-hat notes (KeepHiHats)
  size_t dropped = 0;  // cymbal notes heard as hi-hats, dropped (KeepHiHats)
  size_t renamed = 0;  // notes that kept their group and changed sound
  size_t merged = 0;   // notes dropped: within min_interval_s of an earlier note of their group
};

// Names the hi-hat and cymbal notes of `notes` (time order, kept so) by the namer as `use` says,
// naming only enabled sounds. frames: hit_network_frames() of the recording; class_notes: each
// class's MIDI note. Then, of two cymbal notes within min_interval_s (and of two hi-hat notes,
// with All), the later is dropped: a hit is named once.
MetalNaming name_metals(std::vector<Candidate>& notes, MetalNamerUse use, const MetalNamer& namer,
                        const std::vector<float>& frames, double sample_rate,
                        const std::array<uint8_t, dsp::kDrumClassCount>& class_notes,
                        const std::array<bool, dsp::kDrumClassCount>& enabled, double min_interval_s);

}  // namespace vdrum::transcribe
