#pragma once
// Keeping the picture on the audio clock. The render loop asks anim_time(now) every frame; a
// separate thread feeds update(now, audio position) a hundred times a second. Small errors (the
// two clocks drifting apart, jitter in the reported position) are corrected gradually, so the
// motion stays smooth; large ones (a relocation, a stall, transport starting) are corrected at once.
// A plain class: tests drive it with a simulated audio clock.
#include <atomic>
#include <functional>
#include <thread>

namespace vdrum::media {

class PlaybackSync {
 public:
  struct Params {
    double jump_threshold_s = 0.08;  // errors above this snap (a relocation, a glitch)
    double gain = 0.05;              // fraction of a small error removed per update
  };
  PlaybackSync() = default;
  explicit PlaybackSync(const Params& p) : params_(p) {}

  // The audio position (seconds, as heard) read at wall time wall_s; rolling = playing.
  void update(double wall_s, double audio_s, bool rolling);
  // The song time to draw at wall time wall_s. Thread-safe against update().
  double anim_time(double wall_s) const;

  long jumps() const { return jumps_.load(); }
  double last_error_s() const { return last_error_s_.load(); }

 private:
  Params params_;
  std::atomic<double> offset_s_{0.0};   // anim = wall - offset while rolling
  std::atomic<double> frozen_s_{0.0};   // anim while stopped
  std::atomic<bool> rolling_{false};
  std::atomic<bool> started_{false};
  std::atomic<long> jumps_{0};
  std::atomic<double> last_error_s_{0.0};
};

// What the sync thread reads: where the audio is, as heard, and whether it plays.
class AudioClock {
 public:
  virtual ~AudioClock() = default;
  virtual double position_s() const = 0;
  virtual bool rolling() const = 0;
};

// Seconds on the monotonic clock.
double monotonic_s();

// The thread that feeds a PlaybackSync from an AudioClock every period_s.
class SyncThread {
 public:
  SyncThread(PlaybackSync& sync, const AudioClock& clock, double period_s = 0.01);
  ~SyncThread();
  SyncThread(const SyncThread&) = delete;
  SyncThread& operator=(const SyncThread&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace vdrum::media
