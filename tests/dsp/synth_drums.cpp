#include "synth_drums.hpp"

#include <cmath>

namespace vdrum::dsp::test {
namespace {
struct Lcg {
  uint32_t s;
  float next() {
    s = s * 1664525u + 1013904223u;
    return float(s >> 8) / float(1u << 24) * 2.f - 1.f;
  }
};
}  // namespace

void add_hit(std::vector<float>& out, double rate, const PlacedHit& hit, uint32_t seed) {
  Lcg rng{seed * 2654435761u + 1u};
  const int64_t len = int64_t(0.3 * rate);
  double phase = 0.0;
  float prev_noise = 0.f;
  for (int64_t i = 0; i < len && hit.frame + i < int64_t(out.size()); ++i) {
    if (hit.frame + i < 0) continue;
    const double t = double(i) / rate;
    float v = 0.f;
    const float noise = rng.next();
    switch (hit.drum) {
      case DrumClass::Kick: {
        const double f = 50.0 + 100.0 * std::exp(-t / 0.02);
        phase += 2.0 * M_PI * f / rate;
        v = float(std::sin(phase) * std::exp(-t / 0.12)) * 0.9f;
        break;
      }
      case DrumClass::Snare: {
        phase += 2.0 * M_PI * 190.0 / rate;
        v = float(0.5 * std::sin(phase) * std::exp(-t / 0.05) + 0.5 * noise * std::exp(-t / 0.08));
        break;
      }
      default: {  // closed hi-hat: high-passed noise, short
        v = float((noise - prev_noise) * 0.35 * std::exp(-t / 0.03));
        break;
      }
    }
    prev_noise = noise;
    out[size_t(hit.frame + i)] += v * hit.gain;
  }
}

std::vector<PlacedHit> simple_beat(double rate, double bpm, int bars, int64_t start_frame) {
  std::vector<PlacedHit> hits;
  const double eighth = 60.0 / bpm / 2.0 * rate;
  for (int e = 0; e < bars * 8; ++e) {
    const int64_t f = start_frame + int64_t(std::lround(e * eighth));
    if (e % 4 == 0) hits.push_back({f, DrumClass::Kick, 0.9f});
    if (e % 4 == 2) hits.push_back({f, DrumClass::Snare, 0.8f});
    hits.push_back({f, DrumClass::HiHatClosed, 0.5f});
  }
  return hits;
}

std::vector<float> render(const std::vector<PlacedHit>& hits, double rate, int64_t frames) {
  std::vector<float> out(size_t(frames), 0.f);
  uint32_t seed = 1;
  for (const auto& h : hits) add_hit(out, rate, h, seed++);
  return out;
}

}  // namespace vdrum::dsp::test
