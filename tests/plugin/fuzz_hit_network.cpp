// libFuzzer entry: any text is a metal namer or a std::runtime_error, and a namer that parses
// gives five finite outputs in [0, 1] for any onset frame, inside the frames or not.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "metal_namer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vdrum::transcribe::MetalNamer namer;
  try {
    namer.parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (!namer.loaded()) std::abort();
  const size_t n_frames = 40, bands = size_t(namer.bands());
  std::vector<float> frames(n_frames * bands);
  for (size_t i = 0; i < frames.size(); ++i) frames[i] = -float((i * 7) % 130);
  for (const int64_t onset : {int64_t(-2000), int64_t(0), int64_t(20), int64_t(39), int64_t(5000)})
    for (const float p : namer.name(frames.data(), n_frames, onset))
      if (!(p >= 0.f && p <= 1.f)) std::abort();
  return 0;
}
