#pragma once
// Every user-facing parameter of percussion-detect, in one table. The TTL, the offline
// tool's options, the presets and the tests are all made from it, so a range is never
// written twice.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "vdrum/gm_drums.hpp"

namespace vdrum::dsp {

// The drums the detector names: the sounds its notes are scored by (vdrum/gm_drums.hpp).
using DrumClass = DetectedSound;
inline constexpr int kDrumClassCount = kDetectedSoundCount;

struct DrumClassInfo {
  std::string_view symbol;  // "kick", used in port symbols: enable_kick, note_kick
  std::string_view name;    // "Kick"
  uint8_t default_note;     // General MIDI
};
inline constexpr std::array<DrumClassInfo, kDrumClassCount> kDrumClasses{{
    {kDetectedSoundNames[0], "Kick", 36},
    {kDetectedSoundNames[1], "Snare", 38},
    {kDetectedSoundNames[2], "Closed hi-hat", 42},
    {kDetectedSoundNames[3], "Open hi-hat", 46},
    {kDetectedSoundNames[4], "Pedal hi-hat", 44},
    {kDetectedSoundNames[5], "High tom", 50},
    {kDetectedSoundNames[6], "Mid tom", 47},
    {kDetectedSoundNames[7], "Floor tom", 43},
    {kDetectedSoundNames[8], "Crash", 49},
    {kDetectedSoundNames[9], "Ride", 51},
}};

enum class ParamKind : uint8_t { Float, Integer, Toggle, Enum };

struct ParamInfo {
  std::string_view symbol;
  std::string_view name;
  ParamKind kind;
  float min, max, def;
  std::string_view unit;  // "ms", "dB", "" ...
  std::string_view comment;
};

// Global parameters, then per class: enable_<class>, then note_<class>.
enum class Param : uint8_t {
  Sensitivity,
  Source,         // 0: drum bus, 1: full mix (stronger suppression of harmonic sound)
  InputGainDb,
  SilenceGateDb,
  MinIntervalMs,
  NoteLengthMs,
  Channel,        // 1..16 as users count them
  VelocityCurve,  // exponent applied to the normalised strength
  Lookahead,      // 0: live (the plugin's model, under 512 frames at 44.1 kHz), 1: render (the offline model)
  GlobalCount
};
inline constexpr int kGlobalParamCount = static_cast<int>(Param::GlobalCount);

inline constexpr std::array<ParamInfo, kGlobalParamCount> kGlobalParams{{
    {"sensitivity", "Sensitivity", ParamKind::Float, 0.f, 1.f, 0.5f, "",
     "Higher finds softer hits and risks more false notes"},
    {"source", "Source", ParamKind::Enum, 0.f, 1.f, 0.f, "", "Drum bus, or a full mix with other instruments"},
    {"input_gain", "Input gain", ParamKind::Float, -24.f, 24.f, 0.f, "dB", "Gain before detection"},
    {"silence_gate", "Silence gate", ParamKind::Float, -90.f, -20.f, -60.f, "dB",
     "Below this level nothing is detected"},
    {"min_interval", "Minimum interval", ParamKind::Float, 5.f, 200.f, 30.f, "ms",
     "Shortest time between two hits of the same drum"},
    {"note_length", "Note length", ParamKind::Float, 5.f, 500.f, 50.f, "ms", "Time from note-on to note-off"},
    {"channel", "MIDI channel", ParamKind::Integer, 1.f, 16.f, 10.f, "", "Output channel, 10 for General MIDI drums"},
    {"velocity_curve", "Velocity curve", ParamKind::Float, 0.25f, 4.f, 1.f, "",
     "Exponent from hit strength to velocity: below 1 louder, above 1 softer"},
    {"lookahead", "Look-ahead", ParamKind::Enum, 0.f, 1.f, 0.f, "",
     "Live: under 512 frames of latency (about 10 ms). Render: about 12200 (280 ms), for bouncing: hears 70 ms into each hit to tell the drums apart, then 280 ms of it to name the hi-hats and cymbals and drop the notes whose drum it does not hear there"},
}};

inline constexpr ParamInfo enable_param(int cls) {
  return {kDrumClasses[cls].symbol, kDrumClasses[cls].name, ParamKind::Toggle, 0.f, 1.f, 1.f, "", "Detect this drum"};
}
inline constexpr ParamInfo note_param(int cls) {
  return {kDrumClasses[cls].symbol, kDrumClasses[cls].name, ParamKind::Integer, 0.f, 127.f,
          float(kDrumClasses[cls].default_note), "", "MIDI note for this drum"};
}

inline constexpr int kParamCount = kGlobalParamCount + 2 * kDrumClassCount;
inline constexpr int enable_index(int cls) { return kGlobalParamCount + cls; }
inline constexpr int note_index(int cls) { return kGlobalParamCount + kDrumClassCount + cls; }

// Presets: values that differ from the defaults. The model's thresholds for each source are
// chosen (scripts/train/ship.py) at sensitivity 0.5 and a 30 ms minimum interval, so the
// Full mix preset changes the source and the silence gate, not them.
struct PresetValue {
  std::string_view symbol;
  float value;
};
struct Preset {
  std::string_view symbol;  // "drum_bus"
  std::string_view label;   // "Drum bus"
  std::array<PresetValue, 4> values;
};
inline constexpr std::array<Preset, 2> kPresets{{
    {"drum_bus", "Drum bus", {{{"source", 0.f}, {"sensitivity", 0.5f}, {"silence_gate", -60.f}, {"min_interval", 30.f}}}},
    {"full_mix", "Full mix", {{{"source", 1.f}, {"sensitivity", 0.5f}, {"silence_gate", -50.f}, {"min_interval", 30.f}}}},
}};

// A parameter index's table entry, and the symbol a user types (LV2 port symbol,
// vdrum-transcribe --param): sensitivity, enable_kick, note_kick.
inline constexpr ParamInfo param_info(int index) {
  if (index < kGlobalParamCount) return kGlobalParams[index];
  if (index < kGlobalParamCount + kDrumClassCount) return enable_param(index - kGlobalParamCount);
  return note_param(index - kGlobalParamCount - kDrumClassCount);
}
inline std::string param_symbol(int index) {
  const std::string base(param_info(index).symbol);
  if (index < kGlobalParamCount) return base;
  if (index < kGlobalParamCount + kDrumClassCount) return "enable_" + base;
  return "note_" + base;
}

// What a host shows: "Sensitivity", "Kick: detect", "Kick: note".
inline std::string param_display_name(int index) {
  const std::string base(param_info(index).name);
  if (index < kGlobalParamCount) return base;
  if (index < kGlobalParamCount + kDrumClassCount) return base + ": detect";
  return base + ": note";
}

inline std::optional<int> param_index_of(std::string_view symbol) {
  for (int i = 0; i < kParamCount; ++i)
    if (param_symbol(i) == symbol) return i;
  return std::nullopt;
}

}  // namespace vdrum::dsp
