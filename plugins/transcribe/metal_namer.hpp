#pragma once
// Which hi-hat or cymbal sounded at a metal note, from 280 ms of the hit. The onset networks hear
// at most 70 ms of it, and a stick on an unseen ride is heard as a closed hi-hat: the two differ
// most in how long they ring. A hit network (vdrum/dsp/hit_network.hpp) with one sigmoid per metal sound.
// Trained by scripts/train/train_metal_namer.py (scripts/train/README.md, "The metal namer").
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "vdrum/dsp/hit_network.hpp"
#include "vdrum/dsp/parameters.hpp"

namespace vdrum::transcribe {

class MetalNamer {
 public:
  static constexpr int kSoundCount = 5;
  static constexpr std::array<dsp::DrumClass, kSoundCount> kSounds{
      dsp::DrumClass::HiHatClosed, dsp::DrumClass::HiHatOpen, dsp::DrumClass::HiHatPedal,
      dsp::DrumClass::Crash, dsp::DrumClass::Ride};
  static constexpr int kHiHatSounds = 3;  // kSounds[0..3) are hi-hats, the rest cymbals
  static constexpr dsp::HitNetworkFormat kFormat{"metal namer", "vdrum-metal-namer", "sounds", "sound", kSoundCount};

  // Throws std::runtime_error("metal namer FILE: line N: what") on any problem.
  void load(const std::string& path) { net_.load(path); }
  void parse(std::string_view text, const std::string& name = "metal namer") { net_.parse(text, name); }
  bool loaded() const { return net_.loaded(); }
  int bands() const { return net_.bands(); }

  // The sigmoids of kSounds for a note whose onset lies in frame `onset_frame` of `frames`
  // (HitNetwork::run).
  std::array<float, kSoundCount> name(const float* frames, size_t n_frames, int64_t onset_frame) const {
    return net_.run_fixed<kSoundCount>(frames, n_frames, onset_frame);
  }

 private:
  dsp::HitNetwork net_{kFormat};
};

}  // namespace vdrum::transcribe
