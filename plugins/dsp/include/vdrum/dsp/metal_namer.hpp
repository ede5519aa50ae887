#pragma once
// The metal namer: which hi-hat or cymbal sounded at a metal note, from 280 ms of the hit. The
// onset networks hear at most 70 ms of it, and a stick on an unseen ride is heard as a closed
// hi-hat: the two differ most in how long they ring. A hit network (hit_network.hpp) with one
// sigmoid per metal sound, trained by scripts/train/train_metal_namer.py (scripts/train/README.md,
// "The metal namer"). The detector's Render runs it on each metal note once it has heard those
// 280 ms (percussion_detector.hpp, load_metal_namer()), vdrum-transcribe after its song pass.
#include <array>

#include "vdrum/dsp/hit_network.hpp"
#include "vdrum/dsp/parameters.hpp"

namespace vdrum::dsp {

inline constexpr int kMetalSoundCount = 5;
inline constexpr HitNetworkFormat kMetalNamerFormat{"metal namer", "vdrum-metal-namer", "sounds", "sound", kMetalSoundCount};
inline constexpr std::array<DrumClass, kMetalSoundCount> kMetalSounds{DrumClass::HiHatClosed, DrumClass::HiHatOpen, DrumClass::HiHatPedal,
                                                                     DrumClass::Crash, DrumClass::Ride};
inline constexpr int kMetalHiHatSounds = 3;  // kMetalSounds[0..3) are hi-hats, the rest cymbals
// The namer hears the other group (hi-hats, cymbals) at a note where its likeliest sound of that
// group beats its likeliest of the note's own group by this much (chosen on kits no network or
// namer heard: scripts/train/README.md, "The metal namer", "The metal namer's cymbals alone").
inline constexpr float kMetalGroupMargin = 0.2f;

// Of the namer's sigmoids: each group's (hi-hats, cymbals) likeliest sound by all five (which metal
// sounded), and its likeliest enabled one (an index into kMetalSounds; -1: none is enabled).
struct MetalGroups {
  std::array<float, 2> likeliest{0.f, 0.f};
  std::array<int, 2> best_enabled{-1, -1};
};
MetalGroups metal_groups(const std::array<float, kMetalSoundCount>& sounds, const std::array<bool, kDrumClassCount>& enabled);

// What the namer makes of one hi-hat or cymbal note, keeping the hi-hats where they are: one named
// closed or open is named the likelier of the two (a pedal one is left as it is), and where the
// namer hears a cymbal on one, a cymbal note is added beside it; a cymbal note where it hears a
// hi-hat is dropped, the others are named the likeliest cymbal. Only enabled sounds are named.
struct MetalVerdict {
  bool drop = false;
  DrumClass name;                 // the note's class from now on (its own where unchanged)
  bool add_cymbal = false;        // a cymbal note of class `cymbal` beside it
  DrumClass cymbal = DrumClass::Crash;
};
MetalVerdict keep_hi_hats_verdict(const std::array<float, kMetalSoundCount>& sounds, DrumClass note,
                                  const std::array<bool, kDrumClassCount>& enabled);

}  // namespace vdrum::dsp
