#pragma once
// The plugin's URI and port layout, shared by the wrapper and the TTL generator so that
// the two cannot disagree. Control ports follow the parameter table of parameters.hpp
// in its order: global parameters, then enable_<class>, then note_<class>.
#include <cstdint>

#include "vdrum/dsp/parameters.hpp"

namespace vdrum::lv2 {

inline constexpr const char* kPluginUri = "https://github.com/vdrum/vdrum/lv2/percussion-detect";

enum Port : uint32_t {
  kPortAudioInLeft = 0,
  kPortAudioInRight = 1,  // lv2:connectionOptional: unconnected means mono
  kPortMidiOut = 2,
  kPortLatency = 3,
  kPortFirstParam = 4,
  kPortCount = kPortFirstParam + dsp::kParamCount
};

inline constexpr uint32_t param_port(int param_index) { return kPortFirstParam + uint32_t(param_index); }

}  // namespace vdrum::lv2
