// libFuzzer entry: a kit file's geometry drives the IK, so a kit that parses is also solved
// with the default poses (seconds an input in the fuzz build: few executions, deep ones).
// The same seeds as fuzz_kit (tests/fuzz/corpus/kit); odd first bytes are left to fuzz_kit.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "vdrum/animation/poses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || data[0] % 2 != 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const vdrum::anim::Kit kit = vdrum::anim::parse_kit(text, "fuzz.toml");
    static const vdrum::anim::PoseData poses = vdrum::anim::load_poses(vdrum::anim::default_poses_path());
    (void)vdrum::anim::solve_poses(kit, poses);
  } catch (const vdrum::anim::DataError&) {
  }
  return 0;
}
