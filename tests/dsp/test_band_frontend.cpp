#include <catch2/catch.hpp>

#include <cmath>

#include "vdrum/dsp/band_frontend.hpp"

using vdrum::dsp::BandFrontend;

TEST_CASE("front end: one frame per hop, a sine lights its own band", "[dsp]") {
  for (double rate : {22050.0, 44100.0, 96000.0}) {
    BandFrontend fe;
    fe.init(rate);
    int frames = 0;
    for (int i = 0; i < int(rate); ++i)
      if (fe.push(0.5f * float(std::sin(2 * M_PI * 1000.0 * i / rate)))) ++frames;
    CHECK(frames == int(rate) / int(fe.hop_frames()));
    int loudest = 0;
    for (int b = 1; b < BandFrontend::kBandCount; ++b)
      if (fe.bands_db()[b] > fe.bands_db()[loudest]) loudest = b;
    CHECK(std::abs(fe.band_centre_hz(loudest) - 1000.0) < 150.0);
    CHECK(fe.level_db() == Approx(20 * std::log10(0.5 / std::sqrt(2.0))).margin(0.5));
  }
}

TEST_CASE("front end: silence sits at the floor", "[dsp]") {
  BandFrontend fe;
  fe.init(44100);
  for (int i = 0; i < 4096; ++i) fe.push(0.f);
  for (int b = 0; b < BandFrontend::kBandCount; ++b) CHECK(fe.bands_db()[b] <= -110.f);
}
