#include "vdrum/dsp/hit_network.hpp"

#include <algorithm>
#include <cmath>

#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/model_text.hpp"

namespace vdrum::dsp {

void HitNetwork::load(const std::string& path) {
  const std::string what(format_.what);
  parse(read_model_file(path, what, kMaxFileBytes), what + " " + path);
}

void HitNetwork::parse(std::string_view text, const std::string& name) {
  ModelTokens t(text, name);
  t.expect(format_.magic);
  if (t.integer(1, 1000) != 1) t.fail("unsupported format version");
  t.expect("bins");
  std::vector<std::pair<int, int>> bins(size_t(t.integer(1, kMaxBins)));
  for (auto& [first, last] : bins) {
    first = t.integer(-kMaxBinFrames, kMaxBinFrames);
    last = t.integer(first + 1, kMaxBinFrames);
  }
  const auto onset_bin = std::find_if(bins.begin(), bins.end(), [](const auto& b) { return b.first <= 0 && 0 < b.second; });
  if (onset_bin == bins.end()) t.fail("no bin holds the onset's frame (0)");
  t.expect("bands");
  const int bands = t.integer(1, 4096);
  if (bands != BandFrontend::feature_count_for(BandFrontend::kFeatureVersion))
    t.fail("band count does not match the front end's feature version 1");
  t.expect("floor_db");
  const double floor_db = t.number();
  if (floor_db < BandFrontend::kFloorDb || floor_db > 0.0) t.fail("floor_db must be in -120..0");
  t.expect(format_.outputs_word);
  if (t.integer(1, 4096) != format_.outputs) t.fail(std::string(format_.output_name) + " count does not match");
  const int inputs = int(bins.size()) * bands;
  std::vector<float> mean(static_cast<size_t>(inputs)), scale(static_cast<size_t>(inputs));
  t.expect("norm_mean");
  for (auto& v : mean) v = t.float_number();
  t.expect("norm_scale");
  for (auto& v : scale) v = t.float_number();
  t.expect("layers");
  std::vector<Dense> layers(size_t(t.integer(1, 16)));
  int width = inputs;
  for (Dense& l : layers) {
    t.expect("dense");
    l.in = t.integer(1, 4096);
    if (l.in != width) t.fail("layer input width does not match the previous layer");
    l.out = t.integer(1, 4096);
    const auto act = t.word();
    if (act == "relu") l.relu = true;
    else if (act != "sigmoid") t.fail("activation must be 'relu' or 'sigmoid', got '" + std::string(act) + "'");
    if (&l == &layers.back() ? l.relu : !l.relu) t.fail("hidden layers are relu, the last a sigmoid");
    // Each weight takes two characters at least: a truncated or lying file fails before any
    // allocation of its size.
    if (double(l.in) * l.out > double(t.remaining()) / 2) t.fail("file too short for the layer's weights");
    // File order is torch's Linear, [out][in]; kept as [in][out].
    l.weight.assign(size_t(l.in) * size_t(l.out), 0.f);
    for (int o = 0; o < l.out; ++o)
      for (int i = 0; i < l.in; ++i) l.weight[size_t(i) * size_t(l.out) + size_t(o)] = t.float_number();
    l.bias.resize(size_t(l.out));
    for (auto& v : l.bias) v = t.float_number();
    width = l.out;
  }
  if (width != format_.outputs) t.fail("last layer must have one output per " + std::string(format_.output_name));
  t.expect("end");

  onset_bin_ = size_t(onset_bin - bins.begin());
  bins_ = std::move(bins);
  bands_ = bands;
  floor_db_ = float(floor_db);
  norm_mean_ = std::move(mean);
  norm_scale_ = std::move(scale);
  layers_ = std::move(layers);
  max_width_ = size_t(inputs);
  for (const Dense& l : layers_) max_width_ = std::max(max_width_, size_t(l.out));
}

std::pair<int, int> HitNetwork::reach() const {
  if (bins_.empty()) return {0, 0};
  int first = bins_[0].first, last = bins_[0].second;
  for (const auto& [a, b] : bins_) {
    first = std::min(first, a);
    last = std::max(last, b);
  }
  return {first, last};
}

std::vector<float> HitNetwork::run(const float* frames, size_t n_frames, int64_t onset_frame) const {
  std::vector<float> scratch(scratch_size()), out(size_t(format_.outputs));
  if (!loaded()) return out;
  const size_t bands = size_t(bands_);
  hear([&](int64_t f) { return f < 0 || uint64_t(f) >= n_frames ? nullptr : frames + size_t(f) * bands; }, onset_frame,
       scratch.data(), out.data());
  return out;
}

void HitNetwork::forward(float* scratch, float* out) const {
  const size_t bands = size_t(bands_), inputs = bins_.size() * bands;
  // Less the loudest band of the bin that holds the onset: the network hears the hit's shape, not
  // its level.
  float* x = scratch;
  float* y = scratch + max_width_;
  const float level = *std::max_element(x + onset_bin_ * bands, x + (onset_bin_ + 1) * bands);
  for (size_t i = 0; i < inputs; ++i) x[i] = (x[i] - level - norm_mean_[i]) * norm_scale_[i];
  for (const Dense& l : layers_) {
    std::copy(l.bias.begin(), l.bias.end(), y);
    for (int i = 0; i < l.in; ++i) {
      const float v = x[size_t(i)];
      if (v == 0.f) continue;
      const float* w = l.weight.data() + size_t(i) * size_t(l.out);
      for (int o = 0; o < l.out; ++o) y[o] += v * w[o];
    }
    for (int o = 0; o < l.out; ++o) y[o] = l.relu ? std::max(y[o], 0.f) : 1.f / (1.f + std::exp(-y[o]));
    std::swap(x, y);
  }
  // A file's weights may be finite and still overflow a sum (inf - inf): such a network hears nothing.
  for (int o = 0; o < format_.outputs; ++o) out[o] = std::isnan(x[o]) ? 0.f : x[o];
}

}  // namespace vdrum::dsp
