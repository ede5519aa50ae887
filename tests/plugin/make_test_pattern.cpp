// Writes the test material's score: a ten-bar drum pattern (kick, snare, hi-hats, toms,
// crash, ride, then two isolated hits) as pattern_drums.mid, the same with a piano bass
// line and chords as pattern_mix.mid, and the drum notes as pattern.tsv (ground truth).
//   make_test_pattern OUT_DIR
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "vdrum/smf.hpp"

namespace {

constexpr double kLeadIn_s = 1.0;
constexpr double kSixteenth_s = 0.125;  // 120 bpm
constexpr int kBars = 10;

vdrum::NoteEvent note(double t, uint8_t n, uint8_t v, uint8_t channel = vdrum::kGmDrumChannel, double dur = 0.05) {
  vdrum::NoteEvent e;
  e.time_s = t;
  e.note = n;
  e.velocity = v;
  e.channel = channel;
  e.duration_s = dur;
  return e;
}

std::vector<vdrum::NoteEvent> drum_part() {
  std::vector<vdrum::NoteEvent> d;
  for (int bar = 0; bar < kBars; ++bar) {
    const double bar_s = kLeadIn_s + bar * 16 * kSixteenth_s;
    const bool ride = bar >= 5 && bar <= 7, fill = bar % 4 == 3;
    for (int s = 0; s < 16; ++s) {
      const double t = bar_s + s * kSixteenth_s;
      if (s == 0 && bar % 4 == 0) d.push_back(note(t, 49, 110));
      if (s == 0 || s == 8 || (s == 10 && bar % 2 == 1)) d.push_back(note(t, 36, uint8_t(s == 0 ? 120 : 100)));
      if ((s == 4 || s == 12) && !(fill && s == 12)) d.push_back(note(t, 38, 110));
      if (fill && s >= 12) d.push_back(note(t, uint8_t(s == 12 ? 50 : s == 13 ? 47 : 43), 105));
      if (s % 2 == 0 && !(fill && s >= 12)) {
        if (ride) d.push_back(note(t, 51, 90));
        else if (s == 14 && bar % 2 == 0) d.push_back(note(t, 46, 95));
        else d.push_back(note(t, 42, uint8_t(s % 4 == 0 ? 95 : 75)));
      }
    }
  }
  const double end_s = kLeadIn_s + kBars * 16 * kSixteenth_s;
  d.push_back(note(end_s + 1.0, 36, 110));
  d.push_back(note(end_s + 2.0, 38, 110));
  return d;
}

// A bass line and chords: harmonic sound that must not become drum notes.
std::vector<vdrum::NoteEvent> accompaniment() {
  std::vector<vdrum::NoteEvent> a;
  const uint8_t roots[4] = {40, 45, 43, 38};
  for (int bar = 0; bar < kBars; ++bar) {
    const double bar_s = kLeadIn_s + bar * 16 * kSixteenth_s;
    const uint8_t root = roots[bar % 4];
    for (int q = 0; q < 4; ++q) a.push_back(note(bar_s + q * 4 * kSixteenth_s, root, 90, 0, 0.45));
    for (int h = 0; h < 2; ++h)
      for (uint8_t iv : {12, 16, 19}) a.push_back(note(bar_s + h * 8 * kSixteenth_s, uint8_t(root + iv), 70, 1, 0.95));
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_test_pattern OUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const auto drums = drum_part();
  auto mix = drums;
  const auto acc = accompaniment();
  mix.insert(mix.end(), acc.begin(), acc.end());
  try {
    vdrum::write_smf(dir + "/pattern_drums.mid", drums);
    vdrum::write_smf(dir + "/pattern_mix.mid", mix);
    vdrum::write_smf(dir + "/pattern_acc.mid", acc);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_test_pattern: %s\n", e.what());
    return 1;
  }
  std::ofstream tsv(dir + "/pattern.tsv");
  for (const auto& e : drums) tsv << e.time_s << '\t' << int(e.note) << '\t' << int(e.velocity) << '\n';
  return tsv.flush() ? 0 : 1;
}
