// libFuzzer entry: the kit and pose parsers take any bytes; they either parse or throw DataError.
// The first byte picks the parser (even: kit, odd: poses). Parsing only, so that the parsers get
// many executions a second; fuzz_kit_solve.cpp also solves what parses.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vdrum/animation/poses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (data[0] % 2 == 0) (void)vdrum::anim::parse_kit(text, "fuzz.toml");
    else (void)vdrum::anim::parse_poses(text, "fuzz.toml");
  } catch (const vdrum::anim::DataError&) {
  }
  return 0;
}
