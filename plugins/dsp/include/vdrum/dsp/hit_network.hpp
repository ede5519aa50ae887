#pragma once
// A small dense network that hears a note's onset and the frames around it: the front end's bands
// (feature version 1) averaged over bins of time around the onset, less the loudest band of the
// bin that holds it, then ReLU layers and one sigmoid per output. The onset networks hear at most
// 70 ms of a hit; these hear 280 ms of it: the metal namer (metal_namer.hpp) and the note verifier
// (note_verifier.hpp), which vdrum-transcribe runs over the whole song and the detector's Render
// look-ahead on each of its notes. One file format ("MAGIC 1", its bins, bands, norms and layers:
// plugins/dsp/model/README.md), each with its own first word and outputs.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vdrum::dsp {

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
  const HitNetworkFormat& format() const { return format_; }
  int bands() const { return bands_; }
  // The frames the bins read, relative to the onset's: [first, last).
  std::pair<int, int> reach() const;
  // Floats of scratch that hear() needs.
  size_t scratch_size() const { return 2 * max_width_; }

  // The outputs for a note whose onset lies in frame `onset_frame`. frame_at(f) gives frame f's
  // bands() values, or nullptr where there is none (it counts as the floor). A file whose sums
  // overflow (finite weights, inf - inf) gives 0, not NaN. No allocation: for the audio thread.
  template <class FrameAt>
  void hear(FrameAt&& frame_at, int64_t onset_frame, float* scratch, float* out) const {
    const size_t bands = size_t(bands_);
    for (size_t b = 0; b < bins_.size(); ++b) {
      const auto [first, last] = bins_[b];
      float* row = scratch + b * bands;
      std::fill(row, row + bands, 0.f);
      for (int64_t f = onset_frame + first; f < onset_frame + last; ++f) {
        const float* frame = frame_at(f);
        if (!frame) {
          for (size_t k = 0; k < bands; ++k) row[k] += floor_db_;
          continue;
        }
        for (size_t k = 0; k < bands; ++k) row[k] += std::max(frame[k], floor_db_);
      }
      for (size_t k = 0; k < bands; ++k) row[k] /= float(last - first);
    }
    forward(scratch, out);
  }
  // The same over n_frames frames of bands() values in a row (the frames of a whole recording).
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
  // scratch holds the bins' mean bands; the layers run in it, the outputs go to out.
  void forward(float* scratch, float* out) const;

  HitNetworkFormat format_;
  std::vector<std::pair<int, int>> bins_;  // [first, last) frames relative to the onset's
  size_t onset_bin_ = 0;                   // the bin that holds the onset's frame
  int bands_ = 0;
  float floor_db_ = -120.f;
  std::vector<float> norm_mean_, norm_scale_;
  std::vector<Dense> layers_;
  size_t max_width_ = 0;  // of the input and every layer
};

}  // namespace vdrum::dsp
