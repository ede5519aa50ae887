#pragma once
// The frames vdrum-transcribe's hit networks (vdrum/dsp/hit_network.hpp) read: the front end's
// (feature version 1), computed over the whole recording.
#include <cstdint>
#include <vector>

namespace vdrum::transcribe {

// The frame of the front end's (feature version 1) that holds a note at time_s.
int64_t hit_network_frame(double time_s, double sample_rate);

// The front end's frames (feature version 1) of a whole recording, mono: what the networks read.
std::vector<float> hit_network_frames(const std::vector<float>& mono, double sample_rate);

}  // namespace vdrum::transcribe
