#include "transcriber.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "hit_network_frames.hpp"
#include "kick_template.hpp"
#include "note_verification.hpp"
#include "song_pass.hpp"
#include "vdrum/dsp/parameters.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

namespace vdrum::transcribe {

std::array<float, dsp::kParamCount> default_params() {
  std::array<float, dsp::kParamCount> p{};
  for (int i = 0; i < dsp::kParamCount; ++i) p[size_t(i)] = dsp::param_info(i).def;
  return p;
}

namespace {

// One detector of a pass and what becomes of its hits: on_hit(hit, onset_s), the onset
// compensated by the detector's latency.
struct Listener {
  dsp::PercussionDetector* detector;
  std::function<void(const dsp::DrumHit&, double)> on_hit;
};

// Feeds the whole file, then each detector's latency in silence, through the detectors, each
// block to every one of them in turn (a detector that shares another's front end after it).
// Progress runs from 0 to 1.
void run_detectors(const std::vector<Listener>& listeners, const dsp::tools::AudioFile& audio, const TranscribeOptions& options) {
  constexpr uint32_t kBlockFrames = 4096;
  constexpr uint32_t kMaxHits = 1024;
  const double rate = audio.sample_rate;
  uint32_t longest_latency = 0;
  for (const Listener& l : listeners) longest_latency = std::max(longest_latency, l.detector->latency_frames());
  std::vector<dsp::DrumHit> hits(kMaxHits);
  const size_t frames = audio.frames();
  const uint32_t n_channels = uint32_t(audio.channels.size());
  std::vector<float> silence(kBlockFrames, 0.f);
  const size_t total = frames + longest_latency;
  size_t next_report = 0;
  for (size_t pos = 0; pos < total; pos += kBlockFrames) {
    const auto n = uint32_t(std::min<size_t>(kBlockFrames, total - pos));
    const float* in[2] = {silence.data(), silence.data()};
    std::vector<float> tail[2];
    for (uint32_t c = 0; c < n_channels; ++c) {
      const auto& ch = audio.channels[c];
      if (pos + n <= frames) {
        in[c] = ch.data() + pos;
      } else {  // the last block straddles the end: audio, then silence
        tail[c].assign(n, 0.f);
        if (pos < frames) std::copy(ch.begin() + long(pos), ch.end(), tail[c].begin());
        in[c] = tail[c].data();
      }
    }
    for (const Listener& l : listeners) {
      const uint32_t latency = l.detector->latency_frames();
      if (pos >= frames + latency) continue;  // this one's latency is over
      const uint32_t count = l.detector->process(in, n_channels, std::min<uint32_t>(n, uint32_t(frames + latency - pos)), hits.data(), kMaxHits);
      for (uint32_t i = 0; i < count; ++i)
        l.on_hit(hits[i], std::max(0.0, (double(pos + hits[i].frame) - double(latency)) / rate));
    }
    if (options.progress && pos >= next_report) {
      options.progress(double(pos) / double(total));
      next_report = pos + size_t(rate * 10);
    }
  }
}

std::vector<float> mono_mix(const dsp::tools::AudioFile& audio) {
  std::vector<float> mono = dsp::tools::zeroed_samples(audio.frames());
  for (const auto& ch : audio.channels)
    for (size_t i = 0; i < mono.size(); ++i) mono[i] += ch[i] / float(audio.channels.size());
  return mono;
}

void configure(dsp::PercussionDetector& detector, double sample_rate, const TranscribeOptions& options) {
  detector.init(sample_rate);
  for (int i = 0; i < dsp::kParamCount; ++i) detector.set_param(i, options.params[size_t(i)]);
}

}  // namespace

Transcription transcribe(const dsp::tools::AudioFile& audio, const TranscribeOptions& options) {
  dsp::PercussionDetector detector;
  detector.load_model(options.model_path);
  detector.load_render_model(options.render_model_path);
  detector.load_confirm_model(options.confirm_model_path);
  configure(detector, audio.sample_rate, options);
  const bool song = options.song_pass && detector.reports_candidates();
  // The song pass names and verifies its notes after itself, over the whole song; without it,
  // Render does so as each note is decided, as the plugin's does. Read before the long run, so
  // that a bad file fails at once.
  MetalNamer namer;
  NoteVerifier verifier;
  const bool naming = options.metal_namer != MetalNamerUse::Off && !options.metal_namer_path.empty();
  const bool verifying = options.verify_notes && !options.note_verifier_path.empty();
  if (song) {
    if (naming) namer.load(options.metal_namer_path);
    if (verifying) verifier.load(options.note_verifier_path);
  } else {
    if (naming && options.metal_namer == MetalNamerUse::KeepHiHats) detector.load_metal_namer(options.metal_namer_path);
    if (verifying) detector.load_note_verifier(options.note_verifier_path);
  }
  // With the render model running, the live model gives the song pass a second opinion.
  const bool second_opinion = song && !options.model_path.empty() && !options.render_model_path.empty() &&
                              options.params[size_t(dsp::Param::Lookahead)] >= 0.5f;
  // With the song pass the whole song's sure kicks judge the unsure ones, after it, and the live
  // model's second opinion runs over the whole file.
  detector.set_kick_template(options.kick_template && !song);
  detector.set_second_opinion(!song);
  const double min_interval_s = options.params[size_t(dsp::Param::MinIntervalMs)] / 1000.0;
  if (song) {  // every peak over the floor comes out; the song pass keeps the interval
    detector.set_candidate_floor(kCandidateFloor);
    detector.set_param(int(dsp::Param::MinIntervalMs), dsp::param_info(int(dsp::Param::MinIntervalMs)).min);
  }

  Transcription result;
  result.latency_frames = detector.latency_frames();
  const auto channel = uint8_t(std::lround(options.params[size_t(dsp::Param::Channel)]) - 1);
  const double duration_s = options.params[size_t(dsp::Param::NoteLengthMs)] / 1000.0;
  std::vector<Candidate> candidates;
  std::vector<Listener> listeners;
  // The live model's second opinion hears each block before the render model, which takes the
  // short window's bands from it (feature versions 1 and 2 share them).
  dsp::PercussionDetector live;
  std::vector<std::vector<double>> confirming_s;
  if (second_opinion) {
    live.load_model(options.confirm_model_path.empty() ? options.model_path : options.confirm_model_path);
    configure(live, audio.sample_rate, options);
    live.set_param(int(dsp::Param::Lookahead), 0.f);
    confirming_s.resize(dsp::kGroupCount);
    listeners.push_back({&live, [&](const dsp::DrumHit& hit, double onset_s) {
                           confirming_s[size_t(dsp::group_of(hit.drum))].push_back(onset_s);
                         }});
    detector.share_front_end_of(&live);
  }
  listeners.push_back({&detector, [&](const dsp::DrumHit& hit, double onset_s) {
                         NoteEvent e;
                         e.time_s = onset_s;
                         e.duration_s = duration_s;
                         e.channel = channel;
                         e.note = hit.note;
                         e.velocity = hit.velocity;
                         if (song) candidates.push_back({e, dsp::group_of(hit.drum), int(hit.drum), hit.strength});
                         else result.notes.push_back(e);
                       }});
  run_detectors(listeners, audio, options);
  result.dropped_hits = detector.dropped_hits() + live.dropped_hits();
  result.unlike_kicks = detector.unlike_kicks();
  result.unheard_notes = detector.unheard_notes();

  if (song) {
    std::vector<Candidate> notes = song_pass(candidates, min_interval_s, confirming_s);
    const bool hear = namer.loaded() || verifier.loaded();
    const std::vector<float> mono = options.kick_template || hear ? mono_mix(audio) : std::vector<float>{};
    if (options.kick_template) result.unlike_kicks = drop_unlike_kicks(notes, mono, audio.sample_rate);
    const std::vector<float> frames = hear ? hit_network_frames(mono, audio.sample_rate) : std::vector<float>{};
    if (namer.loaded()) {
      std::array<uint8_t, dsp::kDrumClassCount> class_notes{};
      std::array<bool, dsp::kDrumClassCount> enabled{};
      for (int c = 0; c < dsp::kDrumClassCount; ++c) {
        class_notes[size_t(c)] = uint8_t(std::lround(options.params[size_t(dsp::note_index(c))]));
        enabled[size_t(c)] = options.params[size_t(dsp::enable_index(c))] >= 0.5f;
      }
      result.metals = name_metals(notes, options.metal_namer, namer, frames, audio.sample_rate, class_notes, enabled, min_interval_s);
    }
    if (verifier.loaded()) result.unheard_notes = verify_notes(notes, verifier, frames, audio.sample_rate);
    for (const Candidate& c : notes) result.notes.push_back(c.note);
  }
  std::stable_sort(result.notes.begin(), result.notes.end(),
                   [](const NoteEvent& a, const NoteEvent& b) { return a.time_s < b.time_s; });
  return result;
}

}  // namespace vdrum::transcribe
