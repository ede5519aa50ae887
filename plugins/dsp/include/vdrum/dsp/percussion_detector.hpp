#pragma once
// The percussion detector: audio in, drum hits out. A plain class: the LV2 wrapper and
// vdrum-transcribe only move data in and out of it.
//
// Real-time contract: init() and the load_*_model() calls allocate; process(), reset() and
// set_param() never allocate, lock, do I/O or loop without bound. process() accepts
// any block length; hits depend only on the audio, never on how it was cut into blocks.
#include <cstdint>
#include <memory>
#include <string>

#include "vdrum/dsp/parameters.hpp"

namespace vdrum::dsp {

struct DrumHit {
  uint32_t frame;     // offset within the current process() block
  DrumClass drum;
  uint8_t note;       // from the note_<class> parameter
  uint8_t velocity;   // 1..127
  float strength = 1.f;  // the group's peak activation over its threshold (at least 1 unless a candidate floor is set)
};

class PercussionDetector {
 public:
  PercussionDetector();
  ~PercussionDetector();
  PercussionDetector(const PercussionDetector&) = delete;
  PercussionDetector& operator=(const PercussionDetector&) = delete;

  // Loads weights and templates; throws std::runtime_error with a clear message.
  // An empty path keeps the built-in band-flux baseline (no data needed). Before or
  // after init(); never concurrently with process().
  void load_model(const std::string& path);
  // The model the lookahead parameter's "render" setting runs (an offline model, more
  // latency); without one, that setting runs load_model()'s. Switching the setting starts
  // detection afresh (pending hits are dropped) and changes latency_frames().
  void load_render_model(const std::string& path);
  // The model of Render's second opinion (set_second_opinion()); without one, load_model()'s.
  // The file is read here, to report a bad one at once, and again when the second opinion is made.
  void load_confirm_model(const std::string& path);
  // The metal namer (vdrum/dsp/metal_namer.hpp) and the note verifier (vdrum/dsp/note_verifier.hpp),
  // which the Render look-ahead runs on each of its notes once it has heard the 280 ms after the
  // onset: the namer names each hi-hat and cymbal note again (keep_hi_hats_verdict(); of two
  // cymbal notes within the minimum interval the later goes), then a note whose drum the verifier
  // does not hear there is dropped. Render's latency grows by that wait (to about 12200 frames at
  // 44.1 kHz). Throw std::runtime_error on a bad file or one whose bins reach further than the
  // detector keeps. Empty path: none. Never concurrently with process().
  void load_metal_namer(const std::string& path);
  void load_note_verifier(const std::string& path);
  // On by default; vdrum-transcribe's song pass, which runs them after it over the whole song,
  // turns them off. Changing one starts detection afresh, as the latency changes.
  void set_metal_namer(bool on);
  void set_note_verifier(bool on);
  uint64_t unheard_notes() const;  // notes the note verifier dropped
  // Sample rates 22050..192000. Allocates every buffer process() will use.
  void init(double sample_rate);
  void reset();

  void set_param(int index, float value);  // index into the table of parameters.hpp; clamped
  float param(int index) const;

  // Offline only: also report hits whose group's activation peaks at floor x its threshold or
  // more (0.2..1; 1, the default, reports hits only), each with its strength, for a whole-song
  // pass to decide. The peak picker's candidates at a floor include its hits at any higher one;
  // a model with the rise picker (which would name a hit earlier) reports hits only.
  void set_candidate_floor(float floor);
  bool reports_candidates() const;  // whether the active model honours the candidate floor

  // The fixed delay from a hit in the audio to its note, in frames at the init rate.
  uint32_t latency_frames() const;
  // Frames per hop of the active model's front end: notes leave on multiples of it.
  uint32_t hop_frames() const;
  // The most latency_frames() can be at this rate, with any model (the latency port's maximum).
  static uint32_t max_latency_frames(double sample_rate);

  // channels: 1 or 2. Writes at most max_hits hits (frames inside [0, n)) and returns
  // how many; hits beyond max_hits in one block are dropped and counted.
  uint32_t process(const float* const* in, uint32_t channels, uint32_t n, DrumHit* hits, uint32_t max_hits);
  uint64_t dropped_hits() const;

  // Where the latency holds the window after an onset (Render), a kick the model is unsure of
  // whose low end rises unlike the sure kicks heard so far is dropped: a bass or piano note on a
  // mix (vdrum/dsp/kick_profile.hpp). On by default; vdrum-transcribe's song pass, which compares
  // with the whole song, turns it off. unlike_kicks() counts the kicks dropped.
  void set_kick_template(bool on);
  uint64_t unlike_kicks() const;

  // With both models loaded and the lookahead set to Render, the live model (or
  // load_confirm_model()'s) runs beside the render model, and a weak peak of the render model (at
  // 0.7 of its threshold or more) is a hit where the live model has a hit of its group within
  // 30 ms. On by default; vdrum-transcribe's song pass, which runs the live model over the whole
  // file itself, turns it off.
  void set_second_opinion(bool on);

  // Where `source` hears the same input as this detector, and process() is called on it with
  // each block before this one, this detector takes the short window's bands from its front end
  // instead of computing them again (BandFrontend::push's donor): the same hits, in less time.
  // Render does so with its second opinion; vdrum-transcribe with the model beside the offline
  // one. nullptr (the default): none. Not while process() runs.
  void share_front_end_of(const PercussionDetector* source);
  // Frames whose short window came from another detector, since init.
  uint64_t short_windows_taken() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdrum::dsp
