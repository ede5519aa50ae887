#include "song_pass.hpp"

#include <algorithm>
#include <cmath>

namespace vdrum::transcribe {

namespace {
// Whether a time of sorted_s lies within tolerance_s of t.
bool has_time_near(const std::vector<double>& sorted_s, double t, double tolerance_s) {
  const auto it = std::lower_bound(sorted_s.begin(), sorted_s.end(), t - tolerance_s);
  return it != sorted_s.end() && *it <= t + tolerance_s;
}
}  // namespace

double repetition_period_s(const std::vector<double>& sure_s) {
  constexpr size_t kMinCount = 8;
  if (sure_s.size() < kMinCount) return 0.0;
  const auto bins = size_t(std::lround((kMaxPeriodS - kMinPeriodS) / kPeriodBinS)) + 1;
  std::vector<int> count(bins, 0);
  size_t gaps = 0;
  for (size_t i = 0; i < sure_s.size(); ++i) {
    for (size_t j = i + 1; j < sure_s.size(); ++j) {
      const double gap = sure_s[j] - sure_s[i];
      if (gap > kMaxPeriodS) break;
      if (gap < kMinPeriodS) continue;
      ++count[std::min(bins - 1, size_t((gap - kMinPeriodS) / kPeriodBinS))];
      ++gaps;
    }
  }
  if (gaps < kMinCount) return 0.0;
  size_t best = 0;
  int best_count = -1;
  for (size_t k = 0; k + 1 < bins; ++k) {
    if (count[k] + count[k + 1] > best_count) {
      best_count = count[k] + count[k + 1];
      best = k;
    }
  }
  return kMinPeriodS + double(best + 1) * kPeriodBinS;  // the edge the window's two bins share
}

int repetition_support(const std::vector<double>& sure_s, double period_s, double t) {
  if (period_s <= 0.0) return 0;
  int support = 0;
  for (const int k : {-2, -1, 1, 2})
    if (has_time_near(sure_s, t + k * period_s, kSupportToleranceS)) ++support;
  return support;
}

std::vector<Candidate> song_pass(const std::vector<Candidate>& candidates, double min_interval_s,
                                 std::vector<std::vector<double>> confirming_s) {
  confirming_s.resize(dsp::kGroupCount);
  for (auto& s : confirming_s) std::sort(s.begin(), s.end());
  std::vector<const Candidate*> by_time;
  for (const Candidate& c : candidates) by_time.push_back(&c);
  std::stable_sort(by_time.begin(), by_time.end(),
                   [](const Candidate* a, const Candidate* b) { return a->note.time_s < b->note.time_s; });

  // The hits, thinned per class the way the detector thins them.
  std::vector<std::vector<double>> kept_s(dsp::kDrumClassCount), sure_s(dsp::kGroupCount);
  std::vector<Candidate> notes;
  for (const Candidate* c : by_time) {
    if (c->strength < 1.f) continue;
    auto& mine = kept_s[size_t(c->drum_class)];
    if (!mine.empty() && c->note.time_s - mine.back() < min_interval_s) continue;
    mine.push_back(c->note.time_s);
    sure_s[size_t(c->group)].push_back(c->note.time_s);
    notes.push_back(*c);
  }
  for (auto& s : sure_s) std::sort(s.begin(), s.end());
  std::array<double, dsp::kGroupCount> period_s{};
  for (int g = 0; g < dsp::kGroupCount; ++g) period_s[size_t(g)] = repetition_period_s(sure_s[size_t(g)]);

  // Keeps a weak peak where no note of its class lies within min_interval_s.
  auto keep_if_apart = [&](const Candidate* c) {
    auto& mine = kept_s[size_t(c->drum_class)];
    const auto next = std::lower_bound(mine.begin(), mine.end(), c->note.time_s);
    if (next != mine.end() && *next - c->note.time_s < min_interval_s) return false;
    if (next != mine.begin() && c->note.time_s - *(next - 1) < min_interval_s) return false;
    mine.insert(next, c->note.time_s);
    notes.push_back(*c);
    return true;
  };
  std::vector<const Candidate*> not_taken;
  for (const Candidate* c : by_time) {
    const RepetitionRule& rule = kRepetitionRules[size_t(c->group)];
    if (c->strength >= 1.f) continue;
    const double t = c->note.time_s;
    const bool supported = repetition_support(sure_s[size_t(c->group)], period_s[size_t(c->group)], t) >= rule.min_support;
    const bool confirmed = c->strength >= rule.min_confirmed_strength && has_time_near(confirming_s[size_t(c->group)], t, kConfirmToleranceS);
    if (!(c->strength >= rule.min_strength && (supported || confirmed) && keep_if_apart(c))) not_taken.push_back(c);
  }

  // Then the weak peaks on a note of their coincident group, against the notes decided so far.
  std::vector<std::vector<double>> note_s(dsp::kGroupCount);
  for (const Candidate& n : notes) note_s[size_t(n.group)].push_back(n.note.time_s);
  for (auto& s : note_s) std::sort(s.begin(), s.end());
  for (const Candidate* c : not_taken) {
    const RepetitionRule& rule = kRepetitionRules[size_t(c->group)];
    if (rule.coincident_group < 0 || c->strength < rule.min_coincident_strength) continue;
    if (!has_time_near(note_s[size_t(rule.coincident_group)], c->note.time_s, kCoincidenceToleranceS)) continue;
    if (has_time_near(note_s[size_t(c->group)], c->note.time_s, kCoincidenceToleranceS)) continue;
    keep_if_apart(c);
  }
  std::stable_sort(notes.begin(), notes.end(), [](const Candidate& a, const Candidate& b) { return a.note.time_s < b.note.time_s; });
  return notes;
}

}  // namespace vdrum::transcribe
