#pragma once
// Running a PercussionDetector over a whole recording in the DSP tests: its hits at absolute
// frames, with any block sizes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "audio_file.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

namespace vdrum::dsp::test {

struct AbsHit {
  int64_t frame;
  DrumClass drum;
  uint8_t note, velocity;
  bool operator==(const AbsHit& o) const { return std::tie(frame, drum, note, velocity) == std::tie(o.frame, o.drum, o.note, o.velocity); }
};

// Runs the detector over mono audio with block sizes from next_block(), stereo copies.
template <typename NextBlock>
std::vector<AbsHit> run(PercussionDetector& det, const std::vector<float>& audio, NextBlock next_block) {
  std::vector<AbsHit> out;
  std::vector<DrumHit> hits(512);
  size_t pos = 0;
  while (pos < audio.size()) {
    const uint32_t n = uint32_t(std::min<size_t>(next_block(), audio.size() - pos));
    const float* in[2] = {audio.data() + pos, audio.data() + pos};
    const uint32_t got = det.process(in, 2, n, hits.data(), uint32_t(hits.size()));
    for (uint32_t i = 0; i < got; ++i) {
      REQUIRE(hits[i].frame < n);
      out.push_back({int64_t(pos + hits[i].frame), hits[i].drum, hits[i].note, hits[i].velocity});
    }
    pos += n;
  }
  return out;
}
inline std::vector<AbsHit> run_fixed(PercussionDetector& det, const std::vector<float>& audio, uint32_t block) {
  return run(det, audio, [block] { return block; });
}

// Blocks of 1, 64, 1000 and 8192 frames, and of random sizes up to 8192, each from a reset, give
// `expected`.
inline void check_any_block_size(PercussionDetector& det, const std::vector<float>& audio, const std::vector<AbsHit>& expected,
                                 unsigned seed) {
  for (const uint32_t block : {1u, 64u, 1000u, 8192u}) {
    CAPTURE(block);
    det.reset();
    CHECK(run_fixed(det, audio, block) == expected);
  }
  det.reset();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> sizes(1, 8192);
  CHECK(run(det, audio, [&] { return sizes(rng); }) == expected);
}

// A copy of the model file at `path` with `edit` applied to its text, in the temporary directory.
template <typename Edit>
std::string edited_model(const std::string& path, const std::string& file_name, Edit edit) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  edit(text);
  const std::string out = (std::filesystem::temp_directory_path() / file_name).string();
  std::ofstream(out) << text;
  return out;
}

// The file's channels averaged: what the detector hears of a stereo file.
inline std::vector<float> mono_of(const tools::AudioFile& file) {
  std::vector<float> mono(file.frames(), 0.f);
  for (const auto& ch : file.channels)
    for (size_t i = 0; i < mono.size(); ++i) mono[i] += ch[i] / float(file.channels.size());
  return mono;
}

}  // namespace vdrum::dsp::test
