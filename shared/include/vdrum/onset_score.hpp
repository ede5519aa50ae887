#pragma once
// Scoring a drum transcription against a reference, the way the literature does:
// per class, hits of one class closer than a merge window count once, and an estimate
// matches a reference within a tolerance window, each hit matched at most once
// (maximum matching, as mir_eval.util.match_events).
#include <array>
#include <string>
#include <vector>

#include "vdrum/gm_drums.hpp"
#include "vdrum/note_event.hpp"

namespace vdrum {

struct ClassScore {
  int matched = 0;
  int n_ref = 0;
  int n_est = 0;
  std::vector<double> offsets_s;  // estimate minus reference, per match
  double precision() const { return n_est ? double(matched) / n_est : 0.0; }
  double recall() const { return n_ref ? double(matched) / n_ref : 0.0; }
  double f() const {
    const double p = precision(), r = recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
  }
  void add(const ClassScore& o);
};

// Where a class's errors fall: for each missed reference hit, the class of the nearest estimate
// of another class within the window (a snare named a hi-hat), and for each false estimate, the
// class of the nearest reference hit of another class (a hi-hat named where a ride was struck);
// kConfusionNothing where there is none.
inline constexpr int kConfusionNothing = kScoreClassCount;
using ConfusionRow = std::array<int, kScoreClassCount + 1>;

struct TranscriptionScore {
  std::array<ClassScore, kScoreClassCount> per_class;
  std::array<ConfusionRow, kScoreClassCount> missed_as{};  // [reference class][nearest other estimate]
  std::array<ConfusionRow, kScoreClassCount> false_at{};   // [estimate class][nearest other reference]
  ClassScore any;  // class-blind onsets
  std::array<ClassScore, kDetectedSoundCount> per_sound;  // finer: the detector's ten notes
  double f3() const;  // mean F of KD, SD, HH
  double f5() const;  // mean F of all five
  double median_offset_s() const;  // over the matches of all classes; 0 if none
  void add(const TranscriptionScore& o);
  std::string report() const;  // one line a class, then F3, F5 and the median offset
  std::string sound_report() const;  // one line a detected sound
  std::string confusion_report() const;  // missed_as and false_at as two tables
};

struct ScoreOptions {
  double window_s = 0.05;
  double merge_s = 0.015;
};

// Matches sorted onset times; returns pairs (ref index, est index).
std::vector<std::pair<int, int>> match_onsets(const std::vector<double>& ref, const std::vector<double>& est,
                                              double window_s);

TranscriptionScore score_transcription(const std::vector<NoteEvent>& reference, const std::vector<NoteEvent>& estimate,
                                       const ScoreOptions& opt = {});

}  // namespace vdrum
