#include "vdrum/onset_score.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string_view>

namespace vdrum {
namespace {

// The times of the scored notes `keep` takes, hits closer than merge_s counted once.
template <typename Keep>
std::vector<double> onset_times(const std::vector<NoteEvent>& notes, Keep keep, double merge_s) {
  std::vector<double> t;
  for (const NoteEvent& n : notes) {
    const GmPercussionSound* s = gm_percussion_sound(n.note);
    if (s && s->score_class && keep(*s)) t.push_back(n.time_s);
  }
  std::sort(t.begin(), t.end());
  std::vector<double> out;
  for (double x : t)
    if (out.empty() || x - out.back() > merge_s) out.push_back(x);
  return out;
}

// matched_ref / matched_est: which hits found a partner, when given.
ClassScore score_times(const std::vector<double>& ref, const std::vector<double>& est, double window_s,
                       std::vector<bool>* matched_ref = nullptr, std::vector<bool>* matched_est = nullptr) {
  ClassScore s;
  s.n_ref = int(ref.size());
  s.n_est = int(est.size());
  if (matched_ref) matched_ref->assign(ref.size(), false);
  if (matched_est) matched_est->assign(est.size(), false);
  for (auto [i, j] : match_onsets(ref, est, window_s)) {
    ++s.matched;
    s.offsets_s.push_back(est[j] - ref[i]);
    if (matched_ref) (*matched_ref)[size_t(i)] = true;
    if (matched_est) (*matched_est)[size_t(j)] = true;
  }
  return s;
}

// Distance from t to the nearest of the sorted times, or infinity.
double nearest_distance(const std::vector<double>& sorted, double t) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t);
  double d = INFINITY;
  if (it != sorted.end()) d = *it - t;
  if (it != sorted.begin()) d = std::min(d, t - *(it - 1));
  return d;
}

// For each unmatched time of class c, the class of the nearest time of another class in
// `others` within the window (kConfusionNothing if none): row c of a confusion table.
void count_errors(int c, const std::vector<double>& mine, const std::vector<bool>& matched,
                  const std::array<std::vector<double>, kScoreClassCount>& others, double window_s, ConfusionRow& row) {
  for (size_t i = 0; i < mine.size(); ++i) {
    if (matched[i]) continue;
    int nearest = kConfusionNothing;
    double best = window_s;
    for (int d = 0; d < kScoreClassCount; ++d) {
      const double dist = d == c ? INFINITY : nearest_distance(others[size_t(d)], mine[i]);
      if (dist <= best) best = dist, nearest = d;
    }
    ++row[size_t(nearest)];
  }
}

}  // namespace

void ClassScore::add(const ClassScore& o) {
  matched += o.matched;
  n_ref += o.n_ref;
  n_est += o.n_est;
  offsets_s.insert(offsets_s.end(), o.offsets_s.begin(), o.offsets_s.end());
}

std::vector<std::pair<int, int>> match_onsets(const std::vector<double>& ref, const std::vector<double>& est,
                                              double window_s) {
  // Both sorted, and each point's window is an interval: greedy matching in time order
  // (each reference takes the earliest estimate still free within its window) is maximum.
  std::vector<std::pair<int, int>> m;
  size_t j = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    while (j < est.size() && est[j] < ref[i] - window_s) ++j;
    if (j < est.size() && std::abs(est[j] - ref[i]) <= window_s) m.emplace_back(int(i), int(j++));
  }
  return m;
}

double TranscriptionScore::f3() const { return (per_class[0].f() + per_class[1].f() + per_class[2].f()) / 3.0; }

double TranscriptionScore::f5() const {
  double s = 0;
  for (const ClassScore& c : per_class) s += c.f();
  return s / kScoreClassCount;
}

double TranscriptionScore::median_offset_s() const {
  std::vector<double> all;
  for (const ClassScore& c : per_class) all.insert(all.end(), c.offsets_s.begin(), c.offsets_s.end());
  if (all.empty()) return 0.0;
  const size_t mid = all.size() / 2;
  std::nth_element(all.begin(), all.begin() + long(mid), all.end());
  double m = all[mid];
  if (all.size() % 2 == 0) m = (m + *std::max_element(all.begin(), all.begin() + long(mid))) / 2;
  return m;
}

void TranscriptionScore::add(const TranscriptionScore& o) {
  for (int c = 0; c < kScoreClassCount; ++c) {
    per_class[c].add(o.per_class[c]);
    for (int d = 0; d <= kConfusionNothing; ++d) {
      missed_as[size_t(c)][size_t(d)] += o.missed_as[size_t(c)][size_t(d)];
      false_at[size_t(c)][size_t(d)] += o.false_at[size_t(c)][size_t(d)];
    }
  }
  any.add(o.any);
  for (int d = 0; d < kDetectedSoundCount; ++d) per_sound[d].add(o.per_sound[d]);
}

namespace {

std::string score_row(std::string_view name, int width, const ClassScore& c) {
  char line[160];
  std::snprintf(line, sizeof line, "%-*.*s F=%.3f P=%.3f R=%.3f ref=%d est=%d\n", width, int(name.size()), name.data(),
                c.f(), c.precision(), c.recall(), c.n_ref, c.n_est);
  return line;
}

}  // namespace

std::string TranscriptionScore::report() const {
  std::string out;
  for (int c = 0; c < kScoreClassCount; ++c) out += score_row(score_class_name(ScoreClass(c)), 4, per_class[c]);
  out += score_row("ANY", 4, any);
  char line[160];
  std::snprintf(line, sizeof line, "F3=%.3f F5=%.3f median_offset_ms=%.2f\n", f3(), f5(), median_offset_s() * 1e3);
  return out + line;
}

std::string TranscriptionScore::sound_report() const {
  std::string out;
  for (int d = 0; d < kDetectedSoundCount; ++d) out += score_row(detected_sound_name(DetectedSound(d)), 12, per_sound[d]);
  return out;
}

std::string TranscriptionScore::confusion_report() const {
  auto table = [](const char* title, const std::array<ConfusionRow, kScoreClassCount>& rows) {
    std::string out = title;
    out += "\n     ";
    char cell[32];
    for (int d = 0; d < kScoreClassCount; ++d) {
      const std::string_view n = score_class_name(ScoreClass(d));
      std::snprintf(cell, sizeof cell, " %6.*s", int(n.size()), n.data());
      out += cell;
    }
    out += " nothing\n";
    for (int c = 0; c < kScoreClassCount; ++c) {
      const std::string_view n = score_class_name(ScoreClass(c));
      std::snprintf(cell, sizeof cell, "%-4.*s ", int(n.size()), n.data());
      out += cell;
      for (int d = 0; d <= kConfusionNothing; ++d) {
        std::snprintf(cell, sizeof cell, d == kConfusionNothing ? " %7d" : " %6d", rows[size_t(c)][size_t(d)]);
        out += cell;
      }
      out += "\n";
    }
    return out;
  };
  return table("missed hits, by the nearest note of another class named within the window:", missed_as) +
         table("false notes, by the nearest hit of another class struck within the window:", false_at);
}

TranscriptionScore score_transcription(const std::vector<NoteEvent>& reference, const std::vector<NoteEvent>& estimate,
                                       const ScoreOptions& opt) {
  auto score = [&](auto keep) {
    return score_times(onset_times(reference, keep, opt.merge_s), onset_times(estimate, keep, opt.merge_s), opt.window_s);
  };
  TranscriptionScore s;
  std::array<std::vector<double>, kScoreClassCount> ref_t, est_t;
  std::array<std::vector<bool>, kScoreClassCount> ref_matched, est_matched;
  for (int c = 0; c < kScoreClassCount; ++c) {
    auto of_class = [c](const GmPercussionSound& g) { return *g.score_class == ScoreClass(c); };
    ref_t[size_t(c)] = onset_times(reference, of_class, opt.merge_s);
    est_t[size_t(c)] = onset_times(estimate, of_class, opt.merge_s);
    s.per_class[c] = score_times(ref_t[size_t(c)], est_t[size_t(c)], opt.window_s, &ref_matched[size_t(c)], &est_matched[size_t(c)]);
  }
  for (int c = 0; c < kScoreClassCount; ++c) {
    count_errors(c, ref_t[size_t(c)], ref_matched[size_t(c)], est_t, opt.window_s, s.missed_as[size_t(c)]);
    count_errors(c, est_t[size_t(c)], est_matched[size_t(c)], ref_t, opt.window_s, s.false_at[size_t(c)]);
  }
  s.any = score([](const GmPercussionSound&) { return true; });
  for (int d = 0; d < kDetectedSoundCount; ++d)
    s.per_sound[d] = score([d](const GmPercussionSound& g) { return detected_sound_of(g.note) == DetectedSound(d); });
  return s;
}

}  // namespace vdrum
