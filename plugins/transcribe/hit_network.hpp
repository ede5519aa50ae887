#pragma once
// A small dense network that hears 280 ms around a note's onset: the front end's bands (feature
// version 1) averaged over bins of time around the onset, less the loudest band of the bin that
// holds it, then ReLU layers and one sigmoid per output. The onset networks hear at most 70 ms of
// a hit; offline the whole song is there, so vdrum-transcribe asks these about each note it wrote.
// The metal namer (metal_namer.hpp) and the note verifier (note_verifier.hpp) are two of them:
// one file format ("MAGIC 1", its bins, bands, norms and layers: plugins/dsp/model/README.md),
// each with its own first word and outputs.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vdrum::transcribe {

struct HitNetworkFormat {
  std::string_view what;          // in errors: "metal namer"
  std::string_view magic;         // the file's first word: "vdrum-metal-namer"
  std::string_view outputs_word;  // the word before the output count: "sounds"
  std::string_view output_name;   // one of them, in errors: "sound"
  int outputs = 0;
};

class HitNetwork {
 public:
  static constexpr long long kMaxFileBytes = 16ll << 20;
  static constexpr int kMaxBins = 32;
  static constexpr int kMaxBinFrames = 1024;  // reach of a bin from the onset, in frames

  explicit HitNetwork(HitNetworkFormat format) : format_(format) {}

  // Throws std::runtime_error("WHAT FILE: line N: what") on any problem.
  void load(const std::string& path);
  void parse(std::string_view text, const std::string& name);
  bool loaded() const { return !layers_.empty(); }
  int bands() const { return bands_; }

  // The sigmoids for a note whose onset lies in frame `onset_frame` of `frames` (n_frames frames
  // of bands() values, BandFrontend feature version 1). Frames outside the recording count as
  // the floor. A file whose sums overflow (finite weights, inf - inf) gives 0, not NaN.
  std::vector<float> run(const float* frames, size_t n_frames, int64_t onset_frame) const;
  // The same, for a format of N outputs (parse() has checked the count).
  template <size_t N>
  std::array<float, N> run_fixed(const float* frames, size_t n_frames, int64_t onset_frame) const {
    const std::vector<float> p = run(frames, n_frames, onset_frame);
    std::array<float, N> out{};
    std::copy_n(p.begin(), std::min(N, p.size()), out.begin());
    return out;
  }

 private:
  struct Dense {
    int in = 0, out = 0;
    bool relu = false;           // else the last layer's sigmoid
    std::vector<float> weight;   // [in][out]
    std::vector<float> bias;
  };
  HitNetworkFormat format_;
  std::vector<std::pair<int, int>> bins_;  // [first, last) frames relative to the onset's
  size_t onset_bin_ = 0;                   // the bin that holds the onset's frame
  int bands_ = 0;
  float floor_db_ = -120.f;
  std::vector<float> norm_mean_, norm_scale_;
  std::vector<Dense> layers_;
};

// The frame of the front end's (feature version 1) that holds a note at time_s.
int64_t hit_network_frame(double time_s, double sample_rate);

// The front end's frames (feature version 1) of a whole recording, mono: what the networks read.
std::vector<float> hit_network_frames(const std::vector<float>& mono, double sample_rate);

}  // namespace vdrum::transcribe
