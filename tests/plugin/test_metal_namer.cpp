// vdrum-transcribe's metal namer: the network against the training script's numbers, its file
// checks, and the rule that renames the song's hi-hat and cymbal notes.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hit_frames.hpp"
#include "metal_naming.hpp"
#include "vdrum/dsp/band_frontend.hpp"

using namespace vdrum;
using namespace vdrum::transcribe;
using dsp::DrumClass;
using test::frames_with;
using test::kBands;
using test::note_at;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

constexpr int kRingBand = 40;

// A one-layer namer that hears only how loud band kRingBand stays over the 270 ms after the onset's
// bin (x, dB against the onset's loudest band): ride = sigmoid((x + 20) / 2), closed hi-hat its
// opposite, the other three sounds 0.0025.
std::string ring_namer_text() {
  std::ostringstream t;
  t << "vdrum-metal-namer 1\nbins 2 0 3 3 96\nbands " << kBands << "\nfloor_db -120\nsounds 5\nnorm_mean";
  for (int i = 0; i < 2 * kBands; ++i) t << " 0";
  t << "\nnorm_scale";
  for (int i = 0; i < 2 * kBands; ++i) t << " 1";
  t << "\nlayers 1\ndense " << 2 * kBands << " 5 sigmoid\n";
  const int ring_input = kBands + kRingBand;
  const double w[5] = {-0.5, 0, 0, 0, 0.5};
  for (int o = 0; o < 5; ++o)
    for (int i = 0; i < 2 * kBands; ++i) t << (i == ring_input ? w[o] : 0.0) << ' ';
  t << "\n-10 -6 -6 -6 10\nend\n";
  return t.str();
}

// Six notes over hits whose rings the ring namer hears: -10 dB (ride 0.99, closed 0.007), -60 dB
// (the other way round), -19.6 dB (ride 0.55, closed 0.45: within the margin, and closed beats
// open and pedal). Each class's MIDI note is 60 + its index (not GM: the table's).
struct RingSong {
  explicit RingSong(double rate_hz) : rate(rate_hz) {
    namer.parse(ring_namer_text());
    const std::vector<test::BandHit> hits{{1.0, -10.f}, {3.0, -60.f}, {5.0, -19.6f}, {8.0, -10.f}};
    frames = frames_with(hits, kRingBand, rate, size_t(10 * rate / dsp::BandFrontend::hop_frames_for(rate)));
    for (int c = 0; c < dsp::kDrumClassCount; ++c) notes[size_t(c)] = uint8_t(60 + c);
    enabled.fill(true);
  }
  MetalNaming name(std::vector<Candidate>& named, MetalNamerUse use) const {
    return name_metals(named, use, namer, frames, rate, notes, enabled, 0.030);
  }
  double rate;
  MetalNamer namer;
  std::vector<float> frames;
  std::array<uint8_t, dsp::kDrumClassCount> notes{};
  std::array<bool, dsp::kDrumClassCount> enabled{};
  const std::vector<Candidate> song{note_at(1.0, DrumClass::HiHatClosed), note_at(3.0, DrumClass::Ride),
                                    note_at(5.0, DrumClass::HiHatPedal),  note_at(7.0, DrumClass::Kick),
                                    note_at(8.0, DrumClass::HiHatClosed), note_at(8.005, DrumClass::Crash)};
};
}  // namespace

TEST_CASE("metal namer: the C++ gives what the training script gives", "[transcribe]") {
  MetalNamer namer;
  namer.load(VDRUM_PLUGIN_TEST_DATA "/metal_namer_example.txt");
  REQUIRE(namer.bands() == kBands);
  std::istringstream io(slurp(VDRUM_PLUGIN_TEST_DATA "/metal_namer_example_io.txt"));
  std::string word;
  size_t n_frames = 0, bands = 0;
  io >> word >> n_frames >> bands;
  REQUIRE(word == "frames");
  REQUIRE(bands == size_t(kBands));
  std::vector<float> frames(n_frames * bands);
  for (float& v : frames) io >> v;
  int cases = 0;
  io >> word >> cases;
  REQUIRE(word == "cases");
  REQUIRE(cases >= 8);
  for (int c = 0; c < cases; ++c) {  // onsets before, inside and after the frames
    int64_t onset = 0;
    io >> onset;
    const auto p = namer.name(frames.data(), n_frames, onset);
    for (int s = 0; s < MetalNamer::kSoundCount; ++s) {
      float want = 0.f;
      io >> want;
      CAPTURE(onset, s);
      CHECK(p[size_t(s)] == Approx(want).margin(2e-5));
    }
  }
  REQUIRE(io);
}

TEST_CASE("metal namer: a bad file is refused with its line", "[transcribe]") {
  const std::string good = ring_namer_text();
  MetalNamer ok;
  ok.parse(good);
  CHECK(ok.loaded());
  auto refused = [](const std::string& text, const std::string& why) {
    MetalNamer namer;
    CAPTURE(why);
    CHECK_THROWS_WITH(namer.parse(text, "namer"), Catch::Contains(why));
    CHECK(!namer.loaded());
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    REQUIRE(s.find(from) != std::string::npos);
    return s.replace(s.find(from), from.size(), to);
  };
  refused("", "unexpected end of file");
  refused(with("vdrum-metal-namer 1", "vdrum-onset-net 2"), "expected 'vdrum-metal-namer'");
  refused(with("vdrum-metal-namer 1", "vdrum-metal-namer 2"), "unsupported format version");
  refused(with("bins 2 0 3 3 96", "bins 2 1 3 3 96"), "no bin holds the onset's frame");
  refused(with("bins 2 0 3 3 96", "bins 2 0 3 3 3"), "expected an integer in 4..");
  refused(with("bands 48", "bands 47"), "band count does not match");
  refused(with("sounds 5", "sounds 4"), "sound count does not match");
  refused(with("5 sigmoid", "5 tanh"), "activation must be");
  refused(with("5 sigmoid", "5 relu"), "hidden layers are relu, the last a sigmoid");
  refused(with("-10 -6 -6 -6 10", "-10 -6 -6 -6 0x10"), "not a finite number: '0x10'");
  refused(with("-10 -6 -6 -6 10", "-10 -6 -6 -6 1e999"), "not a finite number");
  refused(with("-10 -6 -6 -6 10", "-10 -6 -6 -6 1e300"), "not a finite float");
  refused(good.substr(0, good.size() - 4), "unexpected end of file");  // no "end"
  refused(good.substr(0, good.size() / 2), "file too short for the layer's weights");
  MetalNamer namer;
  CHECK_THROWS_WITH(namer.load(VDRUM_PLUGIN_TEST_DATA), Catch::Contains("not a file"));
  CHECK_THROWS_WITH(namer.load(VDRUM_PLUGIN_TEST_DATA "/no-such-namer.txt"), Catch::Contains("not a file"));
}

TEST_CASE("metal naming, all: a ringing hi-hat becomes a ride, a dry cymbal a closed hi-hat, the rest stays", "[transcribe]") {
  const double rate = GENERATE(44100.0, 96000.0);
  CAPTURE(rate);
  RingSong ring(rate);
  const std::vector<Candidate>& song = ring.song;
  std::vector<Candidate> named = song;
  const MetalNaming m = ring.name(named, MetalNamerUse::All);
  CHECK(m.moved == 3);    // 1 s to a ride, 3 s to a closed hi-hat, 8 s to a ride
  CHECK(m.renamed == 2);  // 5 s pedal to closed; 8.005 s crash to ride
  CHECK(m.merged == 1);   // 8.005 s: the same hit as 8 s, now both rides
  REQUIRE(named.size() == 5);
  auto is = [&](size_t i, double t, DrumClass cls) {
    CAPTURE(i, t);
    CHECK(named[i].note.time_s == t);
    CHECK(named[i].drum_class == int(cls));
    CHECK(named[i].group == dsp::group_of(cls));
    CHECK(int(named[i].note.note) == 60 + int(cls));
  };
  is(0, 1.0, DrumClass::Ride);
  is(1, 3.0, DrumClass::HiHatClosed);
  is(2, 5.0, DrumClass::HiHatClosed);
  CHECK(named[3].drum_class == int(DrumClass::Kick));  // not a metal: untouched
  CHECK(int(named[3].note.note) == 36);
  is(4, 8.0, DrumClass::Ride);

  // No enabled cymbal: nothing becomes one, and the hi-hat heard as a ride is left as it was.
  ring.enabled[size_t(DrumClass::Crash)] = ring.enabled[size_t(DrumClass::Ride)] = false;
  named = song;
  ring.name(named, MetalNamerUse::All);
  REQUIRE(named.size() == 6);
  CHECK(named[0].drum_class == int(DrumClass::HiHatClosed));
  CHECK(named[1].drum_class == int(DrumClass::HiHatClosed));
  CHECK(named[5].drum_class == int(DrumClass::Crash));  // a cymbal note left: its group has no name to give
  // With only the pedal hi-hat enabled of the hi-hats, a hi-hat is named a pedal one.
  ring.enabled.fill(true);
  ring.enabled[size_t(DrumClass::HiHatClosed)] = ring.enabled[size_t(DrumClass::HiHatOpen)] = false;
  named = song;
  ring.name(named, MetalNamerUse::All);
  CHECK(named[1].drum_class == int(DrumClass::HiHatPedal));
  CHECK(named[2].drum_class == int(DrumClass::HiHatPedal));
}

TEST_CASE("metal naming, cymbals: a cymbal is added on a ringing hi-hat, a dry one dropped, hi-hats keep their group", "[transcribe]") {
  const RingSong ring(44100.0);
  std::vector<Candidate> named = ring.song;
  const MetalNaming m = ring.name(named, MetalNamerUse::KeepHiHats);
  CHECK(m.moved == 0);
  CHECK(m.added == 2);    // rides at 1 s and 8 s
  CHECK(m.dropped == 1);  // 3 s: a ride note the namer hears as a closed hi-hat
  CHECK(m.renamed == 1);  // 8.005 s crash to ride
  CHECK(m.merged == 1);   // 8.005 s: the ride added at 8 s names that hit
  REQUIRE(named.size() == 6);
  const std::pair<double, DrumClass> want[] = {{1.0, DrumClass::HiHatClosed}, {1.0, DrumClass::Ride}, {5.0, DrumClass::HiHatPedal},
                                               {7.0, DrumClass::Kick},        {8.0, DrumClass::HiHatClosed}, {8.0, DrumClass::Ride}};
  for (size_t i = 0; i < named.size(); ++i) {
    CAPTURE(i);
    CHECK(named[i].note.time_s == want[i].first);
    CHECK(named[i].drum_class == int(want[i].second));
    CHECK(named[i].group == dsp::group_of(want[i].second));
  }
  // The hi-hats and the kick are the detector's notes as they were, their MIDI notes too.
  CHECK(int(named[0].note.note) == 42);
  CHECK(int(named[2].note.note) == 44);
  CHECK(int(named[3].note.note) == 36);
  CHECK(int(named[1].note.note) == 60 + int(DrumClass::Ride));
  // A hi-hat named open where the namer hears a closed one is named closed; a pedal one stays.
  std::vector<Candidate> hats{note_at(3.0, DrumClass::HiHatOpen), note_at(5.0, DrumClass::HiHatPedal)};
  const MetalNaming h = ring.name(hats, MetalNamerUse::KeepHiHats);
  CHECK(h.renamed == 1);
  REQUIRE(hats.size() == 2);
  CHECK(hats[0].drum_class == int(DrumClass::HiHatClosed));
  CHECK(int(hats[0].note.note) == 60 + int(DrumClass::HiHatClosed));
  CHECK(hats[1].drum_class == int(DrumClass::HiHatPedal));
  // Off changes nothing.
  named = ring.song;
  const MetalNaming off = ring.name(named, MetalNamerUse::Off);
  CHECK(off.added + off.dropped + off.moved + off.renamed + off.merged == 0);
  CHECK(named.size() == ring.song.size());
}
