// vdrum-transcribe's note verifier: its file checks, and the rule that drops the notes it does
// not hear, on a hand-made verifier whose tom output hears how long one band rings.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "hit_frames.hpp"
#include "note_verification.hpp"
#include "vdrum/dsp/band_frontend.hpp"

using namespace vdrum;
using namespace vdrum::transcribe;
using dsp::DrumClass;
using test::frames_with;
using test::kBands;
using test::note_at;

namespace {
constexpr int kBodyBand = 6;
constexpr int kTomGroup = 3;

// One sigmoid layer over two bins (the onset's 3 frames, then 93 more). Tom: sigmoid((x + 20) / 2),
// x the body band's level over the second bin against the onset's loudest band (a tom rings, a
// stray click does not); kick 0.9975, snare 0.5 (exactly), hi-hat and cymbal 0.0025.
std::string body_verifier_text(std::string_view magic = "vdrum-note-verifier", int groups = 5) {
  std::ostringstream t;
  t << magic << " 1\nbins 2 0 3 3 96\nbands " << kBands << "\nfloor_db -120\ngroups " << groups << "\nnorm_mean";
  for (int i = 0; i < 2 * kBands; ++i) t << " 0";
  t << "\nnorm_scale";
  for (int i = 0; i < 2 * kBands; ++i) t << " 1";
  t << "\nlayers 1\ndense " << 2 * kBands << " " << groups << " sigmoid\n";
  for (int o = 0; o < groups; ++o)
    for (int i = 0; i < 2 * kBands; ++i) t << (o == kTomGroup && i == kBands + kBodyBand ? 0.5 : 0.0) << ' ';
  t << "\n6 0 -6 10 -6\nend\n";
  return t.str();
}

std::vector<double> times_of(const std::vector<Candidate>& notes, DrumClass cls) {
  std::vector<double> out;
  for (const Candidate& c : notes)
    if (c.drum_class == int(cls)) out.push_back(c.note.time_s);
  return out;
}
}  // namespace

TEST_CASE("note verifier: the notes it does not hear are dropped, the others kept in order", "[transcribe]") {
  for (const double rate : {44100.0, 96000.0}) {
    CAPTURE(rate);
    NoteVerifier verifier;
    verifier.parse(body_verifier_text());
    // A ringing tom at 1 s (tom 0.993), a dry hit at 3 s (0.0000), one at -21 dB at 5 s (0.38:
    // kept at the shipped threshold 0.3).
    const auto frames = frames_with({{1.0, -10.f}, {3.0, -120.f}, {5.0, -21.f}}, kBodyBand, rate,
                                    size_t(8 * rate / dsp::BandFrontend::hop_frames_for(rate)));
    std::vector<Candidate> notes{note_at(1.0, DrumClass::Kick),     note_at(1.0, DrumClass::TomMid),
                                 note_at(1.0, DrumClass::HiHatClosed), note_at(3.0, DrumClass::TomFloor),
                                 note_at(3.0, DrumClass::Snare),    note_at(5.0, DrumClass::TomHigh),
                                 note_at(5.0, DrumClass::Crash),    note_at(7.0, DrumClass::Kick)};
    const size_t dropped = verify_notes(notes, verifier, frames, rate);
    CHECK(dropped == 3);  // the hi-hat, the crash (0.0025) and the dry tom
    CHECK(times_of(notes, DrumClass::Kick) == std::vector<double>{1.0, 7.0});
    CHECK(times_of(notes, DrumClass::TomMid) == std::vector<double>{1.0});
    CHECK(times_of(notes, DrumClass::TomFloor).empty());
    CHECK(times_of(notes, DrumClass::TomHigh) == std::vector<double>{5.0});
    CHECK(times_of(notes, DrumClass::Snare) == std::vector<double>{3.0});  // 0.5: at the threshold, kept
    CHECK(times_of(notes, DrumClass::HiHatClosed).empty());
    CHECK(times_of(notes, DrumClass::Crash).empty());
    for (size_t i = 1; i < notes.size(); ++i) CHECK(notes[i - 1].note.time_s <= notes[i].note.time_s);

    // The threshold decides: at 0.5 the snare (exactly 0.5) stays and the -21 dB tom goes; above it the snare goes too.
    std::vector<Candidate> strict{note_at(3.0, DrumClass::Snare), note_at(5.0, DrumClass::TomHigh)};
    CHECK(verify_notes(strict, verifier, frames, rate, 0.5f) == 1);
    CHECK(times_of(strict, DrumClass::Snare) == std::vector<double>{3.0});
    CHECK(verify_notes(strict, verifier, frames, rate, 0.51f) == 1);
    CHECK(strict.empty());
  }
}

TEST_CASE("note verifier: hears the groups, and a note outside the recording hears the floor", "[transcribe]") {
  NoteVerifier verifier;
  verifier.parse(body_verifier_text());
  const double rate = 48000;
  const auto frames = frames_with({{1.0, -10.f}}, kBodyBand, rate, size_t(2 * rate / dsp::BandFrontend::hop_frames_for(rate)));
  const size_t n_frames = frames.size() / size_t(kBands);
  const auto p = verifier.hear(frames.data(), n_frames, hit_network_frame(1.0, rate));
  CHECK(p[0] == Approx(1 / (1 + std::exp(-6.0))));
  CHECK(p[1] == Approx(0.5));
  CHECK(p[kTomGroup] == Approx(1 / (1 + std::exp(-5.0))));
  // Past the end every frame is the floor, as is the onset's: no ring over it.
  const auto outside = verifier.hear(frames.data(), n_frames, int64_t(n_frames) + 500);
  CHECK(outside[kTomGroup] == Approx(1 / (1 + std::exp(-10.0))));
}

TEST_CASE("note verifier: a bad file is refused with its line", "[transcribe]") {
  auto refused = [](const std::string& text, const std::string& what) {
    NoteVerifier verifier;
    try {
      verifier.parse(text);
      FAIL("accepted: " << what);
    } catch (const std::runtime_error& e) {
      CHECK_THAT(e.what(), Catch::Contains(what) && Catch::Contains("note verifier"));
    }
    CHECK(!verifier.loaded());
  };
  refused(body_verifier_text("vdrum-metal-namer"), "vdrum-note-verifier");  // a metal namer's file
  refused(body_verifier_text("vdrum-note-verifier", 4), "group count does not match");
  NoteVerifier missing;
  CHECK_THROWS_WITH(missing.load("/nonexistent/note_verifier.txt"), Catch::Contains("note verifier /nonexistent/note_verifier.txt"));
}
