// libFuzzer entry: any text is a model or a std::runtime_error, and a model that parses
// gives finite activations in [0, 1] for any finite input.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/onset_network.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vdrum::dsp::OnsetNetwork net;
  try {
    net.parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (!net.loaded()) std::abort();
  std::vector<float> bands(size_t(net.input_count()));
  float out[vdrum::dsp::kDrumClassCount];
  for (int t = 0; t < 8; ++t) {
    for (size_t b = 0; b < bands.size(); ++b) bands[b] = t % 2 ? -120.f : -float((b * 7 + t) % 90);
    net.step(bands.data(), out);
    for (float v : out)
      if (!(v >= 0.f && v <= 1.f)) std::abort();
  }
  for (int c = 0; c < vdrum::dsp::kDrumClassCount; ++c)
    if (!(net.min_rise_db(c) >= vdrum::dsp::OnsetNetwork::kNoMinRiseDb && net.min_rise_db(c) <= 60.f)) std::abort();
  return 0;
}
