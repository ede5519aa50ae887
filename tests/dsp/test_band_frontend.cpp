#include <catch2/catch.hpp>

#include <algorithm>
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

namespace {
// Where a sine peaks among bands first..first+count-1 of the features, and how far it stands
// above the bands two away.
struct SinePeak {
  int band;
  float contrast_db;
};
SinePeak sine_peak(BandFrontend& fe, double hz, int first, int count, double rate = 44100.0) {
  fe.reset();
  for (int i = 0; i < int(rate); ++i) fe.push(0.5f * float(std::sin(2 * M_PI * hz * i / rate)));
  const float* db = fe.features() + first;
  int loudest = 0;
  for (int b = 1; b < count; ++b)
    if (db[b] > db[loudest]) loudest = b;
  const float side = std::max(loudest >= 2 ? db[loudest - 2] : BandFrontend::kFloorDb,
                              loudest + 2 < count ? db[loudest + 2] : BandFrontend::kFloorDb);
  return {first + loudest, db[loudest] - side};
}
}  // namespace

TEST_CASE("front end: feature version 2 adds long-window bands that resolve the low pitches", "[dsp]") {
  for (double rate : {22050.0, 44100.0, 48000.0, 96000.0, 192000.0}) {
  INFO(rate << " Hz");
  BandFrontend v1, v2;
  v1.init(rate, 1);
  v2.init(rate, BandFrontend::kLongWindowFeatureVersion);
  CHECK(v1.feature_count() == BandFrontend::kBandCount);
  CHECK(v2.feature_count() == BandFrontend::kBandCount + BandFrontend::kLongWindowBandCount);
  const int first = BandFrontend::kBandCount, count = BandFrontend::kLongWindowBandCount;
  CHECK(v2.band_centre_hz(first) < 60.0);
  CHECK(v2.band_centre_hz(first + count - 1) < BandFrontend::kLongWindowHighestHz);
  // A kick's, a floor tom's, a mid tom's, a snare's fundamental.
  for (double hz : {55.0, 90.0, 140.0, 200.0}) {
    INFO(hz << " Hz");
    const SinePeak longw = sine_peak(v2, hz, first, count, rate), shortw = sine_peak(v1, hz, 0, BandFrontend::kBandCount, rate);
    int nearest = first;
    for (int b = first; b < first + count; ++b)
      if (std::abs(v2.band_centre_hz(b) - hz) < std::abs(v2.band_centre_hz(nearest) - hz)) nearest = b;
    CHECK(std::abs(longw.band - nearest) <= 1);
    CHECK(longw.contrast_db > 12.f);
    CHECK(longw.contrast_db > shortw.contrast_db + 6.f);
  }
  }
}

namespace {
// The loudest long-window band after a second of a sine of amplitude 0.5.
float loudest_long_band_db(double rate, double hz) {
  BandFrontend fe;
  fe.init(rate, BandFrontend::kLongWindowFeatureVersion);
  for (int i = 0; i < int(rate); ++i) fe.push(0.5f * float(std::sin(2 * M_PI * hz * i / rate)));
  float loudest = BandFrontend::kFloorDb;
  for (int b = BandFrontend::kBandCount; b < fe.feature_count(); ++b) loudest = std::max(loudest, fe.features()[b]);
  return loudest;
}
}  // namespace

TEST_CASE("front end: the long window reads a decimated signal, at the same level and without aliases", "[dsp]") {
  const float reference = loudest_long_band_db(44100, 200.0);
  CHECK(reference > -20.f);
  for (double rate : {22050.0, 44100.0, 48000.0, 96000.0, 192000.0}) {
    INFO(rate << " Hz");
    // The same tone reads the same at every rate.
    CHECK(loudest_long_band_db(rate, 200.0) == Approx(reference).margin(1.0));
    // The decimated rate (at least kLongWindowMinRateHz): a tone 500 Hz below it would fold onto
    // the 500 Hz band without the low-pass.
    const double low_rate = rate / BandFrontend::long_window_decimation_for(rate);
    CHECK(low_rate >= BandFrontend::kLongWindowMinRateHz);
    CHECK(loudest_long_band_db(rate, low_rate - 500.0) < loudest_long_band_db(rate, 500.0) - 60.f);
  }
}

TEST_CASE("front end: feature version 2 begins with version 1's bands, unchanged", "[dsp]") {
  BandFrontend v1, v2;
  v1.init(48000, 1);
  v2.init(48000, 2);
  uint32_t seed = 7;
  int frames = 0;
  float loudest_long = BandFrontend::kFloorDb;
  for (int i = 0; i < 48000; ++i) {
    seed = seed * 1664525u + 1013904223u;
    const float x = (float(seed >> 8) / float(1 << 24) - 0.5f) * (i % 9000 < 400 ? 1.f : 0.05f);
    const bool a = v1.push(x), b = v2.push(x);
    REQUIRE(a == b);
    if (!a) continue;
    ++frames;
    REQUIRE(v1.level_db() == v2.level_db());
    for (int band = 0; band < BandFrontend::kBandCount; ++band) REQUIRE(v1.features()[band] == v2.features()[band]);
    for (int band = BandFrontend::kBandCount; band < v2.feature_count(); ++band)
      loudest_long = std::max(loudest_long, v2.features()[band]);
  }
  CHECK(frames == 48000 / int(v1.hop_frames()));
  CHECK(loudest_long > -40.f);  // the long-window bands hear the noise bursts
}
TEST_CASE("front end: an unknown feature version is refused", "[dsp]") {
  BandFrontend fe;
  CHECK_THROWS(fe.init(44100, BandFrontend::kShortHopFeatureVersion + 1));
  CHECK_THROWS(fe.init(44100, 0));
}

TEST_CASE("front end: feature version 3 is version 1's bands at a shorter hop", "[dsp]") {
  for (double rate : {22050.0, 44100.0, 96000.0}) {
    INFO(rate << " Hz");
    BandFrontend v1, v3;
    v1.init(rate, 1);
    v3.init(rate, BandFrontend::kShortHopFeatureVersion);
    CHECK(v3.feature_count() == BandFrontend::kBandCount);
    CHECK(v3.hop_frames() == BandFrontend::hop_frames_for(rate, BandFrontend::kShortHopFeatureVersion));
    CHECK(v3.hop_frames() < v1.hop_frames());
    CHECK(v3.window_frames() == v1.window_frames());
    // Whenever both finish a frame on the same sample, they read the same window: equal bands.
    uint32_t seed = 1, same = 0, frames3 = 0;
    for (int i = 0; i < int(rate); ++i) {
      seed = seed * 1664525u + 1013904223u;
      const float x = float(seed >> 8) / float(1 << 24) - 0.5f;
      const bool a = v1.push(x), b = v3.push(x);
      frames3 += b;
      if (a && b) {
        ++same;
        for (int k = 0; k < BandFrontend::kBandCount; ++k) REQUIRE(v3.bands_db()[k] == v1.bands_db()[k]);
      }
    }
    CHECK(frames3 == uint32_t(rate) / v3.hop_frames());
    CHECK(same >= 5);
  }
}

TEST_CASE("front end: the short window taken from a donor that heard the same input gives the same features, bit for bit", "[dsp]") {
  // A version 1 donor, a version 2 front end that takes from it and one that computes alone,
  // fed the same noise bursts in blocks of 1..3000 samples, the donor first in each block.
  BandFrontend donor, taker, alone;
  donor.init(44100, 1);
  taker.init(44100, 2);
  alone.init(44100, 2);
  uint32_t seed = 11;
  auto sample = [&](int i) {
    seed = seed * 1664525u + 1013904223u;
    return (float(seed >> 8) / float(1 << 24) - 0.5f) * (i % 7000 < 300 ? 1.f : 0.02f);
  };
  constexpr int kSamples = 3 * 44100;
  std::vector<float> input(kSamples);
  for (int i = 0; i < kSamples; ++i) input[size_t(i)] = sample(i);
  // The donor is reset once mid-stream on the hop grid, so that its next windows hold the zeros
  // of the reset where the others' hold the input, and later hears the input at half the gain:
  // neither may change a feature.
  const int reset_at = 345 * 128, quieter_from = 2 * 44100;
  int frames = 0, differing = 0;
  uint64_t taken_before_reset = 0, taken_at_quieter = 0;
  uint32_t block_seed = 5;
  for (int pos = 0; pos < kSamples;) {
    block_seed = block_seed * 1664525u + 1013904223u;
    const int n = std::min<int>(kSamples - pos, 1 + int(block_seed >> 8) % 3000);
    for (int i = pos; i < pos + n; ++i) {
      if (i == reset_at) donor.reset();
      donor.push(i >= quieter_from ? 0.5f * input[size_t(i)] : input[size_t(i)]);
    }
    for (int i = pos; i < pos + n; ++i) {
      if (i == reset_at) taken_before_reset = taker.short_windows_taken();
      if (i == quieter_from) taken_at_quieter = taker.short_windows_taken();
      const bool a = taker.push(input[size_t(i)], &donor), b = alone.push(input[size_t(i)]);
      REQUIRE(a == b);
      if (!a) continue;
      ++frames;
      differing += taker.level_db() != alone.level_db();
      for (int band = 0; band < alone.feature_count(); ++band) differing += taker.features()[band] != alone.features()[band];
    }
    pos += n;
  }
  CHECK(differing == 0);
  // All frames but the first window's (3 of 128 frames), before and after the reset.
  CHECK(taken_before_reset == 345 - 3);
  CHECK(taken_at_quieter == taken_before_reset + (quieter_from / 128 - 345) - 3);
  CHECK(taker.short_windows_taken() == taken_at_quieter);  // a donor that hears another input gives nothing
  CHECK(frames == kSamples / 128);
}
