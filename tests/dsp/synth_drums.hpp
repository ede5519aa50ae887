#pragma once
// Deterministic synthetic drum sounds and patterns for the DSP tests.
#include <cstdint>
#include <vector>

#include "vdrum/dsp/parameters.hpp"

namespace vdrum::dsp::test {

struct PlacedHit {
  int64_t frame;
  DrumClass drum;
  float gain;
};

// Adds one synthetic hit (kick, snare or closed hi-hat) into out at frame.
void add_hit(std::vector<float>& out, double rate, const PlacedHit& hit, uint32_t seed);
// A simple beat: kick on 1 and 3, snare on 2 and 4, hi-hat on eighths, at bpm.
std::vector<PlacedHit> simple_beat(double rate, double bpm, int bars, int64_t start_frame);
std::vector<float> render(const std::vector<PlacedHit>& hits, double rate, int64_t frames);

}  // namespace vdrum::dsp::test
