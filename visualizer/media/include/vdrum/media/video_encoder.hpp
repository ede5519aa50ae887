#pragma once
// Raw frames (planar YUV 4:2:0 or RGB) piped into the ffmpeg command-line tool, which encodes H.264
// (tagged BT.709, limited range) and muxes the audio.
// A writer thread feeds the pipe from a few frame buffers, so the caller renders the next frame
// while ffmpeg takes the last one (ffmpeg encodes in its own threads).
#include <array>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <sys/types.h>
#include <thread>
#include <vector>

namespace vdrum::media {

struct VideoOptions {
  int width = 1280, height = 720;
  int fps = 30;
  std::string audio_path;      // empty: no audio stream
  double duration_s = 0.0;     // the audio is cut (or padded with silence) to this length
  int crf = 20;
  std::string x264_preset = "ultrafast";  // a third of veryfast's CPU; files ~1.5x larger at crf 20
  int threads = 0;  // x264's threads; 0: ffmpeg's choice (1.5 a core)
  // Frames given as planar YUV 4:2:0 (BT.709, limited range: what is encoded, so ffmpeg converts
  // nothing), width * height * 3 / 2 bytes; else RGB, width * height * 3 bytes.
  bool yuv420_input = false;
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

  size_t frame_bytes() const { return buffers_[0].size(); }
  // Copies one frame (frame_bytes(), top row first) into the next free buffer and queues it for
  // ffmpeg; waits while every buffer is still being written. Throws if ffmpeg has gone.
  void write_frame(const uint8_t* frame);
  // Writes what is queued, closes the pipe and waits; throws with ffmpeg's last error line if it failed.
  void finish();

 private:
  static constexpr size_t kBuffers = 3;
  uint8_t* frame_buffer();  // the next free buffer (waits for one)
  void submit_frame();      // queues the filled frame_buffer()
  std::string error_text() const;
  void write_loop();
  void stop_writer();
  VideoOptions opt_;
  pid_t pid_ = -1;
  int in_fd_ = -1, err_fd_ = -1;
  std::thread err_reader_;
  std::string err_;
  std::array<std::vector<uint8_t>, kBuffers> buffers_;
  std::mutex mutex_;
  std::condition_variable changed_;
  size_t filled_ = 0, written_ = 0;  // frames handed over / frames written: buffer = count % kBuffers
  bool closing_ = false, write_failed_ = false;
  std::thread writer_;
};

}  // namespace vdrum::media
