// vdrum-visualizer video IN.wav -o OUT.mp4: the whole pipeline in one command. vdrum-transcribe
// (a separate executable next to this one) turns the audio into a Standard MIDI File, which is
// then rendered with the audio like any other MIDI file: the file is the boundary, no recogniser
// code is linked here.
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "commands.hpp"
#include "render_job.hpp"
#include "vdrum/media/audio_file.hpp"

extern char** environ;

namespace vdrum::app {
namespace {

namespace fs = std::filesystem;

fs::path transcriber_path() {
  if (const char* env = std::getenv("VDRUM_TRANSCRIBE")) return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return (ec ? fs::path(".") : self.parent_path()) / "vdrum-transcribe";
}

void transcribe(const fs::path& exe, const std::string& wav, const std::string& mid, bool quiet) {
  std::vector<std::string> args{exe.string(), wav, "-o", mid};
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (quiet) posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot run " + exe.string());
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("vdrum-transcribe failed on " + wav + " (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

// A private temporary directory, removed with everything in it.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "vdrum-video-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a temporary directory");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

void register_video(CLI::App& app) {
  struct Args {
    std::string input;
    VideoJob job;
    DrummerOptions drummer;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("video", "Audio in, music video out: transcribe the drums with vdrum-transcribe, then render");
  cmd->add_option("input", a->input, "Audio file (WAV, FLAC, ...)")->required();
  cmd->add_option("-o,--output", a->job.output, "OUT.mp4 (or .mkv, .mov)")->required();
  a->job.add_to(*cmd);
  a->job.picture.add_to(*cmd);
  a->drummer.add_to(*cmd);
  cmd->callback([a] {
    a->job.picture.resolve();
    media::probe_audio(a->input);  // missing or unreadable audio: one line, before anything runs
    check_video_job(a->job);
    const fs::path exe = transcriber_path();
    if (access(exe.c_str(), X_OK) != 0)
      throw std::runtime_error(exe.string() + " not found: build the recogniser (VDRUM_BUILD_PLUGINS=ON) or set VDRUM_TRANSCRIBE");
    TempDir tmp;
    const std::string mid = (tmp.path / "drums.mid").string();
    transcribe(exe, a->input, mid, a->job.quiet);
    const anim::Animation anim = plan_song(mid, a->drummer, a->job.quiet);
    a->job.audio = a->input;
    render_video(anim, a->job);
  });
}

}  // namespace vdrum::app
