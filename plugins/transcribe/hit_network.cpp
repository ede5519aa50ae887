#include "hit_network.hpp"

#include <algorithm>
#include <cmath>

#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/model_text.hpp"

namespace vdrum::transcribe {

void HitNetwork::load(const std::string& path) {
  const std::string what(format_.what);
  parse(dsp::read_model_file(path, what, kMaxFileBytes), what + " " + path);
}

void HitNetwork::parse(std::string_view text, const std::string& name) {
  dsp::ModelTokens t(text, name);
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
  if (bands != dsp::BandFrontend::feature_count_for(dsp::BandFrontend::kFeatureVersion))
    t.fail("band count does not match the front end's feature version 1");
  t.expect("floor_db");
  const double floor_db = t.number();
  if (floor_db < dsp::BandFrontend::kFloorDb || floor_db > 0.0) t.fail("floor_db must be in -120..0");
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
}

std::vector<float> HitNetwork::run(const float* frames, size_t n_frames, int64_t onset_frame) const {
  const size_t n_bins = bins_.size(), bands = size_t(bands_);
  // Each bin's mean bands (raised to the floor), less the loudest band of the bin that holds the
  // onset: the network hears the hit's shape, not its level.
  std::vector<float> x(n_bins * bands, 0.f);
  for (size_t b = 0; b < n_bins; ++b) {
    const auto [first, last] = bins_[b];
    float* row = x.data() + b * bands;
    for (int64_t f = onset_frame + first; f < onset_frame + last; ++f) {
      if (f < 0 || uint64_t(f) >= n_frames) {
        for (size_t k = 0; k < bands; ++k) row[k] += floor_db_;
        continue;
      }
      const float* frame = frames + size_t(f) * bands;
      for (size_t k = 0; k < bands; ++k) row[k] += std::max(frame[k], floor_db_);
    }
    for (size_t k = 0; k < bands; ++k) row[k] /= float(last - first);
  }
  const float level = *std::max_element(x.begin() + long(onset_bin_ * bands), x.begin() + long((onset_bin_ + 1) * bands));
  for (size_t i = 0; i < x.size(); ++i) x[i] = (x[i] - level - norm_mean_[i]) * norm_scale_[i];

  std::vector<float> y;
  for (const Dense& l : layers_) {
    y.assign(l.bias.begin(), l.bias.end());
    for (int i = 0; i < l.in; ++i) {
      const float v = x[size_t(i)];
      if (v == 0.f) continue;
      const float* w = l.weight.data() + size_t(i) * size_t(l.out);
      for (int o = 0; o < l.out; ++o) y[size_t(o)] += v * w[o];
    }
    for (float& v : y) v = l.relu ? std::max(v, 0.f) : 1.f / (1.f + std::exp(-v));
    x.swap(y);
  }
  // A file's weights may be finite and still overflow a sum (inf - inf): such a network hears nothing.
  for (float& v : x) v = std::isnan(v) ? 0.f : v;
  return x;
}

}  // namespace vdrum::transcribe
