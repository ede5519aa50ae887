#include "vdrum/media/video_encoder.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace vdrum::media {

std::string container_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".mp4" || ext == ".m4v") return "mp4";
  if (ext == ".mkv") return "matroska";
  if (ext == ".mov") return "mov";
  return "";
}

VideoEncoder::VideoEncoder(const std::string& path, const std::string& container_path, const VideoOptions& opt)
    : opt_(opt) {
  const std::string container = container_for(container_path);
  if (container.empty()) throw std::runtime_error(container_path + ": unsupported video file type (use .mp4, .mkv or .mov)");
  std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg must give EPIPE, not kill us
  std::vector<std::string> args{opt.ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                "-f", "rawvideo", "-pix_fmt", opt.yuv420_input ? "yuv420p" : "rgb24",
                                "-s", std::to_string(opt.width) + "x" + std::to_string(opt.height),
                                "-framerate", std::to_string(opt.fps), "-i", "pipe:0"};
  if (!opt.audio_path.empty()) args.insert(args.end(), {"-i", opt.audio_path});
  args.insert(args.end(), {"-map", "0:v:0"});
  if (!opt.audio_path.empty()) args.insert(args.end(), {"-map", "1:a:0", "-c:a", "aac", "-aac_coder", "fast", "-b:a", "192k", "-af", "apad"});
  // RGB is converted with the BT.709 matrix to the limited range: the picture is tagged so either way.
  if (!opt.yuv420_input) args.insert(args.end(), {"-vf", "scale=out_color_matrix=bt709:out_range=tv"});
  if (opt.threads > 0) args.insert(args.end(), {"-threads", std::to_string(opt.threads)});
  args.insert(args.end(), {"-c:v", "libx264", "-preset", opt.x264_preset, "-crf", std::to_string(opt.crf),
                           "-pix_fmt", "yuv420p", "-colorspace", "bt709", "-color_primaries", "bt709",
                           "-color_trc", "bt709", "-color_range", "tv"});
  if (opt.duration_s > 0) args.insert(args.end(), {"-t", std::to_string(opt.duration_s)});
  if (container == "mp4" || container == "mov") args.insert(args.end(), {"-movflags", "+faststart"});
  args.insert(args.end(), {"-f", container, path});

  int in_pipe[2], err_pipe[2];
  if (pipe(in_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("cannot start ffmpeg: no pipes");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in_pipe[0], 0);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&fa, in_pipe[1]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawnp(&pid_, opt.ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(in_pipe[0]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(in_pipe[1]);
    close(err_pipe[0]);
    pid_ = -1;
    throw std::runtime_error("cannot run " + opt.ffmpeg + " (" + std::strerror(rc) + "): install ffmpeg");
  }
  in_fd_ = in_pipe[1];
  err_fd_ = err_pipe[0];
  err_reader_ = std::thread([this] {
    char buf[512];
    ssize_t n;
    while ((n = read(err_fd_, buf, sizeof buf)) > 0)
      if (err_.size() < 16384) err_.append(buf, static_cast<size_t>(n));
  });
  const size_t pixels = static_cast<size_t>(opt.width) * opt.height;
  for (auto& b : buffers_) b.resize(opt.yuv420_input ? pixels * 3 / 2 : pixels * 3);
  writer_ = std::thread([this] { write_loop(); });
}

void VideoEncoder::write_loop() {
  const size_t size = buffers_[0].size();
  for (;;) {
    const uint8_t* p = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return written_ < filled_ || closing_; });
      if (written_ == filled_) return;  // closing, all written
      p = buffers_[written_ % kBuffers].data();
    }
    size_t left = size;
    while (left > 0) {
      const ssize_t n = write(in_fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        std::lock_guard<std::mutex> lock(mutex_);
        write_failed_ = true;
        changed_.notify_all();
        return;
      }
      p += n;
      left -= static_cast<size_t>(n);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++written_;
    changed_.notify_all();
  }
}

void VideoEncoder::stop_writer() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    changed_.notify_all();
  }
  writer_.join();
}

std::string VideoEncoder::error_text() const {
  std::string s = err_;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  const size_t nl = s.rfind('\n');
  s = nl == std::string::npos ? s : s.substr(nl + 1);
  return s.empty() ? "ffmpeg failed" : "ffmpeg: " + s;
}

uint8_t* VideoEncoder::frame_buffer() {
  bool failed = false;
  size_t slot = 0;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return filled_ - written_ < kBuffers || write_failed_; });
    failed = write_failed_;
    slot = filled_ % kBuffers;
  }
  if (failed) {
    finish();  // collects ffmpeg's message, throws
    throw std::runtime_error("ffmpeg stopped reading frames");
  }
  return buffers_[slot].data();
}

void VideoEncoder::submit_frame() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++filled_;
  changed_.notify_all();
}

void VideoEncoder::write_frame(const uint8_t* frame) {
  std::memcpy(frame_buffer(), frame, buffers_[0].size());
  submit_frame();
}

void VideoEncoder::finish() {
  if (pid_ < 0) return;
  stop_writer();  // writes what is queued (or has failed)
  if (in_fd_ >= 0) close(in_fd_);
  in_fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (err_reader_.joinable()) err_reader_.join();
  close(err_fd_);
  err_fd_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(error_text());
  if (write_failed_) throw std::runtime_error("ffmpeg stopped reading frames");
}

VideoEncoder::~VideoEncoder() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);  // a writer blocked on the pipe gets EPIPE
    stop_writer();
    if (in_fd_ >= 0) close(in_fd_);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  if (err_reader_.joinable()) err_reader_.join();
  if (err_fd_ >= 0) close(err_fd_);
}

}  // namespace vdrum::media
