#include "transcriber.hpp"

#include <algorithm>
#include <cmath>

#include "vdrum/dsp/parameters.hpp"
#include "vdrum/dsp/percussion_detector.hpp"
#include "song_pass.hpp"

namespace vdrum::transcribe {

std::array<float, dsp::kParamCount> default_params() {
  std::array<float, dsp::kParamCount> p{};
  for (int i = 0; i < dsp::kParamCount; ++i) p[size_t(i)] = dsp::param_info(i).def;
  return p;
}

namespace {
int group_of(dsp::DrumClass drum) {
  const int c = int(drum);
  for (int g = 0; g < dsp::kGroupCount; ++g)
    if (c >= dsp::kDrumGroups[size_t(g)].first && c < dsp::kDrumGroups[size_t(g)].first + dsp::kDrumGroups[size_t(g)].count) return g;
  return 0;
}
}  // namespace

Transcription transcribe(const dsp::tools::AudioFile& audio, const TranscribeOptions& options) {
  constexpr uint32_t kBlockFrames = 4096;
  constexpr uint32_t kMaxHits = 1024;

  dsp::PercussionDetector detector;
  detector.load_model(options.model_path);
  detector.load_render_model(options.render_model_path);
  detector.init(audio.sample_rate);
  for (int i = 0; i < dsp::kParamCount; ++i) detector.set_param(i, options.params[size_t(i)]);
  const bool song = options.song_pass && detector.reports_candidates();
  const double min_interval_s = options.params[size_t(dsp::Param::MinIntervalMs)] / 1000.0;
  if (song) {  // every peak over the floor comes out; the song pass keeps the interval
    detector.set_candidate_floor(kCandidateFloor);
    detector.set_param(int(dsp::Param::MinIntervalMs), dsp::param_info(int(dsp::Param::MinIntervalMs)).min);
  }

  const double rate = audio.sample_rate;
  const uint32_t latency = detector.latency_frames();
  const auto channel = uint8_t(std::lround(options.params[size_t(dsp::Param::Channel)]) - 1);
  const double duration_s = options.params[size_t(dsp::Param::NoteLengthMs)] / 1000.0;

  Transcription result;
  result.latency_frames = latency;
  std::vector<Candidate> candidates;
  std::vector<dsp::DrumHit> hits(kMaxHits);
  const size_t frames = audio.frames();
  const uint32_t n_channels = uint32_t(audio.channels.size());
  // The detector's delay is flushed out with silence after the end of the file.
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
    for (uint32_t i = 0; i < count; ++i) {
      const double onset_frame = double(pos + hits[i].frame) - double(latency);
      NoteEvent e;
      e.time_s = std::max(0.0, onset_frame / rate);
      e.duration_s = duration_s;
      e.channel = channel;
      e.note = hits[i].note;
      e.velocity = hits[i].velocity;
      if (song) candidates.push_back({e, group_of(hits[i].drum), int(hits[i].drum), hits[i].strength});
      else result.notes.push_back(e);
    }
    if (options.progress && pos >= next_report) {
      options.progress(double(pos) / double(total));
      next_report = pos + size_t(rate * 10);
    }
  }
  if (song) result.notes = song_pass(candidates, min_interval_s);
  std::stable_sort(result.notes.begin(), result.notes.end(),
                   [](const NoteEvent& a, const NoteEvent& b) { return a.time_s < b.time_s; });
  result.dropped_hits = detector.dropped_hits();
  return result;
}

}  // namespace vdrum::transcribe
