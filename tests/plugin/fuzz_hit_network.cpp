// libFuzzer entry: any text is a hit network (a metal namer, a note verifier) or a
// std::runtime_error, and one that parses gives five finite outputs in [0, 1] for any onset
// frame, inside the frames or not.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "metal_namer.hpp"
#include "note_verifier.hpp"

namespace {
template <typename Net, typename Hear>
void check(std::string_view text, Hear hear) {
  Net net;
  try {
    net.parse(text, "fuzz");
  } catch (const std::runtime_error&) {
    return;
  }
  if (!net.loaded()) std::abort();
  const size_t n_frames = 40, bands = size_t(net.bands());
  std::vector<float> frames(n_frames * bands);
  for (size_t i = 0; i < frames.size(); ++i) frames[i] = -float((i * 7) % 130);
  for (const int64_t onset : {int64_t(-2000), int64_t(0), int64_t(20), int64_t(39), int64_t(5000)})
    for (const float p : hear(net, frames.data(), n_frames, onset))
      if (!(p >= 0.f && p <= 1.f)) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vdrum::transcribe;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check<MetalNamer>(text, [](const MetalNamer& n, const float* f, size_t nf, int64_t o) { return n.name(f, nf, o); });
  check<NoteVerifier>(text, [](const NoteVerifier& n, const float* f, size_t nf, int64_t o) { return n.hear(f, nf, o); });
  return 0;
}
