#include <catch2/catch.hpp>

#include <random>

#include "vdrum/onset_score.hpp"

using namespace vdrum;

namespace {

NoteEvent hit(double t, int note) { return {t, -1, 0.0, kGmDrumChannel, uint8_t(note), 100}; }

// The slow, obvious maximum matching: augmenting paths over all pairs in the window.
int max_matching_slow(const std::vector<double>& ref, const std::vector<double>& est, double w) {
  std::vector<int> owner(est.size(), -1);
  std::function<bool(int, std::vector<bool>&)> augment = [&](int i, std::vector<bool>& seen) {
    for (size_t j = 0; j < est.size(); ++j) {
      if (std::abs(est[j] - ref[i]) > w || seen[j]) continue;
      seen[j] = true;
      if (owner[j] < 0 || augment(owner[j], seen)) {
        owner[j] = i;
        return true;
      }
    }
    return false;
  };
  int n = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    std::vector<bool> seen(est.size());
    n += augment(int(i), seen);
  }
  return n;
}

}  // namespace

TEST_CASE("onset matching is a maximum matching, as mir_eval's", "[score]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> ref(rng() % 30), est(rng() % 30);
    for (double& x : ref) x = u(rng);
    for (double& x : est) x = u(rng);
    std::sort(ref.begin(), ref.end());
    std::sort(est.begin(), est.end());
    const auto m = match_onsets(ref, est, 0.05);
    CHECK(int(m.size()) == max_matching_slow(ref, est, 0.05));
    for (auto [i, j] : m) CHECK(std::abs(ref[i] - est[j]) <= 0.05);
  }
}

TEST_CASE("per-class scores, merging and offsets", "[score]") {
  const std::vector<NoteEvent> ref{hit(1.0, 36), hit(2.0, 36), hit(1.0, 38), hit(1.5, 42), hit(1.505, 44),
                                   hit(3.0, 49)};
  const std::vector<NoteEvent> est{hit(1.01, 35), hit(2.2, 36), hit(1.0, 40), hit(1.5, 46), hit(3.0, 51),
                                   hit(4.0, 50)};
  const TranscriptionScore s = score_transcription(ref, est);
  const auto& kd = s.per_class[int(ScoreClass::KD)];
  CHECK(kd.matched == 1);
  CHECK(kd.n_ref == 2);
  CHECK(kd.f() == Approx(0.5));
  CHECK(s.per_class[int(ScoreClass::SD)].f() == Approx(1.0));
  // Two hi-hat hits 5 ms apart count once.
  CHECK(s.per_class[int(ScoreClass::HH)].n_ref == 1);
  CHECK(s.per_class[int(ScoreClass::HH)].f() == Approx(1.0));
  CHECK(s.per_class[int(ScoreClass::CY)].f() == Approx(1.0));  // ride for crash: same class
  CHECK(s.per_class[int(ScoreClass::TT)].precision() == 0.0);
  CHECK(s.f3() == Approx((0.5 + 1.0 + 1.0) / 3));
  CHECK(s.median_offset_s() == Approx(0.0).margin(1e-9));
  CHECK_THAT(s.report(), Catch::Contains("KD   F=0.500"));
}

TEST_CASE("per detected sound, a ride named a crash or an open hi-hat named a closed one is wrong", "[score]") {
  // The same estimate as above: its crash is a ride, its pedal and closed hi-hats one open one.
  const std::vector<NoteEvent> ref{hit(1.0, 36), hit(1.0, 37), hit(1.5, 42), hit(2.0, 44), hit(3.0, 49),
                                   hit(3.5, 51), hit(3.75, 53), hit(4.0, 48), hit(4.25, 41)};
  const std::vector<NoteEvent> est{hit(1.0, 35), hit(1.0, 38), hit(1.5, 46), hit(2.0, 44), hit(3.0, 51),
                                   hit(3.5, 51), hit(3.75, 51), hit(4.0, 50), hit(4.25, 45), hit(5.0, 39)};
  const TranscriptionScore s = score_transcription(ref, est);
  auto sound = [&](DetectedSound d) { return s.per_sound[int(d)]; };
  CHECK(sound(DetectedSound::Kick).f() == Approx(1.0));          // 35 and 36 are one kick
  CHECK(sound(DetectedSound::Snare).f() == Approx(1.0));         // a side stick is the snare's
  CHECK(sound(DetectedSound::HiHatClosed).recall() == 0.0);
  CHECK(sound(DetectedSound::HiHatOpen).precision() == 0.0);
  CHECK(sound(DetectedSound::HiHatPedal).f() == Approx(1.0));
  CHECK(sound(DetectedSound::Crash).recall() == 0.0);
  CHECK(sound(DetectedSound::Ride).n_ref == 2);                  // the bell is the ride's
  CHECK(sound(DetectedSound::Ride).matched == 2);
  CHECK(sound(DetectedSound::Ride).precision() == Approx(2.0 / 3));
  CHECK(sound(DetectedSound::TomHigh).f() == Approx(1.0));       // 48 and 50 are the high tom
  CHECK(sound(DetectedSound::TomFloor).recall() == 0.0);
  CHECK(sound(DetectedSound::TomMid).precision() == 0.0);
  // The five classes forgive all of that; the hand clap is scored by neither.
  CHECK(s.per_class[int(ScoreClass::HH)].f() == Approx(1.0));
  CHECK(s.per_class[int(ScoreClass::CY)].f() == Approx(1.0));
  CHECK(s.per_class[int(ScoreClass::TT)].f() == Approx(1.0));
  CHECK(s.any.n_est == 8);
  CHECK_THAT(s.sound_report(), Catch::Contains("hihat_open   F=0.000 P=0.000 R=0.000 ref=0 est=1"));
  TranscriptionScore sum = s;
  sum.add(s);
  CHECK(sum.per_sound[int(DetectedSound::Ride)].n_est == 6);
}

TEST_CASE("a class's errors are counted by the nearest note of another class", "[score]") {
  using C = ScoreClass;
  auto at = [](const std::array<ConfusionRow, kScoreClassCount>& rows, C c, int d) { return rows[int(c)][d]; };
  const std::vector<NoteEvent> ref{hit(1.0, 38),  hit(2.0, 36), hit(3.0, 51), hit(5.0, 42), hit(6.0, 47),
                                   hit(7.0, 36)};
  const std::vector<NoteEvent> est{hit(1.01, 42),  // the snare named a hi-hat
                                   hit(2.0, 36), hit(4.0, 36),  // a kick where nothing was struck
                                   hit(5.0, 42), hit(5.02, 49),  // a crash on a hi-hat that was found
                                   hit(6.03, 38), hit(6.01, 35),  // the tom missed: the kick is nearer
                                   hit(7.0, 36), hit(7.2, 42)};   // a hi-hat outside the kick's window
  const TranscriptionScore s = score_transcription(ref, est);
  CHECK(at(s.missed_as, C::SD, int(C::HH)) == 1);
  CHECK(at(s.missed_as, C::CY, kConfusionNothing) == 1);
  CHECK(at(s.missed_as, C::TT, int(C::KD)) == 1);
  CHECK(at(s.false_at, C::HH, int(C::SD)) == 1);
  CHECK(at(s.false_at, C::HH, kConfusionNothing) == 1);
  CHECK(at(s.false_at, C::KD, kConfusionNothing) == 1);
  CHECK(at(s.false_at, C::KD, int(C::TT)) == 1);
  CHECK(at(s.false_at, C::CY, int(C::HH)) == 1);
  CHECK(at(s.false_at, C::SD, int(C::TT)) == 1);
  CHECK_THAT(s.confusion_report(), Catch::Contains("missed hits") && Catch::Contains("false notes"));

  // Every miss and every false note is counted once, in one cell of its class's row; sums add.
  std::mt19937 rng(11);
  const std::array<int, 9> notes{35, 36, 38, 40, 42, 46, 47, 49, 51};
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<NoteEvent> r, e;
    for (int k = int(rng() % 40); k > 0; --k) r.push_back(hit((rng() % 400) * 0.01, notes[rng() % notes.size()]));
    for (int k = int(rng() % 40); k > 0; --k) e.push_back(hit((rng() % 400) * 0.01, notes[rng() % notes.size()]));
    const TranscriptionScore t = score_transcription(r, e);
    TranscriptionScore twice = t;
    twice.add(t);
    for (int c = 0; c < kScoreClassCount; ++c) {
      const ClassScore& k = t.per_class[c];
      int missed = 0, wrong = 0;
      for (int d = 0; d <= kConfusionNothing; ++d) missed += t.missed_as[c][d], wrong += t.false_at[c][d];
      CHECK(missed == k.n_ref - k.matched);
      CHECK(wrong == k.n_est - k.matched);
      CHECK(t.missed_as[c][c] == 0);
      CHECK(twice.false_at[c][kConfusionNothing] == 2 * t.false_at[c][kConfusionNothing]);
    }
  }
}
