#include "transcriber.hpp"

#include <algorithm>
#include <cmath>

#include "kick_template.hpp"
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

// Feeds the whole file, then the detector's latency in silence, through `detector`; calls
// on_hit(hit, onset_s) for every hit, its onset compensated by the latency. Progress runs from
// `from` to `to` of the whole job.
template <typename OnHit>
void run_detector(dsp::PercussionDetector& detector, const dsp::tools::AudioFile& audio, const TranscribeOptions& options,
                  double from, double to, OnHit on_hit) {
  constexpr uint32_t kBlockFrames = 4096;
  constexpr uint32_t kMaxHits = 1024;
  const double rate = audio.sample_rate;
  const uint32_t latency = detector.latency_frames();
  std::vector<dsp::DrumHit> hits(kMaxHits);
  const size_t frames = audio.frames();
  const uint32_t n_channels = uint32_t(audio.channels.size());
  std::vector<float> silence(kBlockFrames, 0.f);
  const size_t total = frames + latency;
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
    const uint32_t count = detector.process(in, n_channels, n, hits.data(), kMaxHits);
    for (uint32_t i = 0; i < count; ++i)
      on_hit(hits[i], std::max(0.0, (double(pos + hits[i].frame) - double(latency)) / rate));
    if (options.progress && pos >= next_report) {
      options.progress(from + (to - from) * double(pos) / double(total));
      next_report = pos + size_t(rate * 10);
    }
  }
}

std::vector<float> mono_mix(const dsp::tools::AudioFile& audio) {
  std::vector<float> mono(audio.frames(), 0.f);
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
  run_detector(detector, audio, options, 0.0, second_opinion ? 0.6 : 1.0, [&](const dsp::DrumHit& hit, double onset_s) {
    NoteEvent e;
    e.time_s = onset_s;
    e.duration_s = duration_s;
    e.channel = channel;
    e.note = hit.note;
    e.velocity = hit.velocity;
    if (song) candidates.push_back({e, dsp::group_of(hit.drum), int(hit.drum), hit.strength});
    else result.notes.push_back(e);
  });
  result.dropped_hits = detector.dropped_hits();
  result.unlike_kicks = detector.unlike_kicks();

  if (song) {
    std::vector<std::vector<double>> confirming_s;
    if (second_opinion) {
      dsp::PercussionDetector live;
      live.load_model(options.confirm_model_path.empty() ? options.model_path : options.confirm_model_path);
      configure(live, audio.sample_rate, options);
      live.set_param(int(dsp::Param::Lookahead), 0.f);
      confirming_s.resize(dsp::kGroupCount);
      run_detector(live, audio, options, 0.6, 1.0, [&](const dsp::DrumHit& hit, double onset_s) {
        confirming_s[size_t(dsp::group_of(hit.drum))].push_back(onset_s);
      });
      result.dropped_hits += live.dropped_hits();
    }
    std::vector<Candidate> notes = song_pass(candidates, min_interval_s, confirming_s);
    if (options.kick_template) result.unlike_kicks = drop_unlike_kicks(notes, mono_mix(audio), audio.sample_rate);
    for (const Candidate& c : notes) result.notes.push_back(c.note);
  }
  std::stable_sort(result.notes.begin(), result.notes.end(),
                   [](const NoteEvent& a, const NoteEvent& b) { return a.time_s < b.time_s; });
  return result;
}

}  // namespace vdrum::transcribe
