// ALSA's default device: a writer thread feeds the clip in periods and records the position as
// heard (frames written - the device's delay) with the time it was measured.
#include <alsa/asoundlib.h>

#include <atomic>
#include <thread>

#include "vdrum/media/audio_output.hpp"

namespace vdrum::media {
namespace {

class AlsaOutput final : public AudioOutput {
 public:
  AlsaOutput(snd_pcm_t* pcm, AudioClip clip) : pcm_(pcm), clip_(std::move(clip)) {}
  ~AlsaOutput() override {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    snd_pcm_close(pcm_);
  }

  void start() override {
    start_wall_.store(monotonic_s());
    playing_.store(true);
    thread_ = std::thread([this] { run(); });
  }
  std::string name() const override { return "ALSA default"; }
  bool rolling() const override { return playing_.load(); }
  double position_s() const override {
    if (!playing_.load()) return 0.0;
    const double stamp = stamp_wall_.load();
    if (stamp <= 0.0) return monotonic_s() - start_wall_.load();
    return heard_s_.load() + (monotonic_s() - stamp);
  }

 private:
  void run() {
    constexpr snd_pcm_uframes_t kChunk = 512;
    int64_t written = 0;
    const int64_t total = clip_.frames();
    const float silence[kChunk * 2] = {};
    while (!stop_.load()) {
      const float* src = written < total ? clip_.stereo.data() + written * 2 : silence;
      const auto n = static_cast<snd_pcm_uframes_t>(written < total ? std::min<int64_t>(kChunk, total - written) : kChunk);
      const snd_pcm_sframes_t w = snd_pcm_writei(pcm_, src, n);
      if (w < 0) {
        if (snd_pcm_recover(pcm_, static_cast<int>(w), 1) < 0) break;
        continue;
      }
      written += w;
      snd_pcm_sframes_t delay = 0;
      if (snd_pcm_delay(pcm_, &delay) < 0) delay = 0;
      heard_s_.store(static_cast<double>(written - delay) / clip_.rate_hz);
      stamp_wall_.store(monotonic_s());
    }
  }

  snd_pcm_t* pcm_;
  AudioClip clip_;
  std::thread thread_;
  std::atomic<bool> stop_{false}, playing_{false};
  std::atomic<double> heard_s_{0.0}, stamp_wall_{0.0}, start_wall_{0.0};
};

extern "C" void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

}  // namespace

std::unique_ptr<AudioOutput> open_alsa_output(const std::string& audio_path, std::string& why) {
  snd_lib_error_set_handler(quiet_alsa);  // no ALSA chatter
  snd_pcm_t* pcm = nullptr;
  if (snd_pcm_open(&pcm, "default", SND_PCM_STREAM_PLAYBACK, 0) < 0) {
    why = "no default device";
    return nullptr;
  }
  const AudioInfo info = probe_audio(audio_path);
  if (snd_pcm_set_params(pcm, SND_PCM_FORMAT_FLOAT_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 2,
                         static_cast<unsigned>(info.rate_hz), 1, 80000) < 0) {
    snd_pcm_close(pcm);
    why = "the default device refuses stereo float at " + std::to_string(info.rate_hz) + " Hz";
    return nullptr;
  }
  return std::make_unique<AlsaOutput>(pcm, load_stereo(audio_path, info.rate_hz));
}

}  // namespace vdrum::media
