#pragma once
// What the picture-making subcommands share (render, snapshot, video, play): picture options,
// the offscreen stage, and the render loop that samples the animation and encodes frames.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "vdrum/animation/animation.hpp"
#include "vdrum/render/director.hpp"

namespace vdrum::app {

struct PictureOptions {
  std::string size = "1280x720";
  std::string camera = "auto";
  int samples = 0;  // 0: FXAA, 1: none, 2+: MSAA
  int width = 1280, height = 720;  // from `size`
  void add_to(CLI::App& cmd);
  void resolve();  // parses size and camera; throws std::runtime_error (one line)
};

// The camera for a song: the director (auto) or a fixed preset.
render::CameraDirector make_director(const anim::Animation& a, const std::string& camera);

struct VideoJob {
  std::string output;    // OUT.mp4 (or empty with png_dir)
  std::string png_dir;   // frames as DIR/frame_000001.png instead of a video
  std::string audio;     // muxed into the video; sets the length
  int fps = 30;
  std::string x264_preset = "ultrafast";  // ultrafast ... veryslow: CPU against file size
  double max_duration_s = 0.0;  // 0: the whole song
  int render_threads = 0;       // frames drawn at once by a software rasteriser (1 or 2); 0: 2 with two cores
  PictureOptions picture;
  bool quiet = false;
  void add_to(CLI::App& cmd);   // --fps, --duration, --render-threads, --quiet
};

// The checks render_video starts with (outputs writable, file type known, audio readable), to run
// before planning so that a bad command line fails at once with one line.
void check_video_job(const VideoJob& job);

// Checks the outputs and the audio before any work, renders offscreen with EGL, encodes with
// ffmpeg; the video appears under its name only when complete. On a software rasteriser, frames
// are drawn by job.render_threads contexts side by side (each takes the next frame not yet taken)
// and handed on in order.
void render_video(const anim::Animation& a, const VideoJob& job);

// The output length: the audio's, else the animation's plus a short tail.
double video_duration_s(const anim::Animation& a, const std::string& audio, double max_s);

}  // namespace vdrum::app
