#include "vdrum/render/director.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>


namespace vdrum::render {
namespace {

constexpr double kMinShot_s = 2.5;

// The order shots follow: wide and close alternate, no preset twice in a row.
constexpr std::array<Shot, 8> kSequence{{
    {0, CameraPreset::Front, 0}, {0, CameraPreset::Drummer, 0}, {0, CameraPreset::Side, 0},
    {0, CameraPreset::Front, 1}, {0, CameraPreset::Overhead, 0}, {0, CameraPreset::Drummer, 1},
    {0, CameraPreset::Front, 2}, {0, CameraPreset::Side, 1},
}};

Camera framing(CameraPreset p, int variant, glm::vec3 centre) {
  Camera c = preset_camera(p, centre);
  const glm::vec3 to_eye = c.eye - c.target;
  switch (variant) {
    case 1:  // closer, a little lower
      c.eye = c.target + to_eye * 0.72f + glm::vec3(0, -0.12f, 0);
      if (p == CameraPreset::Front) c.eye.x += 0.6f;
      break;
    case 2:  // the other side, wider
      c.eye = c.target + glm::vec3(-to_eye.x - 0.5f, to_eye.y, to_eye.z) * 1.05f;
      break;
    default: break;
  }
  return c;
}

}  // namespace

double CameraDirector::estimate_beat_s(const std::vector<double>& onsets, const std::vector<double>& accents) {
  if (onsets.size() < 8) return 0.5;
  constexpr double kBin_s = 0.01;
  const double t0 = onsets.front(), span = onsets.back() - t0;
  const auto bins = static_cast<size_t>(span / kBin_s) + 2;
  auto make_train = [&](const std::vector<double>& times) {
    std::vector<float> train(bins, 0.0f);
    for (double t : times) {
      if (t < t0) continue;
      const auto b = std::min(static_cast<size_t>((t - t0) / kBin_s), bins - 1);
      train[b] = 1.0f;  // smeared by one bin: onsets jitter
      if (b + 1 < bins) train[b + 1] = std::max(train[b + 1], 0.5f);
    }
    return train;
  };
  const std::vector<float> all = make_train(onsets), acc = make_train(accents);
  auto autocorr = [&](const std::vector<float>& x, size_t lag) {
    double sum = 0.0;
    for (size_t i = 0; i + lag < bins; ++i) sum += x[i] * x[i + lag];
    return sum / static_cast<double>(bins - lag);
  };
  double best = 0.5, best_score = -1.0;
  for (size_t lag = 25; lag <= 100 && lag < bins; ++lag) {
    // Octave errors: prefer periods near 0.5 s (120 bpm) a little.
    const double period = static_cast<double>(lag) * kBin_s;
    const double prior = std::exp(-0.5 * std::pow(std::log2(period / 0.5) / 0.9, 2.0));
    const double score = (autocorr(all, lag) + 2.0 * autocorr(acc, lag)) * (0.5 + prior);
    if (score > best_score) {
      best_score = score;
      best = period;
    }
  }
  return best;
}

CameraDirector::CameraDirector(const std::vector<anim::PlannedHit>& hits, glm::vec3 centre, double duration_s)
    : centre_(centre) {
  std::vector<double> onsets, crashes, accents;
  for (const anim::PlannedHit& h : hits) {  // in time order
    if (onsets.empty() || h.time_s - onsets.back() > 0.03) onsets.push_back(h.time_s);
    if (h.event == DrumEvent::Crash) crashes.push_back(h.time_s);
    if (h.event == DrumEvent::Bass || h.event == DrumEvent::Snare || h.event == DrumEvent::SnareRimShot ||
        h.event == DrumEvent::Crash)
      accents.push_back(h.time_s);
  }
  beat_s_ = estimate_beat_s(onsets, accents);
  const double bar_s = 4.0 * beat_s_;
  phrase_s_ = 4.0 * bar_s <= 12.0 ? 4.0 * bar_s : 2.0 * bar_s;
  auto snap = [&](double t) {
    if (onsets.empty()) return t;
    const auto it = std::lower_bound(onsets.begin(), onsets.end(), t);
    double best = t, dist = 0.15 * beat_s_;
    for (auto c : {it, it == onsets.begin() ? it : it - 1})
      if (c != onsets.end() && std::abs(*c - t) < dist) {
        dist = std::abs(*c - t);
        best = *c;
      }
    return best;
  };
  std::vector<double> cuts;
  double origin = onsets.empty() ? 0.0 : onsets.front();
  double last = 0.0;
  size_t ci = 0;
  for (;;) {
    double next = snap(origin + phrase_s_);
    // A crash late in the phrase starts the next one early.
    while (ci < crashes.size() && crashes[ci] <= last + kMinShot_s) ++ci;
    if (ci < crashes.size() && crashes[ci] < next - 0.2 * beat_s_ && crashes[ci] - last >= 0.6 * phrase_s_)
      next = crashes[ci];
    if (next >= duration_s - kMinShot_s) break;
    if (next - last >= kMinShot_s) {
      cuts.push_back(next);
      last = next;
    }
    origin = next;
  }
  shots_.push_back(kSequence[0]);
  for (size_t i = 0; i < cuts.size(); ++i) {
    Shot s = kSequence[(i + 1) % kSequence.size()];
    s.start_s = cuts[i];
    shots_.push_back(s);
  }
  for (size_t i = 0; i < shots_.size(); ++i)
    shot_end_s_.push_back(i + 1 < shots_.size() ? shots_[i + 1].start_s : std::max(duration_s, shots_[i].start_s + 1.0));
}

CameraDirector::CameraDirector(CameraPreset fixed, glm::vec3 centre) : centre_(centre), drift_(false) {
  shots_.push_back({0.0, fixed, 0});
  shot_end_s_.push_back(1e9);
}

Camera CameraDirector::at(double t) const {
  const auto it = std::upper_bound(shots_.begin(), shots_.end(), t, [](double x, const Shot& s) { return x < s.start_s; });
  const size_t i = it == shots_.begin() ? 0 : static_cast<size_t>(it - shots_.begin()) - 1;
  const Shot& s = shots_[i];
  const Camera a = framing(s.preset, s.variant, centre_);
  if (!drift_) return a;
  // A slow push-in with a sideways slide over the shot.
  const double len = std::max(shot_end_s_[i] - s.start_s, 1e-3);
  const float u = static_cast<float>(std::clamp((t - s.start_s) / len, 0.0, 1.0));
  const float e = u * u * (3.0f - 2.0f * u);
  Camera b = a;
  const glm::vec3 to_eye = a.eye - a.target;
  glm::vec3 side = glm::cross(glm::normalize(to_eye), a.up);
  if (glm::length(side) < 1e-3f) side = glm::vec3(1, 0, 0);
  side = glm::normalize(side);
  const float dir = (i % 2 == 0) ? 1.0f : -1.0f;
  b.eye = a.target + to_eye * 0.9f + side * (0.18f * dir * glm::length(to_eye) / 3.0f);
  return blend(a, b, e);
}

}  // namespace vdrum::render
