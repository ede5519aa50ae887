#include "vdrum/media/playback_sync.hpp"

#include <chrono>
#include <cmath>

namespace vdrum::media {

void PlaybackSync::update(double wall_s, double audio_s, bool rolling) {
  if (!std::isfinite(audio_s)) return;
  if (!rolling) {
    frozen_s_.store(audio_s);
    rolling_.store(false);
    return;
  }
  const double predicted = wall_s - offset_s_.load();
  const double err = predicted - audio_s;
  last_error_s_.store(err);
  if (!started_.load() || !rolling_.load() || std::abs(err) > params_.jump_threshold_s) {
    if (started_.load() && rolling_.load()) jumps_.fetch_add(1);
    offset_s_.store(wall_s - audio_s);
    started_.store(true);
    rolling_.store(true);
    return;
  }
  offset_s_.store(offset_s_.load() + params_.gain * err);
}

double PlaybackSync::anim_time(double wall_s) const {
  if (!rolling_.load()) return frozen_s_.load();
  return wall_s - offset_s_.load();
}

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

SyncThread::SyncThread(PlaybackSync& sync, const AudioClock& clock, double period_s) {
  thread_ = std::thread([this, &sync, &clock, period_s] {
    while (!stop_.load()) {
      sync.update(monotonic_s(), clock.position_s(), clock.rolling());
      std::this_thread::sleep_for(std::chrono::duration<double>(period_s));
    }
  });
}

SyncThread::~SyncThread() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

}  // namespace vdrum::media
