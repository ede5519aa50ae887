// vdrum-visualizer render IN.mid [--audio IN.wav] -o OUT.mp4 [--size 1280x720] [--fps 30]
//                                [--png-dir DIR] [--camera auto|front|drummer|overhead|side]
#include <memory>

#include "commands.hpp"
#include "render_job.hpp"

namespace vdrum::app {

void register_render(CLI::App& app) {
  struct Args {
    std::string input;
    VideoJob job;
    DrummerOptions drummer;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("render", "Render a MIDI drum track to a music video (offscreen, no display needed)");
  cmd->add_option("input", a->input, "Standard MIDI File")->required()->check(CLI::ExistingFile);
  cmd->add_option("--audio", a->job.audio, "Audio to mux into the video (sets its length)")->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->job.output, "OUT.mp4 (or .mkv, .mov)");
  cmd->add_option("--png-dir", a->job.png_dir, "Write the frames as PNG files into DIR instead of a video");
  cmd->add_option("--x264-preset", a->job.x264_preset, "x264 speed preset: ultrafast (fastest, larger file) ... veryslow")
      ->default_val(a->job.x264_preset);
  a->job.add_to(*cmd);
  a->job.picture.add_to(*cmd);
  a->drummer.add_to(*cmd);
  cmd->callback([a] {
    a->job.picture.resolve();
    check_video_job(a->job);
    const anim::Animation anim = plan_song(a->input, a->drummer, a->job.quiet);
    render_video(anim, a->job);
  });
}

}  // namespace vdrum::app
