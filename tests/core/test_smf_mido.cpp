// The reader against python3-mido on the real songs of Debian's openttd-openmsx.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "vdrum/smf.hpp"

namespace fs = std::filesystem;

namespace {

struct MidoReference {
  int format = -1, tracks = -1, ticks_per_beat = -1;
  double length_s = 0;
  std::vector<vdrum::NoteEvent> notes;
};

MidoReference load_reference(const fs::path& p) {
  std::ifstream f(p);
  REQUIRE(f);
  MidoReference r;
  std::string line;
  std::getline(f, line);
  std::istringstream h(line.substr(1));
  h >> r.format >> r.tracks >> r.ticks_per_beat >> r.length_s;
  while (std::getline(f, line)) {
    std::istringstream row(line);
    double t;
    int ch, note, vel;
    row >> t >> ch >> note >> vel;
    r.notes.push_back({t, -1, 0.0, uint8_t(ch), uint8_t(note), uint8_t(vel)});
  }
  return r;
}

}  // namespace

TEST_CASE("every openmsx song reads as python3-mido reads it", "[smf][mido]") {
  std::vector<fs::path> songs;
  for (const auto& e : fs::directory_iterator(OPENMSX_DIR))
    if (e.path().extension() == ".mid") songs.push_back(e.path());
  std::sort(songs.begin(), songs.end());
  REQUIRE(songs.size() >= 30);  // openttd-openmsx 0.4.2 ships 34 songs

  size_t total_notes = 0, drum_notes = 0;
  for (const fs::path& song : songs) {
    INFO(song.filename().string());
    const MidoReference ref = load_reference(fs::path(MIDO_REFERENCE_DIR) / (song.stem().string() + ".tsv"));
    const vdrum::MidiSong s = vdrum::read_smf(song.string());
    CHECK(s.format == ref.format);
    CHECK(s.track_count == ref.tracks);
    CHECK(s.ticks_per_quarter == ref.ticks_per_beat);
    CHECK(s.duration_s == Approx(ref.length_s).margin(1e-6));
    REQUIRE(s.notes.size() == ref.notes.size());
    for (size_t i = 0; i < s.notes.size(); ++i) {
      const auto &a = s.notes[i], &b = ref.notes[i];
      if (std::abs(a.time_s - b.time_s) > 1e-6 || a.channel != b.channel || a.note != b.note ||
          a.velocity != b.velocity) {
        FAIL("note " << i << ": ours " << a.time_s << " s ch " << int(a.channel) << " note " << int(a.note)
                     << " vel " << int(a.velocity) << ", mido " << b.time_s << " s ch " << int(b.channel)
                     << " note " << int(b.note) << " vel " << int(b.velocity));
      }
      if (a.channel == vdrum::kGmDrumChannel) ++drum_notes;
    }
    total_notes += s.notes.size();
  }
  CHECK(total_notes > 10000);
  CHECK(drum_notes > 1000);
}
