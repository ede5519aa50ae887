#include "hit_network_frames.hpp"

#include <cmath>

#include "vdrum/dsp/band_frontend.hpp"

namespace vdrum::transcribe {

int64_t hit_network_frame(double time_s, double sample_rate) {
  const double hop = dsp::BandFrontend::hop_frames_for(sample_rate, dsp::BandFrontend::kFeatureVersion);
  return int64_t(std::floor(std::round(time_s * sample_rate) / hop));
}

std::vector<float> hit_network_frames(const std::vector<float>& mono, double sample_rate) {
  dsp::BandFrontend fe;
  fe.init(sample_rate, dsp::BandFrontend::kFeatureVersion);
  const auto bands = size_t(fe.feature_count());
  std::vector<float> frames;
  frames.reserve(mono.size() / fe.hop_frames() * bands + bands);
  for (const float x : mono)
    if (fe.push(std::isfinite(x) ? x : 0.f)) frames.insert(frames.end(), fe.features(), fe.features() + bands);
  return frames;
}

}  // namespace vdrum::transcribe
