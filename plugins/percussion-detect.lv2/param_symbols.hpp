#pragma once
// Names of the parameters of parameters.hpp by index: the table entry and the symbol a
// user types (LV2 port symbol, vdrum-transcribe --param): sensitivity, enable_kick, note_kick.
// (Belongs next to the table in parameters.hpp; kept here until it moves there.)
#include <optional>
#include <string>
#include <string_view>

#include "vdrum/dsp/parameters.hpp"

namespace vdrum::dsp {

// The table entry of a parameter index, and the port symbol made from it.
inline constexpr ParamInfo param_info(int index) {
  if (index < kGlobalParamCount) return kGlobalParams[index];
  if (index < kGlobalParamCount + kDrumClassCount) return enable_param(index - kGlobalParamCount);
  return note_param(index - kGlobalParamCount - kDrumClassCount);
}
inline std::string param_symbol(int index) {
  const std::string base(param_info(index).symbol);
  if (index < kGlobalParamCount) return base;
  if (index < kGlobalParamCount + kDrumClassCount) return "enable_" + base;
  return "note_" + base;
}

// What a host shows: "Sensitivity", "Kick: detect", "Kick: note".
inline std::string param_display_name(int index) {
  const std::string base(param_info(index).name);
  if (index < kGlobalParamCount) return base;
  if (index < kGlobalParamCount + kDrumClassCount) return base + ": detect";
  return base + ": note";
}

inline std::optional<int> param_index_of(std::string_view symbol) {
  for (int i = 0; i < kParamCount; ++i)
    if (param_symbol(i) == symbol) return i;
  return std::nullopt;
}

}  // namespace vdrum::dsp
