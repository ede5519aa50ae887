#pragma once
// General MIDI percussion (notes 35 to 81) and the drum events of the drum kit model.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string_view>
#include <vector>

#include "vdrum/note_event.hpp"

namespace vdrum {

inline constexpr uint8_t kGmPercussionFirst = 35;
inline constexpr uint8_t kGmPercussionLast = 81;
inline constexpr int kGmPercussionCount = kGmPercussionLast - kGmPercussionFirst + 1;  // 47

// What a drummer on a standard kit plays. Variants (side stick, rim shot, bell) are
// separate events because the stroke differs, though the piece struck is the same.
enum class DrumEvent : uint8_t {
  Bass,
  Snare,
  SnareSideStick,
  SnareRimShot,
  HiHatClosed,
  HiHatOpen,
  HiHatPedal,
  TomHigh,
  TomMid,
  TomFloor,
  Crash,
  Ride,
  RideBell,
  Count
};
inline constexpr int kDrumEventCount = static_cast<int>(DrumEvent::Count);

// The kit pieces a drum event strikes.
enum class KitPiece : uint8_t { Kick, Snare, HiHat, TomHigh, TomMid, TomFloor, Crash, Ride, Count };
inline constexpr int kKitPieceCount = static_cast<int>(KitPiece::Count);

// The five classes drum transcription is scored by (as in the MIREX/ENST literature).
enum class ScoreClass : uint8_t { KD, SD, HH, TT, CY, Count };
inline constexpr int kScoreClassCount = static_cast<int>(ScoreClass::Count);

// The ten sounds the percussion detector names (its DrumClass), each on a note of its own, and
// scores finer than by the five classes: a ride named a crash, or an open hi-hat named a closed
// one, is wrong here. Side stick and rim shot are the snare's, the bell the ride's. The order
// is part of the plugin's port layout: append only.
enum class DetectedSound : uint8_t {
  Kick,
  Snare,
  HiHatClosed,
  HiHatOpen,
  HiHatPedal,
  TomHigh,
  TomMid,
  TomFloor,
  Crash,
  Ride,
  Count
};
inline constexpr int kDetectedSoundCount = static_cast<int>(DetectedSound::Count);
// Their names, as the plugin's port symbols (enable_kick, note_hihat_open) and the scorer's rows.
inline constexpr std::array<std::string_view, kDetectedSoundCount> kDetectedSoundNames{
    "kick", "snare", "hihat_closed", "hihat_open", "hihat_pedal", "tom_high", "tom_mid", "tom_floor", "crash", "ride"};

struct GmPercussionSound {
  uint8_t note;
  std::string_view name;                 // the name in the General MIDI 1 specification
  std::optional<DrumEvent> event;        // empty: no piece of a standard kit can play it
  bool substitute;                       // true: played on the nearest piece, not its own instrument
  std::optional<ScoreClass> score_class; // empty: not scored (percussion outside the kit)
};

// All 47 sounds, note 35 first.
const std::array<GmPercussionSound, kGmPercussionCount>& gm_percussion();
// The sound of a note, or nullptr outside 35..81.
const GmPercussionSound* gm_percussion_sound(int note);

std::string_view drum_event_name(DrumEvent e);   // "BASS", "SNARE", "HIHAT_CLOSED", ...
std::optional<DrumEvent> drum_event_from_name(std::string_view name);
std::string_view kit_piece_name(KitPiece p);     // "kick", "snare", "hihat", "tom_high", ...
std::optional<KitPiece> kit_piece_from_name(std::string_view name);
KitPiece kit_piece_of(DrumEvent e);
std::string_view score_class_name(ScoreClass c);  // "KD", "SD", ...
// The detected sound of a scored note (one with a score class), or empty.
std::optional<DetectedSound> detected_sound_of(int note);
std::string_view detected_sound_name(DetectedSound d);  // "kick", "hihat_open", ... as kit_piece_name
// The General MIDI note a drum event is written as (BASS -> 36, SNARE -> 38, ...).
uint8_t gm_note_of(DrumEvent e);

// Drum events of a list of notes. Notes the map cannot play are kept in the report,
// counted per note number, never dropped silently.
struct DrumMapReport {
  std::map<uint8_t, int> unplayable;  // notes 35..81 with no kit piece
  std::map<uint8_t, int> outside;     // notes outside 35..81
  std::map<uint8_t, int> substituted; // notes played on the nearest piece
  bool clean() const { return unplayable.empty() && outside.empty(); }
};
struct MappedDrumNote {
  NoteEvent note;
  DrumEvent event;
};
std::vector<MappedDrumNote> map_gm_drums(const std::vector<NoteEvent>& notes, DrumMapReport* report);

}  // namespace vdrum
