#include "vdrum/gm_drums.hpp"

#include <algorithm>

namespace vdrum {
namespace {

using E = DrumEvent;
using S = ScoreClass;
constexpr std::nullopt_t kNone = std::nullopt;

// clang-format off
constexpr std::array<GmPercussionSound, kGmPercussionCount> kSounds{{
  {35, "Acoustic Bass Drum", E::Bass,           false, S::KD},
  {36, "Bass Drum 1",        E::Bass,           false, S::KD},
  {37, "Side Stick",         E::SnareSideStick, false, S::SD},
  {38, "Acoustic Snare",     E::Snare,          false, S::SD},
  {39, "Hand Clap",          E::Snare,          true,  kNone},
  {40, "Electric Snare",     E::SnareRimShot,   false, S::SD},
  {41, "Low Floor Tom",      E::TomFloor,       false, S::TT},
  {42, "Closed Hi Hat",      E::HiHatClosed,    false, S::HH},
  {43, "High Floor Tom",     E::TomFloor,       false, S::TT},
  {44, "Pedal Hi-Hat",       E::HiHatPedal,     false, S::HH},
  {45, "Low Tom",            E::TomMid,         false, S::TT},
  {46, "Open Hi-Hat",        E::HiHatOpen,      false, S::HH},
  {47, "Low-Mid Tom",        E::TomMid,         false, S::TT},
  {48, "Hi-Mid Tom",         E::TomHigh,        false, S::TT},
  {49, "Crash Cymbal 1",     E::Crash,          false, S::CY},
  {50, "High Tom",           E::TomHigh,        false, S::TT},
  {51, "Ride Cymbal 1",      E::Ride,           false, S::CY},
  {52, "Chinese Cymbal",     E::Crash,          true,  S::CY},
  {53, "Ride Bell",          E::RideBell,       false, S::CY},
  {54, "Tambourine",         E::HiHatOpen,      true,  kNone},
  {55, "Splash Cymbal",      E::Crash,          true,  S::CY},
  {56, "Cowbell",            E::RideBell,       true,  kNone},
  {57, "Crash Cymbal 2",     E::Crash,          false, S::CY},
  {58, "Vibraslap",          kNone,             false, kNone},
  {59, "Ride Cymbal 2",      E::Ride,           false, S::CY},
  {60, "Hi Bongo",           E::TomHigh,        true,  kNone},
  {61, "Low Bongo",          E::TomMid,         true,  kNone},
  {62, "Mute Hi Conga",      E::TomHigh,        true,  kNone},
  {63, "Open Hi Conga",      E::TomMid,         true,  kNone},
  {64, "Low Conga",          E::TomFloor,       true,  kNone},
  {65, "High Timbale",       E::TomHigh,        true,  kNone},
  {66, "Low Timbale",        E::TomMid,         true,  kNone},
  {67, "High Agogo",         E::RideBell,       true,  kNone},
  {68, "Low Agogo",          E::RideBell,       true,  kNone},
  {69, "Cabasa",             E::HiHatClosed,    true,  kNone},
  {70, "Maracas",            E::HiHatClosed,    true,  kNone},
  {71, "Short Whistle",      kNone,             false, kNone},
  {72, "Long Whistle",       kNone,             false, kNone},
  {73, "Short Guiro",        kNone,             false, kNone},
  {74, "Long Guiro",         kNone,             false, kNone},
  {75, "Claves",             E::SnareSideStick, true,  kNone},
  {76, "Hi Wood Block",      E::SnareSideStick, true,  kNone},
  {77, "Low Wood Block",     E::SnareSideStick, true,  kNone},
  {78, "Mute Cuica",         kNone,             false, kNone},
  {79, "Open Cuica",         kNone,             false, kNone},
  {80, "Mute Triangle",      E::RideBell,       true,  kNone},
  {81, "Open Triangle",      E::RideBell,       true,  kNone},
}};
// clang-format on

constexpr std::array<std::string_view, kDrumEventCount> kEventNames{
    "BASS",      "SNARE",    "SNARE_SIDESTICK", "SNARE_RIMSHOT", "HIHAT_CLOSED", "HIHAT_OPEN", "HIHAT_PEDAL",
    "TOM_HIGH",  "TOM_MID",  "TOM_FLOOR",       "CRASH",         "RIDE",         "RIDE_BELL"};
constexpr std::array<KitPiece, kDrumEventCount> kEventPieces{
    KitPiece::Kick,    KitPiece::Snare,  KitPiece::Snare,    KitPiece::Snare, KitPiece::HiHat,
    KitPiece::HiHat,   KitPiece::HiHat,  KitPiece::TomHigh,  KitPiece::TomMid, KitPiece::TomFloor,
    KitPiece::Crash,   KitPiece::Ride,   KitPiece::Ride};
constexpr std::array<uint8_t, kDrumEventCount> kEventNotes{36, 38, 37, 40, 42, 46, 44, 50, 47, 43, 49, 51, 53};
constexpr std::array<std::string_view, kKitPieceCount> kPieceNames{
    "kick", "snare", "hihat", "tom_high", "tom_mid", "tom_floor", "crash", "ride"};
constexpr std::array<std::string_view, kScoreClassCount> kScoreNames{"KD", "SD", "HH", "TT", "CY"};
using D = DetectedSound;
constexpr std::array<DetectedSound, kDrumEventCount> kEventSounds{
    D::Kick,   D::Snare,  D::Snare,    D::Snare, D::HiHatClosed, D::HiHatOpen, D::HiHatPedal,
    D::TomHigh, D::TomMid, D::TomFloor, D::Crash, D::Ride,        D::Ride};

static_assert([] {
  for (int i = 0; i < kGmPercussionCount; ++i)
    if (kSounds[i].note != kGmPercussionFirst + i) return false;
  return true;
}(), "the table must list notes 35..81 in order");

template <typename Enum, size_t N>
std::optional<Enum> find_name(const std::array<std::string_view, N>& names, std::string_view name) {
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<Enum>(it - names.begin());
}

}  // namespace

const std::array<GmPercussionSound, kGmPercussionCount>& gm_percussion() { return kSounds; }

const GmPercussionSound* gm_percussion_sound(int note) {
  if (note < kGmPercussionFirst || note > kGmPercussionLast) return nullptr;
  return &kSounds[note - kGmPercussionFirst];
}

std::string_view drum_event_name(DrumEvent e) { return kEventNames.at(static_cast<size_t>(e)); }
std::optional<DrumEvent> drum_event_from_name(std::string_view name) { return find_name<DrumEvent>(kEventNames, name); }
std::string_view kit_piece_name(KitPiece p) { return kPieceNames.at(static_cast<size_t>(p)); }
std::optional<KitPiece> kit_piece_from_name(std::string_view name) { return find_name<KitPiece>(kPieceNames, name); }
KitPiece kit_piece_of(DrumEvent e) { return kEventPieces.at(static_cast<size_t>(e)); }
std::string_view score_class_name(ScoreClass c) { return kScoreNames.at(static_cast<size_t>(c)); }
uint8_t gm_note_of(DrumEvent e) { return kEventNotes.at(static_cast<size_t>(e)); }

std::optional<DetectedSound> detected_sound_of(int note) {
  const GmPercussionSound* s = gm_percussion_sound(note);
  if (!s || !s->score_class || !s->event) return std::nullopt;
  return kEventSounds.at(static_cast<size_t>(*s->event));
}
std::string_view detected_sound_name(DetectedSound d) { return kDetectedSoundNames.at(static_cast<size_t>(d)); }

std::vector<MappedDrumNote> map_gm_drums(const std::vector<NoteEvent>& notes, DrumMapReport* report) {
  std::vector<MappedDrumNote> out;
  out.reserve(notes.size());
  for (const NoteEvent& n : notes) {
    const GmPercussionSound* s = gm_percussion_sound(n.note);
    if (!s) {
      if (report) ++report->outside[n.note];
      continue;
    }
    if (!s->event) {
      if (report) ++report->unplayable[n.note];
      continue;
    }
    if (s->substitute && report) ++report->substituted[n.note];
    out.push_back({n, *s->event});
  }
  return out;
}

std::vector<NoteEvent> notes_on_channel(const std::vector<NoteEvent>& notes, uint8_t channel) {
  std::vector<NoteEvent> out;
  std::copy_if(notes.begin(), notes.end(), std::back_inserter(out),
               [channel](const NoteEvent& n) { return n.channel == channel; });
  return out;
}

}  // namespace vdrum
