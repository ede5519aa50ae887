#include <algorithm>

#include "vdrum/dsp/metal_namer.hpp"
#include "vdrum/dsp/onset_network.hpp"

namespace vdrum::dsp {

MetalGroups metal_groups(const std::array<float, kMetalSoundCount>& sounds, const std::array<bool, kDrumClassCount>& enabled) {
  MetalGroups m;
  for (int s = 0; s < kMetalSoundCount; ++s) {
    const auto g = size_t(s < kMetalHiHatSounds ? 0 : 1);
    m.likeliest[g] = std::max(m.likeliest[g], sounds[size_t(s)]);
    if (enabled[size_t(kMetalSounds[size_t(s)])] && (m.best_enabled[g] < 0 || sounds[size_t(s)] > sounds[size_t(m.best_enabled[g])]))
      m.best_enabled[g] = s;
  }
  return m;
}

MetalVerdict keep_hi_hats_verdict(const std::array<float, kMetalSoundCount>& sounds, DrumClass note,
                                  const std::array<bool, kDrumClassCount>& enabled) {
  static_assert(group_of(kMetalSounds[0]) == group_of(DrumClass::HiHatClosed) && group_of(kMetalSounds[4]) == group_of(DrumClass::Crash));
  const MetalGroups m = metal_groups(sounds, enabled);
  const int own = group_of(note) == group_of(DrumClass::HiHatClosed) ? 0 : 1, other = 1 - own;
  const bool heard_other = m.likeliest[size_t(other)] > m.likeliest[size_t(own)] + kMetalGroupMargin;
  const int cymbal_sound = m.best_enabled[1];
  MetalVerdict v;
  v.name = note;
  if (own == 0) {
    // Closed or open: the namer's likelier of the two; a pedal hi-hat is left as it is.
    const DrumClass hat = sounds[1] > sounds[0] ? DrumClass::HiHatOpen : DrumClass::HiHatClosed;
    if ((note == DrumClass::HiHatClosed || note == DrumClass::HiHatOpen) && enabled[size_t(hat)]) v.name = hat;
    if (heard_other && cymbal_sound >= 0) {
      v.add_cymbal = true;
      v.cymbal = kMetalSounds[size_t(cymbal_sound)];
    }
  } else if (heard_other) {  // a hi-hat heard as a cymbal
    v.drop = true;
  } else if (cymbal_sound >= 0) {
    v.name = kMetalSounds[size_t(cymbal_sound)];
  }
  return v;
}

}  // namespace vdrum::dsp
