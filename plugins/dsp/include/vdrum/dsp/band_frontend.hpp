#pragma once
// The detector's front end: mono audio in, one frame of log band energies per hop out.
// The training script reads features made by this very code (vdrum-dsp-features), so
// what the network learns on is exactly what it sees in the plugin.
#include <cstdint>
#include <vector>

namespace vdrum::dsp {

class BandFrontend {
 public:
  // Same layout at every rate: a hop of about 2.9 ms, a window of about 11.6 ms (short, so an onset shows within a few hops), bands
  // fixed in Hz (bands above Nyquist stay at the floor).
  static constexpr int kBandCount = 48;
  static constexpr double kHopAt44k = 128.0;
  static constexpr double kWindowAt44k = 512.0;
  static constexpr double kLowestHz = 30.0;
  static constexpr double kHighestHz = 16000.0;
  static constexpr float kFloorDb = -120.f;
  // Bumped whenever the features change; models name the version they were trained on.
  static constexpr int kFeatureVersion = 1;

  BandFrontend();
  ~BandFrontend();
  BandFrontend(const BandFrontend&) = delete;
  BandFrontend& operator=(const BandFrontend&) = delete;

  void init(double sample_rate);  // allocates
  static uint32_t hop_frames_for(double sample_rate);  // the hop init(sample_rate) sets
  void reset();
  uint32_t hop_frames() const { return hop_; }
  uint32_t window_frames() const { return window_; }
  double band_centre_hz(int band) const { return centre_hz_[band]; }

  // Push one (already sanitised) sample; returns true when a hop completed and a new
  // frame is in bands_db() / level_db().
  bool push(float sample) {
    ring_[pos_] = sample;
    pos_ = (pos_ + 1) & ring_mask_;
    if (++filled_ < hop_) return false;
    filled_ = 0;
    compute_frame();
    return true;
  }
  const float* bands_db() const { return bands_db_.data(); }
  float level_db() const { return level_db_; }  // RMS of the window, dBFS

 private:
  void compute_frame();

  uint32_t hop_ = 0, window_ = 0, fft_size_ = 0;
  uint32_t ring_mask_ = 0, pos_ = 0, filled_ = 0;
  std::vector<float> ring_;
  std::vector<float> window_fn_;
  std::vector<double> centre_hz_;
  // Sparse triangular filters: per band, first bin and weights.
  std::vector<uint32_t> band_first_bin_, band_weight_offset_, band_weight_count_;
  std::vector<float> band_weights_;
  std::vector<float> bands_db_;
  float level_db_ = kFloorDb;
  float power_norm_ = 1.f;
  float* fft_in_ = nullptr;
  void* fft_out_ = nullptr;  // fftwf_complex*
  void* plan_ = nullptr;     // fftwf_plan
};

}  // namespace vdrum::dsp
