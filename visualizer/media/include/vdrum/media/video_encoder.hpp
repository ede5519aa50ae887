#pragma once
// Raw RGB frames piped into the ffmpeg command-line tool, which encodes H.264 and muxes the audio.
#include <cstdint>
#include <string>
#include <sys/types.h>
#include <thread>

namespace vdrum::media {

struct VideoOptions {
  int width = 1280, height = 720;
  int fps = 30;
  std::string audio_path;      // empty: no audio stream
  double duration_s = 0.0;     // the audio is cut (or padded with silence) to this length
  int crf = 20;
  std::string x264_preset = "veryfast";
  std::string ffmpeg = "ffmpeg";
};

// The ffmpeg container name for a file name's extension (".mp4" -> "mp4", ".mkv" -> "matroska",
// ".mov" -> "mov"); empty when the extension is not one of those.
std::string container_for(const std::string& path);

class VideoEncoder {
 public:
  // Starts ffmpeg writing to `path` (normally an AtomicOutput's temporary name; the container is
  // chosen from `container_path`'s extension). Throws std::runtime_error if ffmpeg cannot run.
  VideoEncoder(const std::string& path, const std::string& container_path, const VideoOptions& opt);
  ~VideoEncoder();  // kills ffmpeg if finish() was not reached
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // One frame, width * height * 3 bytes, top row first. Throws if ffmpeg has gone.
  void write_frame(const uint8_t* rgb);
  // Closes the pipe and waits; throws with ffmpeg's last error line if it failed.
  void finish();

 private:
  std::string error_text() const;
  VideoOptions opt_;
  pid_t pid_ = -1;
  int in_fd_ = -1, err_fd_ = -1;
  std::thread err_reader_;
  std::string err_;
};

}  // namespace vdrum::media
