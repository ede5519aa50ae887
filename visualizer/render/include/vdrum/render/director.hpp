#pragma once
// The automatic camera: cuts between the presets on the music's phrases, as a music video does.
// Phrases come from the notes alone: the beat period is estimated from the onsets (autocorrelation
// of the onset train), a phrase is 4 bars of 4 beats (2 bars when bars are long), cuts snap to the
// nearest onset, and a crash after most of a phrase cuts early (a new section usually starts there).
// Within a shot the camera drifts slowly, so that still passages still move.
#include <vector>

#include "vdrum/animation/animation.hpp"
#include "vdrum/render/camera.hpp"

namespace vdrum::render {

struct Shot {
  double start_s = 0.0;
  CameraPreset preset = CameraPreset::Front;
  int variant = 0;  // which of the preset's framings
};

class CameraDirector {
 public:
  // `hits`: the planned hits (Animation::hits()); `centre`: the kit's centre.
  CameraDirector(const std::vector<anim::PlannedHit>& hits, glm::vec3 centre, double duration_s);
  // A fixed preset for the whole song (no cuts, no drift).
  CameraDirector(CameraPreset fixed, glm::vec3 centre);

  Camera at(double t) const;
  const std::vector<Shot>& shots() const { return shots_; }
  double beat_s() const { return beat_s_; }
  double phrase_s() const { return phrase_s_; }

  // The beat period of a list of onset times (seconds), between 0.25 s and 1.0 s; 0.5 s when there
  // are too few onsets to tell. `accents_s` (kicks, snares: the backbeat) count extra, which keeps
  // a train of even 8th notes from being read at one and a half beats.
  static double estimate_beat_s(const std::vector<double>& onsets_s, const std::vector<double>& accents_s = {});

 private:
  glm::vec3 centre_;
  std::vector<Shot> shots_;
  std::vector<double> shot_end_s_;
  double beat_s_ = 0.5, phrase_s_ = 8.0;
  bool drift_ = true;
};

}  // namespace vdrum::render
