// vdrum-transcribe: drums in a sound file -> a Standard MIDI File (or TSV), with the very
// detector the LV2 plugin runs, with its look-ahead set to Render by default (the offline
// model, which hears 70 ms into each hit; --live for the notes the plugin plays live); and a
// scorer of transcriptions against a reference.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "audio_file.hpp"
#include "note_tsv.hpp"
#include "vdrum/dsp/parameters.hpp"
#include "transcriber.hpp"
#include "vdrum/onset_score.hpp"
#include "vdrum/smf.hpp"

#ifndef VDRUM_MODEL_BUILD_PATH
#define VDRUM_MODEL_BUILD_PATH ""
#endif
#ifndef VDRUM_MODEL_INSTALL_PATH
#define VDRUM_MODEL_INSTALL_PATH ""
#endif

namespace {

using namespace vdrum;
namespace dsp = vdrum::dsp;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

void apply_preset(const std::string& name, std::array<float, dsp::kParamCount>& params) {
  for (const dsp::Preset& p : dsp::kPresets) {
    if (name != p.symbol && lower(name) != lower(std::string(p.label))) continue;
    for (const dsp::PresetValue& v : p.values)
      if (const auto i = dsp::param_index_of(v.symbol)) params[size_t(*i)] = v.value;
    return;
  }
  std::string known;
  for (const dsp::Preset& p : dsp::kPresets) known += (known.empty() ? "" : ", ") + std::string(p.symbol);
  throw std::runtime_error("unknown preset \"" + name + "\" (known: " + known + ")");
}

// "sensitivity=0.6": the name must be in the table, the value a number inside its range.
void apply_param(const std::string& assignment, std::array<float, dsp::kParamCount>& params) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) throw std::runtime_error("--param " + assignment + ": expected NAME=VALUE");
  const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const auto index = dsp::param_index_of(name);
  if (!index) {
    std::string known;
    for (int i = 0; i < dsp::kParamCount; ++i) known += (i ? ", " : "") + dsp::param_symbol(i);
    throw std::runtime_error("--param: no parameter \"" + name + "\" (known: " + known + ")");
  }
  const dsp::ParamInfo info = dsp::param_info(*index);
  float value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  char range[96];
  std::snprintf(range, sizeof range, "%g..%g", double(info.min), double(info.max));
  if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(value) || value < info.min ||
      value > info.max)
    throw std::runtime_error("--param " + assignment + ": " + name + " takes a number in " + range);
  if (info.kind != dsp::ParamKind::Float && value != std::round(value))
    throw std::runtime_error("--param " + assignment + ": " + name + " takes a whole number in " + range);
  params[size_t(*index)] = value;
}

// The first of the paths that exists ("" if none does, or none is compiled in).
std::string first_existing(const std::array<const char*, 2>& candidates) {
  for (const char* candidate : candidates)
    if (*candidate && std::filesystem::exists(candidate)) return candidate;
  return "";
}

// Whether an optional network that `wanted` runs: not where its file was not found, and asked for
// on the command line (not by default), that is an error naming where it was looked for.
bool runs_with_file(bool wanted, const std::string& path, bool asked, const char* option, const std::array<const char*, 2>& looked_at) {
  if (!wanted || !path.empty()) return wanted;
  if (asked)
    throw std::runtime_error(std::string(option) + ": its file was not found (looked at " + looked_at[0] + " and " + looked_at[1] + ")");
  return false;
}

// The model files to run: the one given alone (whatever its look-ahead), else the plugin's
// live model, the offline one (the lookahead parameter chooses; this tool defaults to it), the
// one that confirms the offline model's weak peaks, and the song pass's metal namer and note
// verifier.
transcribe::TranscribeOptions with_models(transcribe::TranscribeOptions options, const std::string& given) {
  options.metal_namer_path = first_existing({VDRUM_METAL_NAMER_BUILD_PATH, VDRUM_METAL_NAMER_INSTALL_PATH});
  options.note_verifier_path = first_existing({VDRUM_NOTE_VERIFIER_BUILD_PATH, VDRUM_NOTE_VERIFIER_INSTALL_PATH});
  if (!given.empty()) {
    if (!std::filesystem::exists(given)) throw std::runtime_error(given + ": no such model file");
    options.model_path = given;
    return options;
  }
  const std::array<const char*, 2> live{VDRUM_MODEL_BUILD_PATH, VDRUM_MODEL_INSTALL_PATH};
  options.model_path = first_existing(live);
  options.render_model_path = first_existing({VDRUM_OFFLINE_MODEL_BUILD_PATH, VDRUM_OFFLINE_MODEL_INSTALL_PATH});
  options.confirm_model_path = first_existing({VDRUM_CONFIRM_MODEL_BUILD_PATH, VDRUM_CONFIRM_MODEL_INSTALL_PATH});
  if (options.model_path.empty() && *live[0])
    throw std::runtime_error(std::string("model file not found (looked at ") + live[0] + " and " + live[1] +
                             "); give one with --model");
  return options;  // no model compiled in: the engine's baseline
}

std::string score_json_entry(std::string_view name, const ClassScore& k) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "\"%.*s\": {\"f\": %.4f, \"p\": %.4f, \"r\": %.4f, \"n_ref\": %d, \"n_est\": %d}, ",
                int(name.size()), name.data(), k.f(), k.precision(), k.recall(), k.n_ref, k.n_est);
  return buf;
}

// {"KD": {"SD": n, ..., "nothing": n}, ...}: a row per class, as TranscriptionScore keeps them.
std::string confusion_json(std::string_view name, const std::array<ConfusionRow, kScoreClassCount>& rows) {
  std::string out = "\"" + std::string(name) + "\": {";
  for (int c = 0; c < kScoreClassCount; ++c) {
    out += std::string(c ? ", " : "") + "\"" + std::string(score_class_name(ScoreClass(c))) + "\": {";
    for (int d = 0; d <= kConfusionNothing; ++d)
      out += std::string(d ? ", " : "") + "\"" +
             std::string(d == kConfusionNothing ? "nothing" : score_class_name(ScoreClass(d))) + "\": " +
             std::to_string(rows[size_t(c)][size_t(d)]);
    out += "}";
  }
  return out + "}, ";
}

std::string score_json(const TranscriptionScore& s) {
  std::string out = "{";
  char buf[200];
  for (int c = 0; c < kScoreClassCount; ++c) out += score_json_entry(score_class_name(ScoreClass(c)), s.per_class[size_t(c)]);
  std::string sounds;
  for (int d = 0; d < kDetectedSoundCount; ++d)
    sounds += score_json_entry(detected_sound_name(DetectedSound(d)), s.per_sound[size_t(d)]);
  out += "\"sounds\": {" + sounds.substr(0, sounds.size() - 2) + "}, ";
  out += confusion_json("missed_as", s.missed_as) + confusion_json("false_at", s.false_at);
  std::vector<double> abs_offsets;
  for (const ClassScore& k : s.per_class)
    for (double o : k.offsets_s) abs_offsets.push_back(std::abs(o));
  std::sort(abs_offsets.begin(), abs_offsets.end());
  const double median_abs = abs_offsets.empty() ? 0.0 : abs_offsets[abs_offsets.size() / 2];
  std::snprintf(buf, sizeof buf,
                "\"any_f\": %.4f, \"f3\": %.4f, \"f5\": %.4f, \"median_offset_ms\": %.3f, \"median_abs_offset_ms\": %.3f}",
                s.any.f(), s.f3(), s.f5(), s.median_offset_s() * 1e3, median_abs * 1e3);
  return out + buf;
}

int run_score(const std::vector<std::string>& pair, const std::string& pairs_file, double window_s, bool json,
              bool by_sound, bool confusion) {
  ScoreOptions opt;
  opt.window_s = window_s;
  TranscriptionScore total;
  if (!pair.empty()) total = score_transcription(transcribe::read_drum_notes(pair[0]), transcribe::read_drum_notes(pair[1]), opt);
  if (!pairs_file.empty()) {
    std::ifstream f(pairs_file);
    if (!f) throw std::runtime_error(pairs_file + ": cannot open");
    std::string line;
    while (std::getline(f, line)) {
      if (line.empty() || line[0] == '#') continue;
      const size_t tab = line.find('\t');
      if (tab == std::string::npos) throw std::runtime_error(pairs_file + ": expected REF<TAB>EST on every line");
      total.add(score_transcription(transcribe::read_drum_notes(line.substr(0, tab)),
                                    transcribe::read_drum_notes(line.substr(tab + 1)), opt));
    }
  }
  const std::string text = json ? score_json(total) + "\n"
                                : total.report() + (by_sound ? total.sound_report() : "") +
                                      (confusion ? total.confusion_report() : "");
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vdrum-transcribe: drums in a sound file to General MIDI drum notes"};
  std::string input, output, model, preset, pairs_file;
  std::vector<std::string> params, score;
  int format = 0;
  bool tsv = false, quiet = false, json = false, live = false, no_song_pass = false, no_kick_template = false,
       by_sound = false, confusion = false;
  std::string metal_namer = "keep-hi-hats", note_verifier = "on";
  double window_s = 0.05;
  app.add_option("input", input, "Sound file (anything libsndfile reads), mono or stereo");
  app.add_option("-o,--output", output, "Output file: a Standard MIDI File, or TSV with --tsv ('-' for stdout)");
  app.add_flag("--tsv", tsv, "Write time_s<TAB>note<TAB>velocity instead of MIDI");
  app.add_option("--format", format, "SMF format: 0 (one track) or 1 (tempo track + drum track)")->check(CLI::IsMember({0, 1}));
  app.add_option("--preset", preset, "Start from a preset: drum_bus or full_mix");
  app.add_option("--param", params, "NAME=VALUE, e.g. sensitivity=0.6 (repeatable; after --preset)");
  app.add_option("--model", model, "Run this detector model file alone (default: the plugin's, with its look-ahead set to Render)");
  app.add_flag("--live", live, "The plugin's Live look-ahead (its default, under 512 frames): the notes the plugin plays live");
  app.add_flag("--no-song-pass", no_song_pass,
               "Decide each hit alone, as the plugin's Render does (by default the offline model's weak peaks become notes "
               "where the song's sure hits of their drum recur, or where the live model hears them too, and a weak cymbal "
               "on a hi-hat note); the metal namer and the note verifier still hear 280 ms of each note");
  app.add_flag("--no-kick-template", no_kick_template,
               "Keep the kicks the model is unsure of even where their low end is unlike the song's sure kicks' (by "
               "default they are dropped: a bass or piano note on a mix; without the song pass, as the plugin's Render "
               "does, unlike the sure kicks heard before them)");
  app.add_option("--metal-namer", metal_namer,
                 "A small network that hears 280 ms of each hit (a ride rings, a closed hi-hat does not) names the "
                 "hi-hats and cymbals, after the song pass (with --no-song-pass as the plugin's Render does, each note as it "
                 "is decided). 'keep-hi-hats' (the default): it adds a cymbal where it hears one on a "
                 "hi-hat note, drops a cymbal note it hears as a hi-hat and names the others, and names each closed or open "
                 "hi-hat again, moving none; 'all' (with the song pass): it names every hi-hat "
                 "and cymbal note, moving notes between the two (on held-out songs rides, crashes and open hi-hats are named "
                 "better, and fewer hi-hats are found); 'off': the detector's names")
      ->check(CLI::IsMember({"off", "keep-hi-hats", "all"}));
  app.add_option("--note-verifier", note_verifier,
                 "Last, a small network that hears 280 ms of each note judges whether its drum sounded there (with "
                 "--no-song-pass as the plugin's Render does, each note as it is decided); 'on' (the default) drops the "
                 "notes it does not hear (a bass note taken for a tom on a mix, the ring of a ride taken for a hi-hat), "
                 "'off' keeps every note")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_flag("-q,--quiet", quiet, "No progress on stderr");
  app.add_option("--score", score, "Score EST against REF (MIDI or TSV) and print per-class P/R/F")->expected(2);
  app.add_option("--score-pairs", pairs_file, "Score every REF<TAB>EST line of this file, summed");
  app.add_option("--window", window_s, "Tolerance of --score in seconds")->check(CLI::Range(0.001, 1.0));
  app.add_flag("--json", json, "--score output as JSON (with the ten detected sounds)");
  app.add_flag("--by-sound", by_sound,
               "--score also per detected sound (closed, open and pedal hi-hat, high, mid and floor tom, crash, ride...)");
  app.add_flag("--confusion", confusion,
               "--score also where each class's errors fall: a missed hit by the nearest note of another class named "
               "within the window (a snare named a hi-hat), a false note by the nearest hit of another class struck");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "vdrum-transcribe: %s (see --help)\n", e.what());
    return 2;
  }

  try {
    if (!score.empty() || !pairs_file.empty()) return run_score(score, pairs_file, window_s, json, by_sound, confusion);
    if (input.empty()) throw std::runtime_error("no input file (see --help)");
    if (output.empty()) throw std::runtime_error("no output file: give -o OUT.mid (or --tsv -o OUT.tsv)");
    if (output == "-" && !tsv) throw std::runtime_error("-o - (stdout) needs --tsv");

    transcribe::TranscribeOptions options;
    options.params = transcribe::default_params();
    options.song_pass = !no_song_pass;
    options.kick_template = !no_kick_template;
    // Offline, nothing waits for the notes: the render look-ahead, unless --live.
    options.params[size_t(dsp::Param::Lookahead)] = live ? 0.f : 1.f;
    if (!preset.empty()) apply_preset(preset, options.params);
    for (const std::string& p : params) apply_param(p, options.params);
    if (live && !model.empty()) throw std::runtime_error("--live and --model: give one of them");
    // The namer and the verifier hear Render's notes too (--no-song-pass), as the plugin's Render
    // does, the namer keeping the hi-hats where they are; a live note cannot wait 280 ms for them.
    if (no_song_pass && metal_namer == "all") throw std::runtime_error("--metal-namer all names the song pass's notes: not with --no-song-pass");
    if (live) {
      if (app.count("--metal-namer") && metal_namer != "off")
        throw std::runtime_error("--metal-namer waits 280 ms after each note: not with --live");
      if (app.count("--note-verifier") && note_verifier != "off")
        throw std::runtime_error("--note-verifier waits 280 ms after each note: not with --live");
      metal_namer = "off";
      note_verifier = "off";
    }
    options.verify_notes = note_verifier == "on";
    options.metal_namer = metal_namer == "all"       ? transcribe::MetalNamerUse::All
                          : metal_namer == "keep-hi-hats" ? transcribe::MetalNamerUse::KeepHiHats
                                                     : transcribe::MetalNamerUse::Off;
    options = with_models(std::move(options), model);
    // A build without the namer's file keeps the detector's names, one without the verifier's every note.
    if (!runs_with_file(options.metal_namer != transcribe::MetalNamerUse::Off, options.metal_namer_path,
                        app.count("--metal-namer") > 0, "--metal-namer", {VDRUM_METAL_NAMER_BUILD_PATH, VDRUM_METAL_NAMER_INSTALL_PATH}))
      options.metal_namer = transcribe::MetalNamerUse::Off;
    options.verify_notes = runs_with_file(options.verify_notes, options.note_verifier_path, app.count("--note-verifier") > 0,
                                          "--note-verifier", {VDRUM_NOTE_VERIFIER_BUILD_PATH, VDRUM_NOTE_VERIFIER_INSTALL_PATH});

    const dsp::tools::AudioFile audio = dsp::tools::read_audio_file(input);
    const double seconds = double(audio.frames()) / audio.sample_rate;
    const bool tty = isatty(STDERR_FILENO);
    if (!quiet && seconds > 60)
      options.progress = [tty](double done) { std::fprintf(stderr, tty ? "\rvdrum-transcribe: %3.0f%%" : "vdrum-transcribe: %3.0f%%\n", done * 100); };
    const transcribe::Transcription result = transcribe::transcribe(audio, options);
    if (options.progress) std::fprintf(stderr, tty ? "\rvdrum-transcribe: 100%%\n" : "vdrum-transcribe: 100%%\n");
    if (result.dropped_hits)
      std::fprintf(stderr, "vdrum-transcribe: warning: %llu hits dropped\n", (unsigned long long)result.dropped_hits);

    if (tsv) {
      const std::string text = transcribe::format_note_tsv(result.notes);
      if (output == "-") std::fputs(text.c_str(), stdout);
      else transcribe::write_text_atomically(output, text);
    } else {
      SmfWriteOptions smf;
      smf.format = format;
      smf.track_name = "vdrum drums";
      write_smf(output, result.notes, smf);
    }
    if (!quiet)
      std::fprintf(stderr, "vdrum-transcribe: %zu notes in %.1f s of audio (latency %u frames compensated)\n",
                   result.notes.size(), seconds, result.latency_frames);
    if (!quiet && (result.metals.moved || result.metals.added || result.metals.dropped))
      std::fprintf(stderr, "vdrum-transcribe: the metal namer moved %zu notes between hi-hats and cymbals, added %zu cymbals and dropped %zu\n",
                   result.metals.moved, result.metals.added, result.metals.dropped);
    if (!quiet && result.unheard_notes)
      std::fprintf(stderr, "vdrum-transcribe: %zu notes the note verifier did not hear dropped (--note-verifier off keeps them)\n",
                   result.unheard_notes);
    if (!quiet && result.unlike_kicks)
      std::fprintf(stderr, "vdrum-transcribe: %zu unsure kicks unlike the sure ones dropped (--no-kick-template keeps them)\n",
                   result.unlike_kicks);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vdrum-transcribe: %s\n", e.what());
    return 1;
  }
}
