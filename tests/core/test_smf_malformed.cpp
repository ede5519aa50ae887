// Malformed files are refused with a message that names what is wrong and where.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "smf_bytes.hpp"
#include "vdrum/smf.hpp"

using namespace vdrum;
using namespace smf_bytes;

namespace {

// Parses and returns the error; fails the test if the file is accepted.
SmfError refused(const Bytes& b) {
  try {
    parse_smf(b.data(), b.size());
  } catch (const SmfError& e) {
    return e;
  }
  FAIL("accepted a malformed file");
  return SmfError("", 0);
}

const Bytes kEnd{0x00, 0xFF, 0x2F, 0x00};

}  // namespace

TEST_CASE("a bad header is refused", "[smf][malformed]") {
  CHECK_THAT(refused({}).what(), Catch::Contains("too short"));
  CHECK_THAT(refused(Bytes(4096, 0)).what(), Catch::Contains("no 'MThd' header"));
  CHECK(refused(Bytes(4096, 0)).offset() == 0);
  Bytes short_len = header(0, 1, 96);
  short_len[7] = 2;
  CHECK_THAT(refused(cat({short_len, track({0x00, 0xFF, 0x2F, 0x00})})).what(), Catch::Contains("shorter than 6"));
  CHECK_THAT(refused(cat({header(3, 1, 96), track({0x00, 0xFF, 0x2F, 0x00})})).what(),
             Catch::Contains("unknown MIDI file format 3"));
  CHECK_THAT(refused(cat({header(0, 1, 0), track({0x00, 0xFF, 0x2F, 0x00})})).what(), Catch::Contains("division"));
  CHECK_THAT(refused(cat({header(0, 0, 96)})).what(), Catch::Contains("no tracks"));
  Bytes huge_header = header(0, 1, 96);
  huge_header[4] = 0x7F;
  CHECK_THAT(refused(huge_header).what(), Catch::Contains("past the end"));
}

TEST_CASE("truncated files and lengths past the end are refused", "[smf][malformed]") {
  const Bytes good = cat({header(0, 1, 96), track({0x00, 0x99, 36, 100, 0x10, 0x89, 36, 0, 0x00, 0xFF, 0x2F, 0x00})});
  REQUIRE_NOTHROW(parse_smf(good.data(), good.size()));
  // Cut the file at every length: each cut is refused, none crashes.
  for (size_t n = 0; n < good.size(); ++n) {
    INFO("cut at " << n);
    Bytes cut(good.begin(), good.begin() + long(n));
    CHECK_THROWS_AS(parse_smf(cut.data(), cut.size()), SmfError);
  }
  // A track whose chunk length claims far more than the file holds.
  Bytes liar = good;
  liar[14 + 4] = 0x40;
  const SmfError e = refused(liar);
  CHECK_THAT(e.what(), Catch::Contains("past the end of the file"));
  CHECK(e.offset() == 18);
  // The header announces more tracks than the file holds.
  CHECK_THAT(refused(cat({header(1, 3, 96), track({0x00, 0xFF, 0x2F, 0x00})})).what(),
             Catch::Contains("announces 3 tracks and the file holds 1"));
}

TEST_CASE("an event running past its track is refused even if the file goes on", "[smf][malformed]") {
  // The note-on's data would be read from the next chunk: refused.
  const Bytes f = cat({header(1, 2, 96), track({0x00, 0x99, 36}), track({0x00, 0xFF, 0x2F, 0x00})});
  CHECK_THAT(refused(f).what(), Catch::Contains("track 0 is truncated"));
  const Bytes meta = cat({header(0, 1, 96), track({0x00, 0xFF, 0x01, 0x7F, 'a'})});
  CHECK_THAT(refused(meta).what(), Catch::Contains("meta event of 127 bytes runs past the end of the track"));
}

TEST_CASE("absurd variable-length numbers and stray bytes are refused", "[smf][malformed]") {
  const Bytes vlq = cat({header(0, 1, 96), track({0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0x99, 36, 100})});
  const SmfError e = refused(vlq);
  CHECK_THAT(e.what(), Catch::Contains("variable-length number longer than 4 bytes"));
  CHECK(e.offset() == 22);
  const Bytes sysex_len = cat({header(0, 1, 96), track({0x00, 0xF0, 0x8F, 0xFF, 0xFF, 0x7F})});
  CHECK_THAT(refused(sysex_len).what(), Catch::Contains("sysex event of"));
  const Bytes no_status = cat({header(0, 1, 96), track({0x00, 36, 100})});
  CHECK_THAT(refused(no_status).what(), Catch::Contains("no running status"));
  const Bytes realtime = cat({header(0, 1, 96), track({0x00, 0xF8, 0x00, 0xFF, 0x2F, 0x00})});
  CHECK_THAT(refused(realtime).what(), Catch::Contains("not allowed in a MIDI file"));
  const Bytes high_data = cat({header(0, 1, 96), track({0x00, 0x99, 36, 0xC0})});
  CHECK_THAT(refused(high_data).what(), Catch::Contains("top bit set"));
}

TEST_CASE("read_smf names the file, and refuses what is not a file", "[smf][malformed]") {
  CHECK_THROWS_WITH(read_smf("/nonexistent/song.mid"), Catch::Contains("/nonexistent/song.mid: cannot open"));
  const auto zeros = std::filesystem::temp_directory_path() / "vdrum_zeros.mid";
  {
    std::ofstream f(zeros, std::ios::binary);
    const std::string z(1000, '\0');
    f << z;
  }
  CHECK_THROWS_WITH(read_smf(zeros.string()), Catch::StartsWith(zeros.string() + ": not a Standard MIDI File"));
  std::filesystem::remove(zeros);
  CHECK_THROWS(read_smf(std::filesystem::temp_directory_path().string()));
}
