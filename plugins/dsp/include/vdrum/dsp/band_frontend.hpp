#pragma once
// The detector's front end: mono audio in, one frame of log band energies per hop out.
// The training script reads features made by this very code (vdrum-dsp-features), so
// what the network learns on is exactly what it sees in the plugin.
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace vdrum::dsp {

class BandFrontend {
 public:
  // Same layout at every rate: a hop of about 2.9 ms (2.7 ms for feature version 3), a window of
  // about 11.6 ms (short, so an onset shows within a few hops), bands fixed in Hz (bands above
  // Nyquist stay at the floor).
  static constexpr int kBandCount = 48;
  static constexpr double kHopAt44k = 128.0;
  static constexpr double kShortHopAt44k = 120.0;
  static constexpr double kWindowAt44k = 512.0;
  static constexpr double kLowestHz = 30.0;
  static constexpr double kHighestHz = 16000.0;
  static constexpr float kFloorDb = -120.f;
  // Features, as models name the ones they were trained on:
  //  1: the kBandCount bands of the short window (the live model: an onset shows within 4 hops);
  //  2: those, then kLongWindowBandCount bands from kLowestHz to kLongWindowHighestHz of a window
  //     four times as long (46 ms), which resolve the pitch of kicks, toms and bass that the
  //     short window's 86 Hz bins blur. They lag the onset, which an offline model's look-ahead covers.
  //     The long window reads the signal low-passed and decimated to at least kLongWindowMinRateHz:
  //     its bands stop at 1 kHz, so a 512-point FFT does what a 4096-point one would at 44.1 kHz.
  //  3: version 1's bands every kShortHopAt44k frames: a live model may then look one frame
  //     further ahead (4 frames and the onset's, 600 frames) and still report at most 512.
  static constexpr int kFeatureVersion = 1;
  static constexpr int kLongWindowFeatureVersion = 2;
  static constexpr int kShortHopFeatureVersion = 3;
  static constexpr int kLongWindowBandCount = 24;
  static constexpr double kLongWindowHighestHz = 1000.0;
  static constexpr int kLongWindowFactor = 4;
  // The long window's signal is decimated to at least this rate: what would fold onto its bands
  // (up to 1 kHz) then lies 3 kHz or more above them, where the low-pass has cut it.
  static constexpr double kLongWindowMinRateHz = 5000.0;
  static constexpr int kMaxFeatureCount = kBandCount + kLongWindowBandCount;
  static bool supports_feature_version(int v) { return v >= kFeatureVersion && v <= kShortHopFeatureVersion; }
  static int feature_count_for(int v) { return v == kLongWindowFeatureVersion ? kMaxFeatureCount : kBandCount; }

  BandFrontend();
  ~BandFrontend();
  BandFrontend(const BandFrontend&) = delete;
  BandFrontend& operator=(const BandFrontend&) = delete;

  void init(double sample_rate, int feature_version = kFeatureVersion);  // allocates
  // The hop init(sample_rate, feature_version) sets; version 1's is the longest.
  static uint32_t hop_frames_for(double sample_rate, int feature_version = kFeatureVersion);
  // Feature version 2: the factor the long window's signal is decimated by at this rate.
  static uint32_t long_window_decimation_for(double sample_rate);
  void reset();
  int feature_version() const { return feature_version_; }
  int feature_count() const { return feature_count_for(feature_version_); }
  uint32_t hop_frames() const { return hop_; }
  uint32_t window_frames() const { return windows_[0].length; }
  double band_centre_hz(int band) const { return centre_hz_[band]; }  // band < feature_count()

  // Push one (already sanitised) sample; returns true when a hop completed and a new
  // frame is in bands_db() / level_db(). With a donor: the short window's bands and level are
  // taken from it where it has computed a frame that ends at this very sample of the same input
  // (every sample since both were initialised) with the same window, and the window lay whole
  // after both front ends' last reset; they are computed here otherwise. The features are the
  // same either way, bit for bit: a detector and its second opinion hear the same input, and
  // feature versions 1 and 2 share the short window.
  bool push(float sample, const BandFrontend* donor = nullptr) {
    ring_[pos_] = sample;
    pos_ = (pos_ + 1) & ring_mask_;
    uint32_t bits;
    std::memcpy(&bits, &sample, sizeof bits);
    input_hash_ = (input_hash_ ^ bits) * kHashPrime;
    ++pushed_;
    if (since_reset_ < windows_[0].length) ++since_reset_;
    if (decimation_ && ++phase_ == decimation_) decimate();
    if (++filled_ < hop_) return false;
    filled_ = 0;
    compute_frame(donor);
    return true;
  }
  // Frames whose short window came from a donor, since init.
  uint64_t short_windows_taken() const { return short_windows_taken_; }
  // The kBandCount bands of the short window, dB; features() has feature_count() values, these first.
  const float* bands_db() const { return features_db_.data(); }
  const float* features() const { return features_db_.data(); }
  float level_db() const { return level_db_; }  // RMS of the short window, dBFS

 private:
  // One analysis window and its FFT, at its own rate; bands read the bins of one of them.
  struct Window {
    uint32_t length = 0, fft_size = 0;
    double rate = 0.0;
    std::vector<float> shape;
    float power_norm = 1.f;
    std::vector<float> power;  // |bin|^2 of the last frame, fft_size / 2 + 1 bins
    float* fft_in = nullptr;
    void* fft_out = nullptr;  // fftwf_complex*
    void* plan = nullptr;     // fftwf_plan
  };
  // The short window's part of a frame, kept for the last kShortFrameHistory frames (a donor's).
  struct ShortFrame {
    uint64_t end = 0;         // samples pushed since init when the frame completed
    uint64_t input_hash = 0;  // of every sample pushed since init
    bool whole = false;       // the window lay after the last reset
    float level_db = kFloorDb;
    std::array<float, kBandCount> bands_db{};
  };
  static constexpr uint32_t kShortFrameHistory = 256;  // hops: an 8192-frame block at 22.05 kHz is 128
  static constexpr uint64_t kHashBasis = 14695981039346656037ull, kHashPrime = 1099511628211ull;  // FNV-1a
  // The donor's frame ending at sample `end` of the input whose hash is `hash`, with this window; or null.
  const ShortFrame* short_frame_ending_at(uint64_t end, uint64_t hash, const Window& window) const;
  void compute_frame(const BandFrontend* donor);
  void decimate();  // one low-passed sample into low_ring_
  void free_windows();
  // Appends `count` triangular mel bands from lo_hz to hi_hz read from window `wi`.
  void add_bands(int count, double lo_hz, double hi_hz, int wi);

  int feature_version_ = kFeatureVersion;
  uint32_t hop_ = 0;
  uint32_t ring_mask_ = 0, pos_ = 0, filled_ = 0;
  std::vector<float> ring_;
  std::array<Window, 2> windows_;  // [0] short, [1] long (feature version 2 only)
  // Feature version 2: the input low-passed (lowpass_, read back over ring_) and decimated by
  // decimation_ (0: no long window) into low_ring_, which the long window reads.
  uint32_t decimation_ = 0, phase_ = 0;
  std::vector<float> lowpass_;
  std::vector<float> low_ring_;
  uint32_t low_mask_ = 0, low_pos_ = 0;
  int window_count_ = 1;
  std::vector<double> centre_hz_;
  // Sparse triangular filters: per band, its window, first bin and weights.
  std::vector<uint8_t> band_window_;
  std::vector<uint32_t> band_first_bin_, band_weight_offset_, band_weight_count_;
  std::vector<float> band_weights_;
  std::vector<float> features_db_;
  float level_db_ = kFloorDb;
  uint64_t pushed_ = 0, input_hash_ = kHashBasis;  // since init
  uint32_t since_reset_ = 0;                       // samples, up to the short window's length
  std::vector<ShortFrame> short_frames_;           // ring of kShortFrameHistory
  uint64_t frames_ = 0;                            // frames since init
  uint64_t short_windows_taken_ = 0;
};

}  // namespace vdrum::dsp
