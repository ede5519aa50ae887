#include "vdrum/dsp/percussion_detector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vdrum/dsp/band_frontend.hpp"
#include "vdrum/dsp/denormal_guard.hpp"
#include "vdrum/dsp/hit_queue.hpp"
#include "vdrum/dsp/hit_network.hpp"
#include "vdrum/dsp/kick_profile.hpp"
#include "vdrum/dsp/lowpass_peak.hpp"
#include "vdrum/dsp/metal_namer.hpp"
#include "vdrum/dsp/note_verifier.hpp"
#include "vdrum/dsp/onset_network.hpp"

namespace vdrum::dsp {
namespace {
constexpr int kBands = BandFrontend::kBandCount;
// Frames of band energies and activations kept (power of two): the rise gate reads 8 frames
// before an onset that is decided up to lookahead + 1 frames after it came in, Render's metal
// namer and note verifier up to kMaxHeardAfterHops after it.
constexpr int kHistory = 128;
// Render's metal namer and note verifier may hear this many frames after an onset: the note waits
// for them (the latency port's maximum follows), and their bins must lie in the history then.
constexpr int kMaxHeardAfterHops = 100;
constexpr size_t kMaxHeldHits = 512;  // notes decided that wait for them
constexpr int kHiHatGroup = group_of(DrumClass::HiHatClosed), kCymbalGroup = group_of(DrumClass::Crash);
// Frames heard whose network step waits for the next (Impl::decide_pending).
constexpr int kPendingFrames = 2;
static_assert(kHistory >= OnsetNetwork::kMaxLookaheadFrames + 2 + 8 + 2 + kPendingFrames - 1, "history shorter than the decision's reach");
static_assert(kHistory >= kMaxHeardAfterHops + kPendingFrames, "history shorter than the metal namer's and note verifier's reach");
// The rise gate compares an onset with the loudest of these frames before it (onset frame j):
// j - 3 is the last whose window ends before the onset's hop.
constexpr int kRiseFromHops = 8, kRiseToHops = 3;
// An onset's level (silence gate, rise gate) is the loudest of its frame and these after it.
constexpr uint64_t kOnsetSpanHops = 2;
// A note's velocity is its level over this many hops after the onset, per group (kick, snare,
// hi-hat, toms, cymbals), as far as the latency has heard them: a kick's low end takes 20 to
// 35 ms to sound. Render hears them all; Live has heard 3 when it decides, and reads a kick's
// from the input (lowpass_peak.hpp). Chosen on kits no network heard: scripts/train/README.md,
// "Velocities read where the hit has sounded".
constexpr std::array<uint64_t, kGroupCount> kVelocitySpanHops{12, 8, 8, 8, 12};
// Onset hop + the network's look-ahead + the peak picker's frame (none with the rise picker):
// 4 hops (512 frames at 44.1 kHz) for the band-flux baseline and the live model; 5 of 120 frames
// for a live model on feature version 3. The latency is that less the onset's place in its hop.
constexpr uint32_t kBaselineLatencyHops = 4;
constexpr float kMaxAbsSample = 16.f;  // anything louder is a broken input, not a drum
// Render's second opinion: a weak peak at this much of its threshold or more is a hit where the
// live model, run beside it, has a hit of its group this close (vdrum-transcribe's song pass
// confirms the same way). The live model decides within 39 ms of a Render onset what lies 30 ms
// after it, long before Render's 73 ms are up, so no block size changes what it confirms.
constexpr float kConfirmFloor = 0.7f;
constexpr double kConfirmToleranceS = 0.03;
constexpr size_t kConfirmingOnsets = 16;  // per group: the live model's last onsets
constexpr uint32_t kConfirmerMaxHits = 256;  // per block

// Baseline band groups (Hz): low thump, snare body and wires, cymbal sizzle.
enum BaselineGroup { kLow, kMid, kHigh, kBaselineGroupCount };
constexpr std::array<std::array<double, 2>, kBaselineGroupCount> kGroupHz{{{30.0, 130.0}, {150.0, 5000.0}, {7000.0, 16000.0}}};
constexpr std::array<float, kBaselineGroupCount> kGroupThresholdDb{7.f, 7.f, 3.5f};
constexpr uint64_t kBaselineLagHops = 2;
constexpr double kBaselineOnsetOffsetHops = 0.5;
constexpr std::array<DrumClass, kBaselineGroupCount> kGroupClass{DrumClass::Kick, DrumClass::Snare, DrumClass::HiHatClosed};

float clampf(float v, float lo, float hi) { return std::min(hi, std::max(lo, v)); }

// Whether a group's joined activation fires at frame j (here), given frames j-2, j-1 and, for
// the peak picker only, j+1. scripts/train/evaluate.py pick() is the same rule.
bool fires(OnsetNetwork::Picker picker, float before, float prev, float here, float next, float thr) {
  if (here < thr) return false;
  if (picker == OnsetNetwork::Picker::Rise) return prev < thr || (here > prev && prev < before);
  return here >= prev && here > next;
}
}  // namespace

struct PercussionDetector::Impl {
  std::array<float, kParamCount> params{};
  double sample_rate = 0.0;
  bool initialised = false;
  // The model of each look-ahead setting: 0 live (load_model), 1 render (load_render_model),
  // each with the front end whose features it was trained on. Only the active pair runs.
  std::array<OnsetNetwork, 2> networks;
  std::array<BandFrontend, 2> frontends;
  int active = 0;
  uint32_t hop = 0;
  uint64_t abs_frame = 0;  // samples consumed since init/reset
  uint64_t step = 0;       // hops completed

  // Band energies of the last kHistory frames; index with (frame & (kHistory - 1)).
  std::array<std::array<float, kBands>, kHistory> bands_db{};
  std::array<float, kHistory> level_db{};

  // Baseline: per group flux and its slow mean.
  std::array<std::array<float, kHistory>, kBaselineGroupCount> flux{};
  std::array<float, kBaselineGroupCount> flux_mean{};
  std::array<std::array<int, 2>, kBaselineGroupCount> group_bands{};  // [first, last] band

  // Network: activations of the last frames, per class.
  std::array<std::array<float, kHistory>, kDrumClassCount> activation{};
  // Frames heard whose network step waits for the next (or for the block's end): their features.
  std::array<std::array<float, BandFrontend::kMaxFeatureCount>, kPendingFrames> pending_features{};
  int pending = 0;

  std::array<int64_t, kDrumClassCount> last_onset{};  // absolute frame of the last hit per class
  HitQueue queue;
  uint64_t dropped = 0;
  float candidate_floor = 1.f;

  // The input, mono, for the kick template: long enough to hold the window before an onset that
  // is decided the longest latency after it.
  std::vector<float> mono;
  uint64_t mono_mask = 0;
  KickProfiler kick_profiler;
  LowpassPeak kick_peak;
  KickTemplate kick_template;
  bool kick_template_on = true;
  uint64_t unlike_kicks = 0;

  // Render's second opinion: a detector of the live model alone, fed the same input (made in
  // init when both models are loaded), and the onsets of its last hits per group.
  std::string live_model_path;
  std::string confirm_model_path;  // empty: the live model confirms
  std::unique_ptr<PercussionDetector> confirmer;
  bool second_opinion_on = true;
  const PercussionDetector* front_end_source = nullptr;  // share_front_end_of()
  std::array<DrumHit, kConfirmerMaxHits> confirmer_hits{};
  std::array<std::array<int64_t, kConfirmingOnsets>, kGroupCount> confirming_onsets{};
  std::array<size_t, kGroupCount> confirming_next{};

  // Render's metal namer and note verifier (load_metal_namer, load_note_verifier), their scratch,
  // what each heard at the onset frame it was asked of last (every note of an onset asks of the
  // same frame), and the notes decided that wait for the frames they hear, in onset order.
  HitNetwork metal_namer{kMetalNamerFormat}, note_verifier{kNoteVerifierFormat};
  std::vector<float> hearing_scratch;
  std::array<float, kMetalSoundCount> named{};
  std::array<float, kGroupCount> verified{};
  uint64_t named_frame = UINT64_MAX, verified_frame = UINT64_MAX;
  bool metal_namer_on = true, note_verifier_on = true;
  int64_t last_cymbal = INT64_MIN / 2;  // onset sample of the last cymbal note the namer let out
  struct HeldHit {
    uint64_t onset_frame = 0, due = 0;
    DrumHit hit{};
  };
  std::array<HeldHit, kMaxHeldHits> held{};
  size_t held_first = 0, held_count = 0;
  uint64_t unheard = 0;

  float p(Param which) const { return params[static_cast<int>(which)]; }
  OnsetNetwork& net() { return networks[size_t(active)]; }
  BandFrontend& frontend() { return frontends[size_t(active)]; }
  const BandFrontend& frontend() const { return frontends[size_t(active)]; }
  const OnsetNetwork& net() const { return networks[size_t(active)]; }
  // Render when asked and a render model is loaded; otherwise the live model (or the baseline).
  int wanted_slot() const { return p(Param::Lookahead) >= 0.5f && networks[1].loaded() ? 1 : 0; }
  // A change of model starts detection afresh: another network, another latency.
  void select_slot() {
    const int slot = wanted_slot();
    if (slot == active) return;
    activate(slot);
  }
  void load_slot(int slot, const std::string& path) {
    if (path.empty()) return;
    networks[size_t(slot)].load(path);
    if (slot == 0) live_model_path = path;
    if (initialised) {
      init_frontend(slot);
      make_confirmer();
    }
    activate(wanted_slot());
  }
  // Not in the audio thread: allocates and reads the live model's file.
  void make_confirmer() {
    confirmer.reset();
    if (!networks[0].loaded() || !networks[1].loaded()) return;
    confirmer = std::make_unique<PercussionDetector>();
    confirmer->load_model(confirm_model_path.empty() ? live_model_path : confirm_model_path);
    confirmer->init(sample_rate);
    for (int i = 0; i < kParamCount; ++i) forward_param(i);
  }
  // The confirmer hears what this detector hears, with every drum enabled, always Live.
  void forward_param(int index) {
    if (!confirmer || index == int(Param::Lookahead) || (index >= kGlobalParamCount && index < kGlobalParamCount + kDrumClassCount)) return;
    confirmer->set_param(index, params[size_t(index)]);
  }
  bool confirming() const { return second_opinion_on && confirmer && active == 1; }
  void hear_second_opinion(const float* const* in, uint32_t channels, uint32_t n) {
    const uint32_t got = confirmer->process(in, channels, n, confirmer_hits.data(), kConfirmerMaxHits);
    const int64_t latency_of_live = confirmer->latency_frames();
    for (uint32_t i = 0; i < got; ++i) {
      const int g = group_of(confirmer_hits[i].drum);
      confirming_onsets[size_t(g)][confirming_next[size_t(g)]] = int64_t(abs_frame) + confirmer_hits[i].frame - latency_of_live;
      confirming_next[size_t(g)] = (confirming_next[size_t(g)] + 1) % kConfirmingOnsets;
    }
  }
  bool confirmed(int group, int64_t onset) const {
    const auto tolerance = int64_t(kConfirmToleranceS * sample_rate);
    for (const int64_t t : confirming_onsets[size_t(group)])
      if (std::abs(t - onset) <= tolerance) return true;
    return false;
  }
  void activate(int slot) {
    active = slot;
    if (!initialised) return;
    hop = frontend().hop_frames();  // the models' features may differ in hop
    clear_state();
  }
  // A hit is decided when the hop latency_hops() after the start of its onset hop ends; where
  // Render's metal namer or note verifier runs, it leaves when the last frame they hear has been heard.
  uint32_t latency_hops() const {
    if (!net().loaded()) return kBaselineLatencyHops;
    uint32_t hops = uint32_t(net().lookahead_frames()) + (net().picker() == OnsetNetwork::Picker::Peak ? 2 : 1);
    if (naming()) hops = std::max(hops, uint32_t(metal_namer.reach().second));
    if (verifying()) hops = std::max(hops, uint32_t(note_verifier.reach().second));
    return hops;
  }
  // Render's notes wait for the metal namer and the note verifier: they hear the short window's
  // bands, which feature versions 1 and 2 share at the same hop.
  bool hears_long(const HitNetwork& network, bool on) const {
    return active == 1 && on && network.loaded() && frontend().feature_version() != BandFrontend::kShortHopFeatureVersion;
  }
  bool naming() const { return hears_long(metal_namer, metal_namer_on); }
  bool verifying() const { return hears_long(note_verifier, note_verifier_on); }
  bool waiting() const { return naming() || verifying(); }
  // Whether a network reads only frames the history holds when it is asked, at any look-ahead.
  static bool fits(const HitNetwork& network) {
    const auto [first, last] = network.reach();
    const int asked_after = std::max(OnsetNetwork::kMaxLookaheadFrames + 1, last - 1);
    return last <= kMaxHeardAfterHops && first >= asked_after - (kHistory - kPendingFrames);
  }
  // Not in the audio thread: reads the file into `into` (the metal namer or the note verifier,
  // whose format it keeps), refused where its bins reach further than the history.
  void load_hearing(HitNetwork& into, const std::string& path) {
    if (path.empty()) return;
    HitNetwork network(into.format());
    network.load(path);
    if (!fits(network))
      throw std::runtime_error(std::string(network.format().what) + " " + path + ": its bins (frames " + std::to_string(network.reach().first) + " to " +
                               std::to_string(network.reach().second) + " of the onset's) reach further than the detector keeps (" +
                               std::to_string(kMaxHeardAfterHops) + " after it)");
    into = std::move(network);
    hearing_scratch.resize(std::max(hearing_scratch.size(), into.scratch_size()));
    if (initialised) clear_state();  // Render's latency follows
  }
  void set_hearing(bool& flag, bool on) {
    if (on == flag) return;
    flag = on;
    if (initialised) clear_state();
  }
  // A hit network's outputs for the onset in frame onset_frame, from the history (every frame it
  // reads has been heard), once per onset frame.
  template <size_t N>
  const std::array<float, N>& heard(const HitNetwork& network, uint64_t onset_frame, std::array<float, N>& out, uint64_t& out_frame) {
    if (onset_frame != out_frame) {
      const auto frame_at = [this](int64_t f) -> const float* { return f < 0 ? nullptr : bands_db[uint64_t(f) & (kHistory - 1)].data(); };
      network.hear(frame_at, int64_t(onset_frame), hearing_scratch.data(), out.data());
      out_frame = onset_frame;
    }
    return out;
  }
  uint8_t note_of(int cls) const { return uint8_t(clampf(std::round(params[note_index(cls)]), 0.f, 127.f)); }
  void name_as(HeldHit& h, DrumClass cls) const {
    h.hit.drum = cls;
    h.hit.note = note_of(int(cls));
  }
  // After frame f: the held notes of each onset whose frames have all been heard are named again by
  // the metal namer (the cymbals it adds beside hi-hats after them, as vdrum-transcribe orders
  // them), then judged by the verifier.
  void release_held(uint64_t f) {
    const uint64_t asked_after = latency_hops() - 1;
    while (held_count && held[held_first].onset_frame + asked_after <= f) {
      const uint64_t onset_frame = held[held_first].onset_frame;
      std::array<HeldHit, kGroupCount> added{};
      size_t n_added = 0;
      while (held_count && held[held_first].onset_frame == onset_frame) {
        HeldHit h = held[held_first];
        held_first = (held_first + 1) % kMaxHeldHits;
        --held_count;
        const int g = group_of(h.hit.drum);
        if (naming() && (g == kHiHatGroup || g == kCymbalGroup)) {
          std::array<bool, kDrumClassCount> on{};
          for (int c = 0; c < kDrumClassCount; ++c) on[size_t(c)] = enabled(c);
          const MetalVerdict v = keep_hi_hats_verdict(heard(metal_namer, onset_frame, named, named_frame), h.hit.drum, on);
          if (v.add_cymbal && n_added < added.size()) {
            added[n_added] = h;
            name_as(added[n_added++], v.cymbal);
          }
          if (v.drop) continue;
          name_as(h, v.name);
        }
        send_held(h);
      }
      for (size_t k = 0; k < n_added; ++k) send_held(added[k]);
    }
  }
  // A named note goes out unless it names a cymbal named within the minimum interval before (a hit
  // is named once) or the verifier does not hear its drum.
  void send_held(const HeldHit& h) {
    const int g = group_of(h.hit.drum);
    if (naming() && g == kCymbalGroup) {
      const int64_t onset_sample = onset_sample_of(h.onset_frame);
      if (onset_sample - last_cymbal < int64_t(p(Param::MinIntervalMs) * 1e-3 * sample_rate)) return;
      last_cymbal = onset_sample;
    }
    if (verifying() && heard(note_verifier, h.onset_frame, verified, verified_frame)[size_t(g)] < kNoteVerifierThreshold) {
      ++unheard;
      return;
    }
    if (!queue.push(h.due, h.hit)) ++dropped;
  }
  // Where in its hop an onset is placed (the model's mean offset, measured in training).
  uint32_t onset_offset_frames() const {
    return uint32_t(std::lround((net().loaded() ? net().onset_offset_hops() : kBaselineOnsetOffsetHops) * hop));
  }
  // The notes leave as soon as they are decided: the latency is what remains of the decision's
  // delay after the onset's place in its hop.
  uint32_t latency() const { return latency_hops() * hop - onset_offset_frames(); }
  bool enabled(int cls) const { return params[enable_index(cls)] >= 0.5f; }

  void init_frontend(int slot) {
    const OnsetNetwork& n = networks[size_t(slot)];
    frontends[size_t(slot)].init(sample_rate, n.loaded() ? n.feature_version() : BandFrontend::kFeatureVersion);
  }

  void clear_state() {
    frontend().reset();
    net().reset();
    abs_frame = 0;
    step = 0;
    for (auto& f : bands_db) f.fill(BandFrontend::kFloorDb);
    level_db.fill(BandFrontend::kFloorDb);
    for (auto& f : flux) f.fill(0.f);
    flux_mean.fill(0.f);
    for (auto& a : activation) a.fill(0.f);
    pending = 0;
    held_first = held_count = 0;
    named_frame = verified_frame = UINT64_MAX;
    last_cymbal = INT64_MIN / 2;
    last_onset.fill(INT64_MIN / 2);
    queue.clear();
    std::fill(mono.begin(), mono.end(), 0.f);
    kick_template.reset();
    if (confirmer) confirmer->reset();
    for (auto& onsets : confirming_onsets) onsets.fill(INT64_MIN / 2);
  }

  // Energy (dB) of bands first..last, the loudest of frames from..to (inclusive, all in history).
  float bands_level_db(uint64_t from, uint64_t to, int first_band, int last_band) const {
    float best = BandFrontend::kFloorDb;
    for (uint64_t f = from; f <= to; ++f) {
      const auto& b = bands_db[f & (kHistory - 1)];
      float sum = 0.f;
      for (int i = first_band; i <= last_band; ++i) sum += std::pow(10.f, b[i] * 0.1f);
      best = std::max(best, 10.f * std::log10(sum + 1e-12f));
    }
    return best;
  }

  // An onset's level in the given bands: the loudest of its frame and the `span` after it (the
  // frames the energy of a hit takes to reach the short window).
  float onset_level_db(uint64_t onset_frame, int first_band, int last_band, uint64_t span = kOnsetSpanHops) const {
    return bands_level_db(onset_frame, std::min(onset_frame + span, step - 1), first_band, last_band);
  }

  // Velocity from the onset's level in the bands of its class.
  uint8_t velocity_of(float onset_db) const {
    const float norm = clampf((onset_db + 60.f) / 55.f, 0.f, 1.f);
    const float curved = std::pow(norm, p(Param::VelocityCurve));
    return uint8_t(clampf(1.f + std::round(curved * 126.f), 1.f, 127.f));
  }

  bool gate_open(uint64_t onset_frame, uint64_t span = kOnsetSpanHops) const {
    float best = BandFrontend::kFloorDb;
    for (uint64_t f = onset_frame; f < step && f <= onset_frame + span; ++f) best = std::max(best, level_db[f & (kHistory - 1)]);
    return best >= p(Param::SilenceGateDb);
  }

  // The onset's sample: somewhere in hop onset_frame_index, [idx*hop, (idx+1)*hop).
  int64_t onset_sample_of(uint64_t onset_frame_index) const { return int64_t(onset_frame_index) * hop + int64_t(onset_offset_frames()); }

  // Whether a kick decided now is the kit's, by its low end against the sure kicks heard so far
  // (which it joins if it is one). Only where the window after the onset has been heard: Render.
  bool kick_is_the_kits(uint64_t onset_frame_index, float strength) {
    if (!kick_template_on) return true;
    const int64_t onset = onset_sample_of(onset_frame_index);
    if (onset + int64_t(kick_profiler.window_frames()) > int64_t(abs_frame)) return true;
    const auto sample = [this](int64_t i) { return i < int64_t(abs_frame) ? mono[uint64_t(i) & mono_mask] : 0.f; };
    const KickProfile profile = kick_profiler.profile(sample, onset);
    if (strength >= kKickSureStrength) {
      kick_template.add_sure(profile);
      return true;
    }
    if (!kick_template.ready() || kick_template.similarity(profile) >= kRenderKickMinSimilarity) return true;
    ++unlike_kicks;
    return false;
  }

  // A kick's level where its span has not been heard yet (Live): the input's low-passed peak
  // around the onset, all of it heard by now.
  int64_t frames_of(double s) const { return int64_t(std::lround(s * sample_rate)); }
  // The input's low-passed peak over [from, to), from the mono ring (silence outside what was heard).
  float mono_peak_db(int64_t from, int64_t to) const {
    const auto sample = [this](int64_t i) { return i >= 0 && i < int64_t(abs_frame) ? mono[uint64_t(i) & mono_mask] : 0.f; };
    return kick_peak.peak_db(sample, from, to, frames_of(kKickPeakWarmupS));
  }
  float kick_peak_db(uint64_t onset_frame_index) const {
    const int64_t onset = onset_sample_of(onset_frame_index);
    return mono_peak_db(onset + frames_of(kKickPeakFromS), std::min(onset + frames_of(kKickPeakToS), int64_t(abs_frame)));
  }
  // The same peak over the `span_ms` before the kick's own span begins (its rise gate's reference).
  float kick_peak_before_db(uint64_t onset_frame_index, float span_ms) const {
    const int64_t begin = onset_sample_of(onset_frame_index) + frames_of(kKickPeakFromS);
    return mono_peak_db(begin - frames_of(span_ms * 1e-3), begin);
  }

  void emit(int cls, uint64_t onset_frame_index, uint8_t velocity, float strength = 1.f) {
    if (!enabled(cls)) return;
    const int64_t onset_sample = onset_sample_of(onset_frame_index);
    const int64_t min_gap = int64_t(p(Param::MinIntervalMs) * 1e-3 * sample_rate);
    if (onset_sample - last_onset[cls] < min_gap) return;
    last_onset[cls] = onset_sample;
    const uint64_t due = uint64_t(onset_sample) + latency();
    DrumHit h{0, static_cast<DrumClass>(cls), note_of(cls), velocity, strength};
    if (!waiting()) {
      if (!queue.push(due, h)) ++dropped;
    } else if (held_count == kMaxHeldHits) {
      ++dropped;
    } else {
      held[(held_first + held_count++) % kMaxHeldHits] = {onset_frame_index, due, h};
    }
  }

  // One hop of audio is in the front end: update history, decide, schedule hits.
  void on_frame() {
    const uint64_t f = step;
    const int slot = int(f & (kHistory - 1));
    const float* b = frontend().bands_db();
    std::copy(b, b + kBands, bands_db[slot].begin());
    level_db[slot] = frontend().level_db();
    ++step;
    if (!net().loaded()) return baseline_frame(f);
    const BandFrontend& fe = frontend();
    std::copy(fe.features(), fe.features() + fe.feature_count(), pending_features[size_t(pending)].begin());
    if (++pending == kPendingFrames) decide_pending();
  }

  // The network steps over the frames waiting for it, two at a time where there are two (each
  // weight read once for both); each is then decided as at its own end: the step and the
  // samples heard are set back to what they were then, so a hit does not depend on how the
  // frames were grouped, nor on the block size.
  void decide_pending() {
    if (pending == 0) return;
    std::array<std::array<float, kDrumClassCount>, kPendingFrames> y{};
    if (pending == 2) net().step_two(pending_features[0].data(), pending_features[1].data(), y[0].data(), y[1].data());
    else net().step(pending_features[0].data(), y[0].data());
    const uint64_t now_step = step, now_frame = abs_frame;
    for (int k = 0; k < pending; ++k) {
      step = now_step - uint64_t(pending - 1 - k);
      abs_frame = step * hop;  // hops end on multiples of it since clear_state()
      network_frame(step - 1, y[size_t(k)]);
      if (waiting()) release_held(step - 1);
    }
    step = now_step;
    abs_frame = now_frame;
    pending = 0;
  }

  // y: the network's output at frame f, which is about frame f - lookahead.
  void network_frame(uint64_t f, const std::array<float, kDrumClassCount>& y) {
    OnsetNetwork& network = net();
    const int64_t target = int64_t(f) - network.lookahead_frames();
    if (target < 0) return;
    for (int c = 0; c < kDrumClassCount; ++c) activation[c][target & (kHistory - 1)] = y[c];
    // Peak: frame target - 1 against one frame either side. Rise: frame target against the two
    // before it.
    const bool rise = network.picker() == OnsetNetwork::Picker::Rise;
    const int64_t j = rise ? target : target - 1;
    if (j < (rise ? 2 : 1)) return;
    const int64_t first = rise ? j - 2 : j - 1, last = rise ? j : j + 1;
    const bool full_mix = p(Param::Source) >= 0.5f;
    const float sens_scale = std::exp((0.5f - p(Param::Sensitivity)) * 2.0f);
    // The rise picker names a hit where its activation crosses the threshold, up to a hop before
    // the peak picker would: its level is read one frame further, to the same last frame.
    const uint64_t span = kOnsetSpanHops + (rise ? 1 : 0);
    if (!gate_open(uint64_t(j), span)) return;
    // Peaks under the candidate floor are heard too where the second opinion may confirm them.
    const float floor = std::min(candidate_floor, confirming() ? kConfirmFloor : 1.f);
    std::array<float, kHistory> joined{};
    for (int g = 0; g < kGroupCount; ++g) {
      const DrumGroup grp = kDrumGroups[g];
      // Joined activation of the group at the frames the picker reads.
      for (int64_t k = first; k <= last; ++k) {
        float none = 1.f;
        for (int c = grp.first; c < grp.first + grp.count; ++c) none *= 1.f - activation[c][k & (kHistory - 1)];
        joined[k & (kHistory - 1)] = 1.f - none;
      }
      auto at = [&](int64_t k) { return joined[k & (kHistory - 1)]; };
      const float thr = clampf(network.threshold(g, full_mix) * sens_scale, 0.02f, 0.98f);
      if (!fires(network.picker(), at(j - 2), at(j - 1), at(j), at(j + 1), thr * (rise ? 1.f : floor))) continue;
      int best = grp.first;
      const auto weighed = [&](int c) { return activation[c][j & (kHistory - 1)] * network.class_weight(c); };
      for (int c = grp.first + 1; c < grp.first + grp.count; ++c)
        if (weighed(c) > weighed(best)) best = c;
      const auto [lo, hi] = network.velocity_bands(best);
      const float onset_db = onset_level_db(uint64_t(j), lo, hi, span);
      // A hit that adds nothing in its own bands is another drum's: a snare read as a tom, a
      // kick's tail under a hi-hat (ship.py decides per class whether the gate pays).
      if (network.min_rise_db(best) > OnsetNetwork::kNoMinRiseDb) {
        const uint64_t from = uint64_t(std::max<int64_t>(0, j - kRiseFromHops)), to = uint64_t(std::max<int64_t>(0, j - kRiseToHops));
        const float rise_db = best == int(DrumClass::Kick) && network.kick_rise_lowpass_ms() > 0.f
                                  ? kick_peak_db(uint64_t(j)) - kick_peak_before_db(uint64_t(j), network.kick_rise_lowpass_ms())
                                  : onset_db - bands_level_db(from, to, lo, hi);
        if (rise_db < network.min_rise_db(best)) continue;
      }
      const float strength = at(j) / thr;
      if (strength < candidate_floor && !confirmed(g, onset_sample_of(uint64_t(j)))) continue;
      if (best == int(DrumClass::Kick) && !kick_is_the_kits(uint64_t(j), strength)) continue;
      const uint64_t velocity_span = std::max(span, kVelocitySpanHops[size_t(g)]);
      const float velocity_db = best == int(DrumClass::Kick) && uint64_t(j) + velocity_span >= step
                                    ? kick_peak_db(uint64_t(j))
                                    : onset_level_db(uint64_t(j), lo, hi, velocity_span);
      emit(best, uint64_t(j), velocity_of(velocity_db), strength);
    }
  }

  void baseline_frame(uint64_t f) {
    const int slot = int(f & (kHistory - 1));
    const auto& now = bands_db[slot];
    // SuperFlux-like: rise against the max of the two previous frames, so vibrato and
    // slow swells count less.
    const auto& b1 = bands_db[(f - 1) & (kHistory - 1)];
    const auto& b2 = bands_db[(f - 2) & (kHistory - 1)];
    for (int g = 0; g < kBaselineGroupCount; ++g) {
      float sum = 0.f;
      for (int i = group_bands[g][0]; i <= group_bands[g][1]; ++i) sum += std::max(0.f, now[i] - std::max(b1[i], b2[i]));
      flux[g][slot] = sum / float(group_bands[g][1] - group_bands[g][0] + 1);
    }
    if (f < 3 + kBaselineLagHops) return;
    // Peak-pick frame j = f - 1 against its neighbours.
    const uint64_t j = f - 1;
    const bool full_mix = p(Param::Source) >= 0.5f;
    const float sens = p(Param::Sensitivity);
    // Fixed part of the threshold in dB of mean band rise.
    const float sens_scale = (full_mix ? 1.2f : 1.f) * std::exp((0.5f - sens) * 1.5f);
    std::array<bool, kBaselineGroupCount> peak{};
    std::array<float, kBaselineGroupCount> strength{};
    for (int g = 0; g < kBaselineGroupCount; ++g) {
      const float prev = flux[g][(j - 1) & (kHistory - 1)], here = flux[g][j & (kHistory - 1)],
                  next = flux[g][(j + 1) & (kHistory - 1)];
      const float thr = kGroupThresholdDb[g] * sens_scale + 1.5f * flux_mean[g];
      peak[g] = here >= thr && here >= prev && here > next;
      strength[g] = here / thr;
    }
    // Slow mean, updated after the decision so a hit does not raise its own bar.
    const float alpha = 1.f - std::exp(-float(hop) / float(0.25 * sample_rate));
    for (int g = 0; g < kBaselineGroupCount; ++g) flux_mean[g] += alpha * (flux[g][j & (kHistory - 1)] - flux_mean[g]);
    if (!gate_open(j)) return;
    // Snare wires reach the highest band too: a hi-hat needs the highs to dominate.
    if (peak[kHigh] && peak[kMid] && strength[kMid] > 0.8f * strength[kHigh]) peak[kHigh] = false;
    // A kick's click reaches the mids and a snare's body the lows: the weaker side goes.
    if (peak[kLow] && peak[kMid]) {
      if (strength[kMid] < 0.7f * strength[kLow]) peak[kMid] = false;
      else if (strength[kLow] < 0.7f * strength[kMid]) peak[kLow] = false;
    }
    for (int g = 0; g < kBaselineGroupCount; ++g) {
      if (!peak[g]) continue;
      // The flux peaks about kBaselineLagHops after the onset hop.
      emit(static_cast<int>(kGroupClass[g]), j - kBaselineLagHops, velocity_of(onset_level_db(j, group_bands[g][0], group_bands[g][1])));
    }
  }
};

PercussionDetector::PercussionDetector() : impl_(std::make_unique<Impl>()) {
  for (int i = 0; i < kGlobalParamCount; ++i) impl_->params[i] = kGlobalParams[i].def;
  for (int c = 0; c < kDrumClassCount; ++c) {
    impl_->params[enable_index(c)] = enable_param(c).def;
    impl_->params[note_index(c)] = note_param(c).def;
  }
}
PercussionDetector::~PercussionDetector() = default;

void PercussionDetector::load_model(const std::string& path) {
  impl_->load_slot(0, path);  // none: the band-flux baseline runs
}

void PercussionDetector::load_render_model(const std::string& path) { impl_->load_slot(1, path); }

void PercussionDetector::load_confirm_model(const std::string& path) {
  if (path.empty()) return;
  OnsetNetwork().load(path);  // throws on a bad file before it is kept
  Impl& d = *impl_;
  d.confirm_model_path = path;
  if (d.initialised) d.make_confirmer();
}

void PercussionDetector::load_metal_namer(const std::string& path) { impl_->load_hearing(impl_->metal_namer, path); }

void PercussionDetector::load_note_verifier(const std::string& path) { impl_->load_hearing(impl_->note_verifier, path); }

void PercussionDetector::set_metal_namer(bool on) { impl_->set_hearing(impl_->metal_namer_on, on); }

void PercussionDetector::set_note_verifier(bool on) { impl_->set_hearing(impl_->note_verifier_on, on); }

uint64_t PercussionDetector::unheard_notes() const { return impl_->unheard; }

void PercussionDetector::init(double sample_rate) {
  if (!(sample_rate >= 22050.0 && sample_rate <= 192000.0))
    throw std::runtime_error("PercussionDetector: sample rate must be 22050..192000 Hz");
  Impl& d = *impl_;
  d.sample_rate = sample_rate;
  for (int slot = 0; slot < 2; ++slot) d.init_frontend(slot);
  d.hop = d.frontend().hop_frames();
  for (int g = 0; g < kBaselineGroupCount; ++g) {
    int first = -1, last = -1;
    for (int i = 0; i < kBands; ++i) {
      const double c = d.frontends[0].band_centre_hz(i);
      if (c >= kGroupHz[g][0] && c <= kGroupHz[g][1] && c < 0.45 * sample_rate) {
        if (first < 0) first = i;
        last = i;
      }
    }
    d.group_bands[g] = {std::max(0, first), std::max(0, last)};
  }
  d.queue.init(256);
  d.kick_profiler.init(sample_rate, kRenderKickWindowS);
  d.kick_peak.init(sample_rate, kKickPeakLowpassHz);
  size_t ring = 1;
  // Also the kick rise gate's reference: the longest span before the onset, and its warm-up.
  const auto gate_reach = uint64_t(std::ceil((OnsetNetwork::kMaxKickRiseLowpassMs * 1e-3 + kKickPeakWarmupS - kKickPeakFromS) * sample_rate));
  // And a hop more: a frame decided after the next one is heard (Impl::decide_pending).
  while (ring < max_latency_frames(sample_rate) + std::max<uint64_t>(2 * d.kick_profiler.window_frames(), gate_reach) + 5 * d.hop) ring <<= 1;
  d.mono.assign(ring, 0.f);
  d.mono_mask = ring - 1;
  d.make_confirmer();
  d.initialised = true;
  d.clear_state();
}

void PercussionDetector::reset() {
  if (impl_->initialised) impl_->clear_state();
}

void PercussionDetector::set_param(int index, float value) {
  if (index < 0 || index >= kParamCount) return;
  ParamInfo info = index < kGlobalParamCount ? kGlobalParams[index]
                   : index < kGlobalParamCount + kDrumClassCount ? enable_param(index - kGlobalParamCount)
                                                                  : note_param(index - kGlobalParamCount - kDrumClassCount);
  if (!std::isfinite(value)) value = info.def;
  impl_->params[index] = clampf(value, info.min, info.max);
  impl_->forward_param(index);
  if (index == static_cast<int>(Param::Lookahead)) impl_->select_slot();
}

void PercussionDetector::set_candidate_floor(float floor) {
  impl_->candidate_floor = std::isfinite(floor) ? clampf(floor, 0.2f, 1.f) : 1.f;
}

bool PercussionDetector::reports_candidates() const {
  return impl_->net().loaded() && impl_->net().picker() == OnsetNetwork::Picker::Peak;
}

float PercussionDetector::param(int index) const {
  if (index < 0 || index >= kParamCount) return 0.f;
  return impl_->params[index];
}

uint32_t PercussionDetector::latency_frames() const { return impl_->latency(); }

uint32_t PercussionDetector::hop_frames() const { return impl_->hop; }

uint32_t PercussionDetector::max_latency_frames(double sample_rate) {
  // Feature version 1's hop is the longest.
  return uint32_t(std::max({OnsetNetwork::kMaxLookaheadFrames + 2, int(kBaselineLatencyHops), kMaxHeardAfterHops})) *
         BandFrontend::hop_frames_for(sample_rate);
}

uint32_t PercussionDetector::process(const float* const* in, uint32_t channels, uint32_t n, DrumHit* hits,
                                     uint32_t max_hits) {
  Impl& d = *impl_;
  if (!d.initialised || n == 0) return 0;
  DenormalGuard guard;
  const float gain = std::pow(10.f, d.p(Param::InputGainDb) / 20.f);
  const uint32_t ch = in ? std::min<uint32_t>(channels, 2) : 0;
  const float mix = ch ? gain / float(ch) : 0.f;
  // The second opinion hears the block first, so its short window is there to take.
  const PercussionDetector* source = d.front_end_source;
  if (d.confirming()) {
    d.hear_second_opinion(in, channels, n);
    source = d.confirmer.get();
  }
  const BandFrontend* donor = source && source->impl_->initialised ? &source->impl_->frontend() : nullptr;
  BandFrontend& frontend = d.frontend();
  for (uint32_t i = 0; i < n; ++i) {
    float x = 0.f;
    for (uint32_t c = 0; c < ch; ++c) {
      const float v = in[c] ? in[c][i] : 0.f;
      x += std::isfinite(v) ? clampf(v, -kMaxAbsSample, kMaxAbsSample) : 0.f;
    }
    d.mono[d.abs_frame & d.mono_mask] = x * mix;
    ++d.abs_frame;
    if (frontend.push(x * mix, donor)) d.on_frame();
  }
  d.decide_pending();
  // Everything due before the end of this block goes out now; hits are never due before
  // the hop that found them, so their frame lies inside this block.
  const uint64_t block_start = d.abs_frame - n;
  uint32_t count = 0;
  while (!d.queue.empty() && d.queue.front_due() < d.abs_frame) {
    DrumHit h = d.queue.pop();
    if (count < max_hits) {
      h.frame = uint32_t(d.queue.last_due() - block_start);
      hits[count++] = h;
    } else {
      ++d.dropped;
    }
  }
  return count;
}

uint64_t PercussionDetector::dropped_hits() const { return impl_->dropped; }

void PercussionDetector::set_kick_template(bool on) { impl_->kick_template_on = on; }

uint64_t PercussionDetector::unlike_kicks() const { return impl_->unlike_kicks; }

void PercussionDetector::set_second_opinion(bool on) { impl_->second_opinion_on = on; }

void PercussionDetector::share_front_end_of(const PercussionDetector* source) { impl_->front_end_source = source == this ? nullptr : source; }

uint64_t PercussionDetector::short_windows_taken() const {
  const Impl& d = *impl_;
  return d.frontends[0].short_windows_taken() + d.frontends[1].short_windows_taken();
}

}  // namespace vdrum::dsp
