// Playback sync against a simulated audio clock: drift, jitter, relocation, stalls and transport
// stops are corrected, and after a simulated minute picture and sound are within one frame.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "vdrum/media/playback_sync.hpp"

using vdrum::media::PlaybackSync;

namespace {

constexpr double kFrame_s = 1.0 / 60.0;

// A sound card's clock as a JACK client sees it: running at `ratio` times the wall clock, reported
// in periods of 256 frames at 48 kHz (plus a little scheduling jitter).
struct SimulatedAudio {
  double ratio = 1.0005;  // 500 ppm: worse than any real device
  double origin_wall_s = 0.25;
  double offset_s = 0.0;  // relocations and stalls move this
  bool rolling = true;
  std::mt19937 rng{42};

  double heard_s(double wall) const { return std::max(0.0, (wall - origin_wall_s) * ratio + offset_s); }
  double reported_s(double wall) {
    const double period = 256.0 / 48000.0;
    const double p = std::floor(heard_s(wall) / period) * period;
    std::uniform_real_distribution<double> jitter(-0.001, 0.001);
    return p + jitter(rng);
  }
};

// Runs the simulation: the sync thread's update every 10 ms, frames at 60 fps. `events` may change
// the audio at a given wall time. Returns the worst picture error in [check_from, end].
template <typename Events>
double simulate(PlaybackSync& sync, SimulatedAudio& audio, double end_s, double check_from_s, Events events,
                double* final_error = nullptr) {
  double worst = 0.0, next_update = 0.0, next_frame = 0.0;
  for (double wall = 0.0; wall <= end_s; wall += 0.0005) {
    events(wall, audio);
    if (wall >= next_update) {
      sync.update(wall, audio.reported_s(wall), audio.rolling);
      next_update += 0.01;
    }
    if (wall >= next_frame) {
      const double err = std::abs(sync.anim_time(wall) - audio.heard_s(wall));
      if (wall >= check_from_s && audio.rolling) worst = std::max(worst, err);
      if (final_error) *final_error = err;
      next_frame += kFrame_s;
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("drift and jitter: after a simulated minute picture and sound are within one frame", "[sync]") {
  PlaybackSync sync;
  SimulatedAudio audio;
  double final_err = 0.0;
  long jumps_at_start = -1;  // the audio starts 0.25 s late: snapping to it then is right
  const double worst = simulate(sync, audio, 60.0, 1.0, [&](double wall, SimulatedAudio&) {
    if (jumps_at_start < 0 && wall >= 1.0) jumps_at_start = sync.jumps();
  }, &final_err);
  CHECK(worst < kFrame_s);
  CHECK(final_err < 0.004);
  CHECK(sync.jumps() == jumps_at_start);  // afterwards small errors are slewed, not snapped
  // Without correction the same clock would be off by 30 ms (two frames) after a minute.
  CHECK(std::abs((60.0 - audio.origin_wall_s) - audio.heard_s(60.0)) > 2 * kFrame_s - 0.005);
}

TEST_CASE("a relocation is followed at once", "[sync]") {
  PlaybackSync sync;
  SimulatedAudio audio;
  bool jumped = false;
  long jumps_at_start = -1;
  auto events = [&](double wall, SimulatedAudio& a) {
    if (jumps_at_start < 0 && wall >= 1.0) jumps_at_start = sync.jumps();
    if (!jumped && wall >= 30.0) {
      a.offset_s += 7.0;  // the user (or a DAW) relocates 7 s forward
      jumped = true;
    }
  };
  // Worst error before the jump and from 30 ms after it (one sync period plus margin).
  double next_update = 0.0, next_frame = 0.0, worst_before = 0.0, worst_after = 0.0;
  for (double wall = 0.0; wall <= 60.0; wall += 0.0005) {
    events(wall, audio);
    if (wall >= next_update) {
      sync.update(wall, audio.reported_s(wall), true);
      next_update += 0.01;
    }
    if (wall >= next_frame) {
      const double err = std::abs(sync.anim_time(wall) - audio.heard_s(wall));
      if (wall > 1.0 && wall < 30.0) worst_before = std::max(worst_before, err);
      if (wall > 30.03) worst_after = std::max(worst_after, err);
      next_frame += kFrame_s;
    }
  }
  CHECK(worst_before < kFrame_s);
  CHECK(worst_after < kFrame_s);
  CHECK(sync.jumps() == jumps_at_start + 1);
}

TEST_CASE("an audio stall (xrun) is caught up and playback goes on in sync", "[sync]") {
  PlaybackSync sync;
  SimulatedAudio audio;
  auto events = [](double wall, SimulatedAudio& a) {
    // From 45.0 s to 45.3 s the audio does not advance.
    if (wall >= 45.0 && wall < 45.3) a.offset_s -= 0.0005 * a.ratio;
  };
  const double worst_after = simulate(sync, audio, 60.0, 45.45, events);
  CHECK(worst_after < kFrame_s);
  CHECK(sync.jumps() >= 1);
}

TEST_CASE("transport stop freezes the picture where the audio stopped - start resumes in sync", "[sync]") {
  PlaybackSync sync;
  SimulatedAudio audio;
  double stopped_at = -1.0;
  auto events = [&](double wall, SimulatedAudio& a) {
    if (wall >= 10.0 && wall < 12.0 && a.rolling) {
      stopped_at = a.heard_s(wall);
      a.offset_s = stopped_at;
      a.origin_wall_s = 1e9;  // heard_s clamps to offset while stopped
      a.rolling = false;
    }
    if (wall >= 12.0 && !a.rolling) {
      a.origin_wall_s = wall;  // rolls again from where it stopped
      a.rolling = true;
    }
  };
  double next_update = 0.0;
  double frozen_seen = -1.0;
  for (double wall = 0.0; wall <= 20.0; wall += 0.0005) {
    events(wall, audio);
    if (wall >= next_update) {
      sync.update(wall, audio.rolling ? audio.reported_s(wall) : stopped_at, audio.rolling);
      next_update += 0.01;
    }
    if (wall > 10.5 && wall < 11.5) frozen_seen = sync.anim_time(wall);
    if (wall > 12.05) REQUIRE(std::abs(sync.anim_time(wall) - audio.heard_s(wall)) < kFrame_s);
  }
  CHECK(frozen_seen == Approx(stopped_at).margin(1e-9));
}

namespace {
struct FakeClock : vdrum::media::AudioClock {
  double start = vdrum::media::monotonic_s();
  double position_s() const override { return (vdrum::media::monotonic_s() - start) * 1.002 + 3.0; }
  bool rolling() const override { return true; }
};
}  // namespace

TEST_CASE("the sync thread follows a real-time clock", "[sync]") {
  PlaybackSync sync;
  FakeClock clock;
  {
    vdrum::media::SyncThread thread(sync, clock, 0.005);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    const double now = vdrum::media::monotonic_s();
    CHECK(std::abs(sync.anim_time(now) - clock.position_s()) < kFrame_s);
  }
}
