// The vdrum-visualizer executable as a user runs it: snapshot and render outputs checked with
// ffprobe, and bad input giving a one-line error, a non-zero exit and no output file.
#include <catch2/catch.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace fs = std::filesystem;

namespace {

const std::string kExe = VDRUM_VISUALIZER;
const std::string kMidi = VDRUM_EXAMPLE_MIDI;

struct Result {
  int status = -1;
  std::string err, out;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A scratch directory per test case.
struct Scratch {
  fs::path dir;
  Scratch() {
    std::string t = (fs::temp_directory_path() / "vdrum-vis-test-XXXXXX").string();
    REQUIRE(mkdtemp(t.data()));
    dir = t;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path operator/(const std::string& n) const { return dir / n; }
  // Every file in the directory (to catch leftovers such as temporary partial files).
  std::vector<std::string> files() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
    return v;
  }
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

Result run(const std::string& args, const fs::path& scratch) {
  const fs::path err = scratch / "stderr.txt", out = scratch / "stdout.txt";
  const std::string cmd = args + " >" + quote(out.string()) + " 2>" + quote(err.string());
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.err = slurp(err);
  r.out = slurp(out);
  fs::remove(err);
  fs::remove(out);
  return r;
}

Result vis(const std::string& args, const Scratch& s) { return run(quote(kExe) + " " + args, s.dir); }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

void make_wav(const fs::path& p, double seconds) {
  const std::string cmd = "ffmpeg -loglevel error -y -f lavfi -i sine=frequency=220:duration=" + std::to_string(seconds) +
                          " -ac 2 -ar 44100 " + quote(p.string());
  REQUIRE(std::system(cmd.c_str()) == 0);
}

std::string ffprobe(const fs::path& video, const std::string& what) {
  Scratch s;
  const Result r = run("ffprobe -v error " + what + " -of default=noprint_wrappers=1:nokey=1 " + quote(video.string()), s.dir);
  REQUIRE(r.status == 0);
  return r.out;
}

// A one-line error, non-zero exit, the named output absent, nothing left in the directory.
void expect_clean_failure(const Result& r, const Scratch& s, const std::vector<std::string>& allowed_files) {
  INFO("stderr: " << r.err);
  CHECK(r.status != 0);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.rfind("vdrum-visualizer: error: ", 0) == 0);
  auto f = s.files();
  std::sort(f.begin(), f.end());
  auto a = allowed_files;
  std::sort(a.begin(), a.end());
  CHECK(f == a);
}

}  // namespace

TEST_CASE("snapshot writes a PNG of the requested size", "[cli][render]") {
  Scratch s;
  const fs::path png = s / "frame.png";
  const Result r = vis("snapshot " + quote(kMidi) + " --at 2.5 -o " + quote(png.string()) + " --size 320x240 -q", s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string data = slurp(png);
  REQUIRE(data.size() > 1000);
  CHECK(data.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  auto be32 = [&](size_t at) {
    return (static_cast<uint32_t>(static_cast<uint8_t>(data[at])) << 24) | (static_cast<uint8_t>(data[at + 1]) << 16) |
           (static_cast<uint8_t>(data[at + 2]) << 8) | static_cast<uint8_t>(data[at + 3]);
  };
  CHECK(be32(16) == 320);
  CHECK(be32(20) == 240);
  CHECK(s.files().size() == 1);  // no temporary file left beside it
}

TEST_CASE("render writes a video with the audio's duration, every frame, and an audio stream", "[cli][render]") {
  Scratch s;
  make_wav(s / "song.wav", 3.0);
  const fs::path mp4 = s / "out.mp4";
  const Result r = vis("render " + quote(kMidi) + " --audio " + quote((s / "song.wav").string()) + " -o " +
                           quote(mp4.string()) + " --size 320x180 --fps 15 --camera auto",
                       s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("frame 45/45") != std::string::npos);  // progress reached the end
  CHECK(std::stoi(ffprobe(mp4, "-select_streams v:0 -count_frames -show_entries stream=nb_read_frames")) == 45);
  CHECK(ffprobe(mp4, "-select_streams v:0 -show_entries stream=width,height") == "320\n180\n");
  CHECK(ffprobe(mp4, "-select_streams a:0 -show_entries stream=codec_type") == "audio\n");
  CHECK(std::stod(ffprobe(mp4, "-show_entries format=duration")) == Approx(3.0).margin(0.1));
  std::vector<std::string> f = s.files();
  std::sort(f.begin(), f.end());
  CHECK(f == std::vector<std::string>{"out.mp4", "song.wav"});
}

// A picture as 8-bit RGB, decoded by ffmpeg (a PNG, or frame `frame` of a video, converted as its
// colour tags say).
std::vector<uint8_t> decode_rgb(const fs::path& in, int frame, const Scratch& s) {
  const fs::path raw = s / "decoded.rgb";
  const std::string select = frame < 0 ? "" : " -vf 'select=eq(n\\," + std::to_string(frame) + ")' -frames:v 1";
  REQUIRE(std::system(("ffmpeg -loglevel error -y -i " + quote(in.string()) + select + " -f rawvideo -pix_fmt rgb24 " +
                       quote(raw.string()))
                          .c_str()) == 0);
  const std::string data = slurp(raw);
  fs::remove(raw);
  return {data.begin(), data.end()};
}

TEST_CASE("render's video has the snapshot's colours: tagged BT.709 limited range (YUV from the GPU, or RGB converted)", "[cli][render]") {
  // 320 wide: the renderer's YUV 4:2:0 pass; 318 (not a multiple of 4): RGB converted by ffmpeg.
  for (const std::string size : {"320x180", "318x180"}) {
    INFO(size);
    Scratch s;
    const fs::path mp4 = s / "out.mp4", png = s / "frame.png";
    Result r = vis("render " + quote(kMidi) + " -o " + quote(mp4.string()) + " --size " + size +
                       " --fps 10 --duration 2 --camera front -q",
                   s);
    INFO(r.err);
    REQUIRE(r.status == 0);
    r = vis("snapshot " + quote(kMidi) + " --at 1.5 --camera front --size " + size + " -o " + quote(png.string()) + " -q", s);
    REQUIRE(r.status == 0);
    CHECK(ffprobe(mp4, "-select_streams v:0 -show_entries stream=pix_fmt,color_range,color_space,color_transfer,color_primaries") ==
          "yuv420p\ntv\nbt709\nbt709\nbt709\n");
    const std::vector<uint8_t> want = decode_rgb(png, -1, s), got = decode_rgb(mp4, 15, s);  // frame 15: 1.5 s
    REQUIRE(want.size() == got.size());
    REQUIRE(want.size() == static_cast<size_t>(std::stoi(size.substr(0, 3))) * 180 * 3);
    double abs_err = 0, mean_err[3] = {0, 0, 0};
    for (size_t i = 0; i < want.size(); ++i) {
      abs_err += std::abs(got[i] - want[i]);
      mean_err[i % 3] += got[i] - want[i];
    }
    const double n = static_cast<double>(want.size() / 3);
    abs_err /= 3 * n;
    // Mistagged (BT.601, full range) the same video decodes ~9 levels off, the means 6-8 off.
    CHECK(abs_err < 3.5);  // x264 at crf 20 and chroma subsampling
    for (double e : mean_err) CHECK(std::abs(e / n) < 2.5);
  }
}

TEST_CASE("render --png-dir writes one PNG per frame", "[cli][render]") {
  Scratch s;
  const Result r = vis("render " + quote(kMidi) + " --png-dir " + quote((s / "frames").string()) +
                           " --size 160x90 --fps 10 --duration 0.5 -q",
                       s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  int n = 0;
  for (const auto& e : fs::directory_iterator(s / "frames")) n += e.path().extension() == ".png";
  CHECK(n == 5);
  CHECK(fs::exists(s / "frames" / "frame_000001.png"));
  CHECK(fs::exists(s / "frames" / "frame_000005.png"));
}

// Every picture of a video or of a PNG sequence (ffmpeg's input pattern), as 8-bit RGB frames.
std::vector<std::vector<uint8_t>> decode_frames(const std::string& input, size_t frame_bytes, const Scratch& s) {
  const std::vector<uint8_t> all = decode_rgb(input, -1, s);
  REQUIRE(all.size() % frame_bytes == 0);
  std::vector<std::vector<uint8_t>> frames;
  for (size_t at = 0; at < all.size(); at += frame_bytes) frames.emplace_back(all.begin() + at, all.begin() + at + frame_bytes);
  return frames;
}

double squared_difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return d;
}

TEST_CASE("render draws the same frames with two render threads as with one, and hands them on in order", "[cli][render]") {
  Scratch s;
  const std::string common = " --size 320x180 --fps 15 --duration 3 --camera auto -q";
  for (const std::string threads : {"1", "2"}) {
    const Result r = vis("render " + quote(kMidi) + " --png-dir " + quote((s / ("png" + threads)).string()) +
                             " --render-threads " + threads + common,
                         s);
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  int compared = 0;
  for (const auto& e : fs::directory_iterator(s / "png1")) {
    INFO(e.path().filename());
    CHECK(slurp(e.path()) == slurp(s / "png2" / e.path().filename()));
    ++compared;
  }
  CHECK(compared == 45);

  // The video of two threads: each decoded frame is nearer its own picture than the pictures
  // before and after it, wherever those differ from it by a tenth of the coding noise or more.
  const Result r = vis("render " + quote(kMidi) + " -o " + quote((s / "v.mp4").string()) + " --render-threads 2" + common, s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const size_t bytes = 320 * 180 * 3;
  const auto want = decode_frames((s / "png1" / "frame_%06d.png").string(), bytes, s);
  const auto got = decode_frames((s / "v.mp4").string(), bytes, s);
  REQUIRE(want.size() == 45);
  REQUIRE(got.size() == 45);
  int distinct = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    const double own = squared_difference(got[i], want[i]);
    for (size_t j : {i - 1, i + 1}) {
      if (j >= want.size() || squared_difference(want[i], want[j]) < own / 10) continue;
      INFO("frame " << i << " against " << j);
      CHECK(own < squared_difference(got[i], want[j]));
      ++distinct;
    }
  }
  CHECK(distinct > 60);  // of 88 pairs
}

TEST_CASE("bad input: one line, non-zero exit, no output file", "[cli]") {
  Scratch s;
  std::ofstream(s / "bad.mid") << "MThd\0\0\0\6garbage that is no MIDI file";
  std::ofstream(s / "notaudio.wav") << "this is text";
  const std::string out = quote((s / "out.mp4").string());
  const std::vector<std::string> inputs{"bad.mid", "notaudio.wav"};
  SECTION("malformed MIDI") {
    expect_clean_failure(vis("render " + quote((s / "bad.mid").string()) + " -o " + out + " -q", s), s, inputs);
    expect_clean_failure(vis("snapshot " + quote((s / "bad.mid").string()) + " --at 1 -o " + quote((s / "f.png").string()), s), s, inputs);
  }
  SECTION("missing audio") {
    expect_clean_failure(vis("render " + quote(kMidi) + " --audio " + quote((s / "nope.wav").string()) + " -o " + out, s), s, inputs);
  }
  SECTION("unreadable audio") {
    const Result r = vis("render " + quote(kMidi) + " --audio " + quote((s / "notaudio.wav").string()) + " -o " + out, s);
    expect_clean_failure(r, s, inputs);
    CHECK(r.err.find("cannot read audio") != std::string::npos);
  }
  SECTION("unknown option") {
    expect_clean_failure(vis("render " + quote(kMidi) + " -o " + out + " --bogus", s), s, inputs);
    expect_clean_failure(vis("frobnicate", s), s, inputs);
  }
  SECTION("a path that cannot be written") {
    expect_clean_failure(vis("render " + quote(kMidi) + " -o " + quote((s / "no/such/dir/out.mp4").string()) + " -q", s), s, inputs);
    expect_clean_failure(vis("snapshot " + quote(kMidi) + " --at 1 -o /proc/vdrum.png -q", s), s, inputs);
  }
  SECTION("a video type ffmpeg is not asked to write") {
    expect_clean_failure(vis("render " + quote(kMidi) + " -o " + quote((s / "out.avi").string()), s), s, inputs);
  }
  SECTION("no OpenGL (Mesa's drivers not found)") {
    const Result r = run("LIBGL_DRIVERS_PATH=/nonexistent " + quote(kExe) + " render " + quote(kMidi) + " -o " + out + " -q", s.dir);
    expect_clean_failure(r, s, inputs);
    CHECK(r.err.find("no OpenGL") != std::string::npos);
  }
  SECTION("a bad size") {
    expect_clean_failure(vis("render " + quote(kMidi) + " -o " + out + " --size 12x", s), s, inputs);
  }
  SECTION("an unknown x264 preset") {
    const Result r = vis("render " + quote(kMidi) + " -o " + out + " --x264-preset warp", s);
    expect_clean_failure(r, s, inputs);
    CHECK(r.err.find("--x264-preset warp") != std::string::npos);
  }
}

TEST_CASE("an interrupted render leaves no video behind", "[cli][render]") {
  Scratch s;
  const std::string mp4 = (s / "long.mp4").string();
  std::vector<std::string> args{kExe, "render", kMidi, "-o", mp4, "--size", "320x180", "-q"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  REQUIRE(posix_spawn(&pid, kExe.c_str(), nullptr, nullptr, argv.data(), environ) == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(!(WIFEXITED(status) && WEXITSTATUS(status) == 0));
  CHECK(s.files().empty());
}

TEST_CASE("video: audio in, video out through vdrum-transcribe (or a clear error without it)", "[cli][render]") {
  Scratch s;
  make_wav(s / "in.wav", 2.0);
  const fs::path transcriber = fs::path(kExe).parent_path() / "vdrum-transcribe";
  const std::string out = quote((s / "out.mp4").string());
  {
    const Result r = run("VDRUM_TRANSCRIBE=/nonexistent/vdrum-transcribe " + quote(kExe) + " video " +
                             quote((s / "in.wav").string()) + " -o " + out,
                         s.dir);
    expect_clean_failure(r, s, {"in.wav"});
    CHECK(r.err.find("vdrum-transcribe not found") != std::string::npos);
  }
  expect_clean_failure(vis("video " + quote((s / "missing.wav").string()) + " -o " + out, s), s, {"in.wav"});
  if (!fs::exists(transcriber)) {
    WARN("vdrum-transcribe not built: the full pipeline is not tested here");
    return;
  }
  const Result r = vis("video " + quote((s / "in.wav").string()) + " -o " + out + " --size 160x90 --fps 10 -q", s);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(std::stoi(ffprobe(s / "out.mp4", "-select_streams v:0 -count_frames -show_entries stream=nb_read_frames")) == 20);
  CHECK(ffprobe(s / "out.mp4", "-select_streams a:0 -show_entries stream=codec_type") == "audio\n");
}

TEST_CASE("play opens a window (under Xvfb) and runs for the time asked", "[cli][window]") {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
    WARN("xvfb-run not installed: the window path is not tested");
    return;
  }
  Scratch s;
  const Result r = run("xvfb-run -a -s '-screen 0 800x600x24' " + quote(kExe) + " play " + quote(kMidi) +
                           " --seconds 2 --size 320x240",
                       s.dir);
  INFO(r.err);
  CHECK(r.status == 0);
  const auto at = r.err.find(" frames in ");
  REQUIRE(at != std::string::npos);
  const long frames = std::stol(r.err.substr(r.err.rfind(':', at) + 2));
  CHECK(frames > 10);
}
