#pragma once
// The metal namer (vdrum/dsp/metal_namer.hpp) over the whole recording's frames: the sigmoids of
// the five metal sounds at a note of the song pass (metal_naming.hpp names them).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "vdrum/dsp/hit_network.hpp"
#include "vdrum/dsp/metal_namer.hpp"
#include "vdrum/dsp/parameters.hpp"

namespace vdrum::transcribe {

class MetalNamer {
 public:
  static constexpr int kSoundCount = dsp::kMetalSoundCount;
  static constexpr auto kSounds = dsp::kMetalSounds;
  static constexpr int kHiHatSounds = dsp::kMetalHiHatSounds;
  static constexpr dsp::HitNetworkFormat kFormat = dsp::kMetalNamerFormat;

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
