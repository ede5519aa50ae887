#pragma once
// A small causal convolutional network over BandFrontend frames, run one frame at a time, or
// an ensemble of such networks (trained alike from other seeds) whose activations are averaged.
// Output k at step t is the onset activation of class k for frame t - lookahead_frames().
// The weights come from a text file written by scripts/train/export_model.py; its format
// is described in plugins/dsp/model/README.md. load() allocates; step() never does.
#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "vdrum/dsp/parameters.hpp"

namespace vdrum::dsp {

// Drums that sound alike enough to share one onset decision: the network's activations of
// a group are joined (1 - prod(1 - p)) and peak-picked together, and the group's most
// active class names the hit. Kick, snare, hi-hats, toms, cymbals.
inline constexpr int kGroupCount = 5;
struct DrumGroup {
  int first, count;  // a run of DrumClass values
};
inline constexpr std::array<DrumGroup, kGroupCount> kDrumGroups{{{0, 1}, {1, 1}, {2, 3}, {5, 3}, {8, 2}}};
constexpr int group_of(DrumClass drum) {
  for (int g = 0; g < kGroupCount; ++g)
    if (int(drum) >= kDrumGroups[size_t(g)].first && int(drum) < kDrumGroups[size_t(g)].first + kDrumGroups[size_t(g)].count) return g;
  return 0;
}

// Weights on cache-line boundaries: a row of 48 outputs is then three whole lines, and no
// load of eight of them straddles two.
template <typename T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  CacheLineAllocator() = default;
  template <typename U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, size_t) { ::operator delete(p, kAlign); }
  template <typename U>
  bool operator==(const CacheLineAllocator<U>&) const { return true; }
};

class OnsetNetwork {
 public:
  enum class Activation : uint8_t { None, Relu, Sigmoid };
  // How the detector picks a hit from a group's activation. Peak: a local peak over the
  // threshold, which needs the frame after it (one hop of latency). Rise: where the activation
  // reaches the threshold, or rises above it again after falling, with no frame after; a live
  // model spends that hop on its look-ahead instead.
  enum class Picker : uint8_t { Peak, Rise };
  struct Layer {
    int in = 0, out = 0, kernel = 1, dilation = 1;
    Activation act = Activation::None;
    std::vector<float, CacheLineAllocator<float>> weight;  // [kernel][in][out], kernel 0 the oldest frame
    std::vector<float> bias;    // [out]
    std::vector<float> history; // ring of inputs: [ring][in]
    int ring = 1, pos = 0;      // ring size (power of two), next write slot
    std::vector<float> silent_history;  // the ring after a long silence, which reset() restores
    int silent_pos = 0;
  };

  // One network of the ensemble: its input normalisation and its layers.
  struct Member {
    std::vector<float> norm_mean, norm_scale;
    std::vector<Layer> layers;
    int reach = 0;  // frames of input before the newest that its output depends on
  };
  static constexpr int kMaxMembers = 8;

  // Frames a model may look ahead of its output. The live plugin's models look 2 ahead (latency
  // 4 hops, 512 frames at 44.1 kHz); offline models (vdrum-transcribe) see more of a hit's decay.
  static constexpr int kMaxLookaheadFrames = 24;

  // Throws std::runtime_error("model FILE: line N: what") on any problem.
  void load(const std::string& path);
  static constexpr long long kMaxFileBytes = 64ll << 20;  // the shipped models are about 1 MB
  void parse(std::string_view text, const std::string& name = "model");
  bool loaded() const { return !members_.empty(); }
  // As after a long silence; copies a state computed at load, so it costs no network steps.
  void reset();

  // bands: input_count() values (BandFrontend::features()); out: kDrumClassCount activations in [0, 1].
  void step(const float* bands, float* out);
  // Two steps at once, frame 0 then frame 1: what two calls of step() give, bit for bit, in less
  // time, since each weight is read once for both.
  void step_two(const float* bands0, const float* bands1, float* out0, float* out1);
  // step_two() runs a kernel written for AVX2 where the CPU has it, and two single steps'
  // convolutions elsewhere; this makes it do the latter everywhere (the tests check that both
  // give step()'s sums). Not while a step runs.
  static void use_portable_kernels(bool on);

  int lookahead_frames() const { return lookahead_; }
  // The BandFrontend features it was trained on (BandFrontend::init's feature_version).
  int feature_version() const { return feature_version_; }
  int input_count() const { return input_count_; }
  float threshold(int group, bool full_mix) const { return thresholds_[full_mix ? 1 : 0][group]; }
  std::array<int, 2> velocity_bands(int cls) const { return velocity_bands_[cls]; }
  // A hit of this class must raise the energy of its velocity bands by at least this much
  // over the frames before it; kNoMinRiseDb or less: no such condition.
  static constexpr float kNoMinRiseDb = -100.f;
  float min_rise_db(int cls) const { return min_rise_db_[cls]; }
  double onset_offset_hops() const { return onset_offset_hops_; }
  Picker picker() const { return picker_; }
  // A hit of a group is named the class whose activation times its weight is largest: where a
  // network leans towards one class of a group on unseen kits (closed hi-hats over pedal ones),
  // its weight corrects the lean.
  float class_weight(int cls) const { return class_weights_[cls]; }
  // Where above 0, the kick's rise gate reads the input's low-passed peak (the kick's velocity,
  // lowpass_peak.hpp) over the onset against its peak over this many ms before it, instead of
  // the velocity bands: two 86 Hz bins swing by more than 3 dB in steady noise, a peak over
  // tens of ms does not.
  static constexpr float kMaxKickRiseLowpassMs = 100.f;
  float kick_rise_lowpass_ms() const { return kick_rise_lowpass_ms_; }
  int member_count() const { return int(members_.size()); }

 private:
  // count (1 or 2) consecutive frames.
  void step_member(Member& m, const float* const* bands, int count, float* const* out);
  void step_frames(const float* const* bands, int count, float* const* out);
  void settle_on_silence();

  std::vector<Member> members_;
  std::vector<float> buf_a_, buf_b_, buf_c_, buf_d_;
  int lookahead_ = 0;
  int feature_version_ = 1;
  int input_count_ = 0;
  float floor_db_ = -120.f;  // band energies below are raised to it before the net
  double onset_offset_hops_ = 0.5;
  Picker picker_ = Picker::Peak;
  std::array<std::array<float, kGroupCount>, 2> thresholds_{};
  std::array<std::array<int, 2>, kDrumClassCount> velocity_bands_{};
  std::array<float, kDrumClassCount> min_rise_db_{};
  std::array<float, kDrumClassCount> class_weights_{};
  float kick_rise_lowpass_ms_ = 0.f;
};

}  // namespace vdrum::dsp
