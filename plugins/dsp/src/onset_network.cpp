#include "vdrum/dsp/onset_network.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/model_text.hpp"

namespace vdrum::dsp {
namespace {

int pow2_at_least(int v) {
  int p = 1;
  while (p < v) p <<= 1;
  return p;
}

}  // namespace

void OnsetNetwork::load(const std::string& path) { parse(read_model_file(path, "model", kMaxFileBytes), "model " + path); }

void OnsetNetwork::parse(std::string_view text, const std::string& name) {
  ModelTokens t(text, name);
  t.expect("vdrum-onset-net");
  const int version = t.integer(1, 1000);
  if (version != 1 && version != 2) t.fail("unsupported format version");
  t.expect("feature_version");
  const int feature_version = t.integer(0, 1000);
  if (!BandFrontend::supports_feature_version(feature_version)) t.fail("model was trained on other features");
  t.expect("bands");
  const int bands = t.integer(1, 4096);
  if (bands != BandFrontend::feature_count_for(feature_version)) t.fail("band count does not match the front end");
  t.expect("classes");
  if (t.integer(1, 4096) != kDrumClassCount) t.fail("class count does not match");
  t.expect("lookahead");
  // The peak picker adds one frame. The live budget (512 frames) holds 3 with the rise picker,
  // 4 on feature version 3's shorter hop; more is for offline models.
  const int lookahead = t.integer(0, kMaxLookaheadFrames);
  t.expect("floor_db");
  const double floor_db = t.number();
  if (floor_db < BandFrontend::kFloorDb || floor_db > 0.0) t.fail("floor_db must be in -120..0");
  t.expect("onset_offset_hops");
  const double offset = t.number();
  if (offset < 0.0 || offset >= 1.0) t.fail("onset_offset_hops must be in [0, 1)");
  std::array<std::array<float, kGroupCount>, 2> thr{};
  for (int m = 0; m < 2; ++m) {
    t.expect(m == 0 ? "thresholds_drum_bus" : "thresholds_full_mix");
    for (auto& v : thr[m]) {
      v = t.float_number();
      if (!(v > 0.f && v < 1.f)) t.fail("thresholds must be in (0, 1)");
    }
  }
  std::array<std::array<int, 2>, kDrumClassCount> vb{};
  t.expect("velocity_bands");
  for (auto& v : vb) {  // the short window's bands: the detector keeps their history
    v[0] = t.integer(0, BandFrontend::kBandCount - 1);
    v[1] = t.integer(v[0], BandFrontend::kBandCount - 1);
  }
  std::array<float, kDrumClassCount> min_rise{};
  min_rise.fill(kNoMinRiseDb);
  auto next = t.word();
  if (next == "min_rise_db") {  // optional: models before it have no rise gate
    for (auto& v : min_rise) {
      v = t.float_number();
      if (v < kNoMinRiseDb || v > 60.f) t.fail("min_rise_db must be in -100..60");
    }
    next = t.word();
  }
  Picker picker = Picker::Peak;
  if (next == "picker") {  // optional: models before it were peak-picked
    const auto kind = t.word();
    if (kind == "peak") picker = Picker::Peak;
    else if (kind == "rise") picker = Picker::Rise;
    else t.fail("picker must be 'peak' or 'rise', got '" + std::string(kind) + "'");
    next = t.word();
  }
  std::array<float, kDrumClassCount> class_weights{};
  class_weights.fill(1.f);
  if (next == "class_weights") {  // optional: models before it name a group's loudest class
    for (auto& v : class_weights) {
      v = t.float_number();
      if (!(v >= 0.01f && v <= 100.f)) t.fail("class_weights must be in 0.01..100");
    }
    next = t.word();
  }
  float kick_rise_lowpass_ms = 0.f;
  if (next == "kick_rise_lowpass_ms") {  // optional: models before it gate kicks on their bands
    kick_rise_lowpass_ms = t.float_number();
    if (!(kick_rise_lowpass_ms >= 10.f && kick_rise_lowpass_ms <= kMaxKickRiseLowpassMs))
      t.fail("kick_rise_lowpass_ms must be in 10..100");
    next = t.word();
  }
  // Format 2: an ensemble, "members K" and K networks; format 1: one network.
  int member_count = 1;
  if (version == 2) {
    if (next != "members") t.fail("expected 'members', got '" + std::string(next) + "'");
    member_count = t.integer(1, kMaxMembers);
    next = t.word();
  }
  std::vector<Member> members(member_count);
  int widest = bands;
  for (Member& m : members) {
    if (&m != &members.front()) next = t.word();
    if (next != "norm_mean") t.fail("expected 'norm_mean', got '" + std::string(next) + "'");
    m.norm_mean.resize(bands);
    m.norm_scale.resize(bands);
    for (auto& v : m.norm_mean) v = t.float_number();
    t.expect("norm_scale");
    for (auto& v : m.norm_scale) v = t.float_number();
    t.expect("layers");
    m.layers.resize(t.integer(1, 64));
    int width = bands;
    for (auto& l : m.layers) {
      t.expect("conv");
      l.in = t.integer(1, 4096);
      if (l.in != width) t.fail("layer input width does not match the previous layer");
      l.out = t.integer(1, 4096);
      l.kernel = t.integer(1, 64);
      l.dilation = t.integer(1, 64);
      const auto act = t.word();
      if (act == "relu") l.act = Activation::Relu;
      else if (act == "sigmoid") l.act = Activation::Sigmoid;
      else if (act == "none") l.act = Activation::None;
      else t.fail("unknown activation '" + std::string(act) + "'");
      // Each weight takes two characters at least: a truncated or lying file fails here, before
      // any allocation of its size.
      if (double(l.kernel) * l.in * l.out > double(t.remaining()) / 2) t.fail("file too short for the layer's weights");
      // File order is torch's Conv1d: [out][in][kernel]; kept as [kernel][in][out].
      l.weight.assign(size_t(l.kernel) * l.in * l.out, 0.f);
      for (int o = 0; o < l.out; ++o)
        for (int i = 0; i < l.in; ++i)
          for (int k = 0; k < l.kernel; ++k) l.weight[(size_t(k) * l.in + i) * l.out + o] = t.float_number();
      l.bias.resize(l.out);
      for (auto& v : l.bias) v = t.float_number();
      // Room for the input of the frame after: step_two() writes both before it convolves.
      l.ring = pow2_at_least((l.kernel - 1) * l.dilation + 2);
      l.history.assign(size_t(l.ring) * l.in, 0.f);
      width = l.out;
      widest = std::max(widest, width);
      m.reach += (l.kernel - 1) * l.dilation;
    }
    if (width != kDrumClassCount) t.fail("last layer must have one output per class");
    if (m.layers.back().act != Activation::Sigmoid) t.fail("last layer must be a sigmoid");
    if (lookahead > m.reach) t.fail("lookahead is longer than the network's reach");
  }
  t.expect("end");

  members_ = std::move(members);
  for (auto* buf : {&buf_a_, &buf_b_, &buf_c_, &buf_d_}) buf->assign(widest, 0.f);
  lookahead_ = lookahead;
  feature_version_ = feature_version;
  input_count_ = bands;
  floor_db_ = float(floor_db);
  onset_offset_hops_ = offset;
  thresholds_ = thr;
  velocity_bands_ = vb;
  min_rise_db_ = min_rise;
  picker_ = picker;
  class_weights_ = class_weights;
  kick_rise_lowpass_ms_ = kick_rise_lowpass_ms;
  settle_on_silence();
}

void OnsetNetwork::settle_on_silence() {
  // Histories start as the input of a silent signal, so the first frames see silence: silence
  // through the nets once per frame of their reach so every ring holds the silent steady state.
  int reach = 0;
  for (Member& m : members_) {
    for (auto& l : m.layers) {
      std::fill(l.history.begin(), l.history.end(), 0.f);
      l.pos = 0;
    }
    reach = std::max(reach, m.reach);
  }
  const std::array<float, BandFrontend::kMaxFeatureCount> silent = [] {
    std::array<float, BandFrontend::kMaxFeatureCount> a{};
    a.fill(BandFrontend::kFloorDb);
    return a;
  }();
  std::array<float, kDrumClassCount> out{};
  for (int i = 0; i <= reach; ++i) step(silent.data(), out.data());
  for (Member& m : members_)
    for (auto& l : m.layers) {
      l.silent_history = l.history;
      l.silent_pos = l.pos;
    }
}

void OnsetNetwork::reset() {
  for (Member& m : members_)
    for (auto& l : m.layers) {
      std::copy(l.silent_history.begin(), l.silent_history.end(), l.history.begin());
      l.pos = l.silent_pos;
    }
}

namespace {
// y[o0..o0+B) = bias + sum_k sum_i w[k][i][o] * x_k[i] for the frame whose input is in ring
// slot pos, the B accumulators in registers while each input is read once. Every block size
// adds in the same order, so the sums do not depend on it.
template <int B>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline void conv_block(const OnsetNetwork::Layer& l, int pos, int o0, float* __restrict y) {
  const int ring_mask = l.ring - 1;
  float acc[B];
  for (int j = 0; j < B; ++j) acc[j] = l.bias[o0 + j];
  for (int k = 0; k < l.kernel; ++k) {
    const int age = (l.kernel - 1 - k) * l.dilation;
    const float* __restrict in = l.history.data() + size_t((pos - age) & ring_mask) * l.in;
    const float* __restrict w = l.weight.data() + size_t(k) * l.in * l.out + o0;
    for (int i = 0; i < l.in; ++i) {
      const float xi = in[i];
      for (int j = 0; j < B; ++j) acc[j] += w[size_t(i) * l.out + j] * xi;
    }
  }
  for (int j = 0; j < B; ++j) y[o0 + j] = acc[j];
}

// Outputs in blocks of 48, 32, 16 and 8, then one by one: a 48-wide layer in one block of six
// AVX2 registers steps in two thirds of the time it took as 32 then 16 (bench/network_step_bench).
// Built for AVX2 too (no FMA: the same sums as SSE, so every machine computes the same hits).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void causal_conv(const OnsetNetwork::Layer& l, int pos, float* __restrict y) {
  int o0 = 0;
  for (; o0 + 48 <= l.out; o0 += 48) conv_block<48>(l, pos, o0, y);
  for (; o0 + 32 <= l.out; o0 += 32) conv_block<32>(l, pos, o0, y);
  for (; o0 + 16 <= l.out; o0 += 16) conv_block<16>(l, pos, o0, y);
  for (; o0 + 8 <= l.out; o0 += 8) conv_block<8>(l, pos, o0, y);
  for (; o0 < l.out; ++o0) conv_block<1>(l, pos, o0, y);
}

#if defined(__GNUC__) && defined(__x86_64__)
#define VDRUM_AVX2_KERNELS 1
// conv_block for two consecutive frames, the first's input in ring slot pos0, the second's in
// the next, eight outputs' sums per AVX2 register: each weight is read once for both frames (a
// frame waits on reading them: the weights do not fit in the first-level cache), each frame's
// sums added in conv_block's order (no FMA). Written out: the compiler keeps no two frames'
// plain arrays in registers. Only where the CPU has AVX2; elsewhere two frames are two
// causal_conv()s, which costs no more than this would there.
using Floats8 = float __attribute__((vector_size(32), aligned(4), may_alias));
template <int V>
__attribute__((always_inline, target("avx2"))) inline void conv_block_two_avx2(const OnsetNetwork::Layer& l, int pos0, int o0,
                                                                               float* __restrict y0, float* __restrict y1) {
  const int ring_mask = l.ring - 1;
  Floats8 a0[V], a1[V];
  const auto* bias = reinterpret_cast<const Floats8*>(l.bias.data() + o0);
  for (int v = 0; v < V; ++v) a0[v] = a1[v] = bias[v];
  for (int k = 0; k < l.kernel; ++k) {
    const int age = (l.kernel - 1 - k) * l.dilation;
    const float* __restrict in0 = l.history.data() + size_t((pos0 - age) & ring_mask) * l.in;
    const float* __restrict in1 = l.history.data() + size_t((pos0 + 1 - age) & ring_mask) * l.in;
    const float* __restrict w = l.weight.data() + size_t(k) * l.in * l.out + o0;
    for (int i = 0; i < l.in; ++i) {
      const auto* row = reinterpret_cast<const Floats8*>(w + size_t(i) * l.out);
      const float x0 = in0[i], x1 = in1[i];
      for (int v = 0; v < V; ++v) {
        const Floats8 wv = row[v];
        a0[v] += wv * x0;
        a1[v] += wv * x1;
      }
    }
  }
  for (int v = 0; v < V; ++v) {
    *reinterpret_cast<Floats8*>(y0 + o0 + 8 * v) = a0[v];
    *reinterpret_cast<Floats8*>(y1 + o0 + 8 * v) = a1[v];
  }
}
// Read when the library loads, not in the audio thread.
const bool kCpuHasAvx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
#endif
bool portable_kernels_only = false;  // OnsetNetwork::use_portable_kernels()

#if VDRUM_AVX2_KERNELS
// The outputs in blocks of 48, 32, 16 and 8, then one by one (conv_block's), as causal_conv.
__attribute__((target("avx2"), noinline)) void causal_conv_two_avx2(const OnsetNetwork::Layer& l, int pos0, float* __restrict y0,
                                                                     float* __restrict y1) {
  int o0 = 0;
  for (; o0 + 48 <= l.out; o0 += 48) conv_block_two_avx2<6>(l, pos0, o0, y0, y1);
  for (; o0 + 32 <= l.out; o0 += 32) conv_block_two_avx2<4>(l, pos0, o0, y0, y1);
  for (; o0 + 16 <= l.out; o0 += 16) conv_block_two_avx2<2>(l, pos0, o0, y0, y1);
  for (; o0 + 8 <= l.out; o0 += 8) conv_block_two_avx2<1>(l, pos0, o0, y0, y1);
  for (; o0 < l.out; ++o0) {
    conv_block<1>(l, pos0, o0, y0);
    conv_block<1>(l, pos0 + 1, o0, y1);
  }
}
#endif

void causal_conv_two(const OnsetNetwork::Layer& l, int pos0, float* __restrict y0, float* __restrict y1) {
#if VDRUM_AVX2_KERNELS
  if (kCpuHasAvx2 && !portable_kernels_only) return causal_conv_two_avx2(l, pos0, y0, y1);
#endif
  causal_conv(l, pos0, y0);
  causal_conv(l, pos0 + 1, y1);
}

void activate(const OnsetNetwork::Layer& l, float* y) {
  if (l.act == OnsetNetwork::Activation::Relu)
    for (int o = 0; o < l.out; ++o) y[o] = std::max(0.f, y[o]);
  else if (l.act == OnsetNetwork::Activation::Sigmoid)
    // A model with absurd weights can overflow to inf - inf: NaN reads as no onset.
    for (int o = 0; o < l.out; ++o) y[o] = 1.f / (1.f + std::exp(-(std::isnan(y[o]) ? -30.f : std::clamp(y[o], -30.f, 30.f))));
}
}  // namespace

void OnsetNetwork::step_member(Member& m, const float* const* bands, int count, float* const* out) {
  float* x[2] = {buf_a_.data(), buf_c_.data()};
  float* y[2] = {buf_b_.data(), buf_d_.data()};
  for (int t = 0; t < count; ++t)
    for (int i = 0; i < input_count_; ++i) x[t][i] = (std::max(bands[t][i], floor_db_) - m.norm_mean[i]) * m.norm_scale[i];
  for (auto& l : m.layers) {
    const int pos0 = l.pos;
    for (int t = 0; t < count; ++t) std::copy(x[t], x[t] + l.in, l.history.data() + size_t((pos0 + t) & (l.ring - 1)) * l.in);
    if (count == 2) causal_conv_two(l, pos0, y[0], y[1]);
    else causal_conv(l, pos0, y[0]);
    l.pos = (pos0 + count) & (l.ring - 1);
    for (int t = 0; t < count; ++t) {
      activate(l, y[t]);
      std::swap(x[t], y[t]);
    }
  }
  for (int t = 0; t < count; ++t) std::copy(x[t], x[t] + kDrumClassCount, out[t]);
}

void OnsetNetwork::step_frames(const float* const* bands, int count, float* const* out) {
  if (members_.size() == 1) return step_member(members_.front(), bands, count, out);
  std::array<std::array<float, kDrumClassCount>, 2> sum{}, one{};
  float* one_out[2] = {one[0].data(), one[1].data()};
  for (Member& m : members_) {
    step_member(m, bands, count, one_out);
    for (int t = 0; t < count; ++t)
      for (int k = 0; k < kDrumClassCount; ++k) sum[t][k] += one[t][k];
  }
  const float inv = 1.f / float(members_.size());
  for (int t = 0; t < count; ++t)
    for (int k = 0; k < kDrumClassCount; ++k) out[t][k] = sum[t][k] * inv;
}

void OnsetNetwork::step(const float* bands, float* out) { step_frames(&bands, 1, &out); }

void OnsetNetwork::use_portable_kernels(bool on) { portable_kernels_only = on; }

void OnsetNetwork::step_two(const float* bands0, const float* bands1, float* out0, float* out1) {
  const float* bands[2] = {bands0, bands1};
  float* out[2] = {out0, out1};
  step_frames(bands, 2, out);
}

}  // namespace vdrum::dsp
