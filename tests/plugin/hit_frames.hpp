#pragma once
// Hand-made front-end frames for the hit networks' tests (the metal namer, the note verifier):
// hits whose one band rings at a chosen level, and notes to put on them.
#include <cstddef>
#include <vector>

#include "hit_network_frames.hpp"
#include "song_pass.hpp"
#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/onset_network.hpp"
#include "vdrum/dsp/parameters.hpp"

namespace vdrum::transcribe::test {

inline constexpr int kBands = dsp::BandFrontend::kBandCount;

struct BandHit {
  double t;
  float band_db;
};

// Frames at the floor; at each hit, the onset's 3 frames at 0 dB in every band, then `band` at
// the hit's band_db for 93 frames.
inline std::vector<float> frames_with(const std::vector<BandHit>& hits, int band, double rate, size_t n_frames) {
  std::vector<float> f(n_frames * kBands, dsp::BandFrontend::kFloorDb);
  for (const BandHit& h : hits) {
    const auto at = size_t(hit_network_frame(h.t, rate));
    for (size_t i = at; i < at + 3; ++i)
      for (int b = 0; b < kBands; ++b) f[i * kBands + size_t(b)] = 0.f;
    for (size_t i = at + 3; i < at + 96; ++i) f[i * kBands + size_t(band)] = h.band_db;
  }
  return f;
}

// A note of class `cls` at t, with the table's default note number.
inline Candidate note_at(double t, dsp::DrumClass cls) {
  Candidate c;
  c.note.time_s = t;
  c.note.note = dsp::kDrumClasses[size_t(cls)].default_note;
  c.drum_class = int(cls);
  c.group = dsp::group_of(cls);
  return c;
}

}  // namespace vdrum::transcribe::test
