#pragma once
// Which hi-hat or cymbal sounded at a metal note, from 280 ms of the hit. The onset networks hear
// at most 70 ms of it, and a stick on an unseen ride is heard as a closed hi-hat: the two differ
// most in how long they ring. A small dense network reads the front end's bands (feature version
// 1) averaged over bins of time around the onset and gives one sigmoid per metal sound. Trained
// by scripts/train/train_metal_namer.py (scripts/train/README.md, "The metal namer").
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vdrum/dsp/parameters.hpp"

namespace vdrum::transcribe {

class MetalNamer {
 public:
  static constexpr int kSoundCount = 5;
  static constexpr std::array<dsp::DrumClass, kSoundCount> kSounds{
      dsp::DrumClass::HiHatClosed, dsp::DrumClass::HiHatOpen, dsp::DrumClass::HiHatPedal,
      dsp::DrumClass::Crash, dsp::DrumClass::Ride};
  static constexpr int kHiHatSounds = 3;  // kSounds[0..3) are hi-hats, the rest cymbals
  static constexpr long long kMaxFileBytes = 16ll << 20;
  static constexpr int kMaxBins = 32;
  static constexpr int kMaxBinFrames = 1024;  // reach of a bin from the onset, in frames

  // Throws std::runtime_error("metal namer FILE: line N: what") on any problem.
  void load(const std::string& path);
  void parse(std::string_view text, const std::string& name = "metal namer");
  bool loaded() const { return !layers_.empty(); }
  int bands() const { return bands_; }

  // The sigmoids of kSounds for a note whose onset lies in frame `onset_frame` of `frames`
  // (n_frames frames of bands() values, BandFrontend feature version 1). Frames outside the
  // recording count as the floor.
  std::array<float, kSoundCount> name(const float* frames, size_t n_frames, int64_t onset_frame) const;

 private:
  struct Dense {
    int in = 0, out = 0;
    bool relu = false;           // else the last layer's sigmoid
    std::vector<float> weight;   // [in][out]
    std::vector<float> bias;
  };
  std::vector<std::pair<int, int>> bins_;  // [first, last) frames relative to the onset's
  size_t onset_bin_ = 0;                   // the bin that holds the onset's frame
  int bands_ = 0;
  float floor_db_ = -120.f;
  std::vector<float> norm_mean_, norm_scale_;
  std::vector<Dense> layers_;
};

}  // namespace vdrum::transcribe
