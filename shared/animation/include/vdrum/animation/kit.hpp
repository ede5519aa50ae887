#pragma once
// The drum kit model, read from a kit file (TOML, documented in data/kits/README.md).
// Everything that differs between a right-handed, a left-handed or an open-handed drummer is
// data in the kit file: piece positions, preferred hands, pairwise hand distributions, crossings.
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "vdrum/animation/skeleton.hpp"
#include "vdrum/gm_drums.hpp"

namespace vdrum::anim {

// A kit or pose file the parser refuses: one line naming the file, the key and what is wrong.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PieceGeometry {
  bool present = false;
  glm::vec3 position{0.0f};  // centre of the playing surface (the kick: centre of the batter head)
  float diameter_m = 0.3f;
  float depth_m = 0.1f;       // shell depth (drums), cup height (cymbals)
  glm::vec2 tilt_deg{0.0f};   // rotation about X (towards the drummer), then about Z
  glm::mat4 frame{1.0f};      // world from piece: origin at `position`, +Y the surface normal
  glm::vec3 hit_local{0.0f};  // the main strike point (the `<piece>_hit` node), piece frame
  float swing_deg = 0.0f;     // cymbals: swing amplitude at full velocity
  float swing_hz = 0.0f, swing_decay_s = 0.0f;
};

struct EventSpec {
  bool playable = false;
  KitPiece piece = KitPiece::Snare;
  glm::vec3 hit_local{0.0f};   // strike point in the piece's frame
  glm::vec3 hit_world{0.0f};   // the same in world coordinates
  glm::vec3 normal_world{0.0f, 1.0f, 0.0f};
  std::array<bool, kLimbCount> limbs{};  // which limbs can play it
  Limb preferred = Limb::RightArm;
  float preference_weight = 1.0f;  // cost of the other hand, at long time gaps
  float elasticity = 0.5f;         // how far the stick bounces back, fraction of the stroke height
  int chord_priority = 0;          // three hand events at once: the two highest are played
};

// Where hands go when two events sound together: `left` is played by the left arm.
struct PairPreference {
  DrumEvent left;
  DrumEvent right;
};

// A foot pedal: the footboard turns about a hinge under the heel.
struct Pedal {
  glm::vec3 hinge{0.0f};
  float length_m = 0.25f;
  float down_deg = 8.0f;  // footboard angle above horizontal when pressed
  float up_deg = 22.0f;   // ... when released
};

struct Kit {
  std::string name;
  std::string source;  // file name, for messages
  glm::vec3 seat{0.0f, 0.56f, 0.0f};
  std::array<PieceGeometry, kKitPieceCount> pieces{};
  std::array<EventSpec, kDrumEventCount> events{};
  std::array<std::optional<DrumEvent>, kGmPercussionCount> gm{};  // note 35 + i
  std::vector<PairPreference> pairs;
  std::vector<PairPreference> crossings;  // hand positions that may cross (left event, right event)
  std::array<DrumEvent, 2> home{DrumEvent::Snare, DrumEvent::HiHatClosed};  // left arm, right arm
  Pedal kick_pedal, hihat_pedal;
  glm::vec3 beater_pivot{0.0f};
  float beater_back_deg = 50.0f;  // beater rotation away from the head at rest
  float hihat_open_gap_m = 0.015f;
  // Two hands on one drum strike this far apart: the left hand towards +X, the right towards -X
  // (piece frame), so rolls do not put both tips on one spot. At most 9 mm.
  float hit_spread_m = 0.008f;

  const EventSpec& event(DrumEvent e) const { return events[static_cast<size_t>(e)]; }
  const PieceGeometry& piece(KitPiece p) const { return pieces[static_cast<size_t>(p)]; }
  float beater_length() const;
  std::optional<DrumEvent> gm_event(int note) const;
  // The pairwise preference for two events sounding together, if the kit names one:
  // returns the event the left arm plays.
  std::optional<DrumEvent> pair_left(DrumEvent a, DrumEvent b) const;
  bool crossing_allowed(DrumEvent left, DrumEvent right) const;
};

Kit parse_kit(std::string_view toml_text, const std::string& source_name);
Kit load_kit(const std::string& path);

// Shipped data files: $VDRUM_DATA_DIR, <exe>/../share/vdrum, then the source tree's data/.
std::string data_file(const std::string& relative);
std::string default_kit_path();
std::string default_poses_path();

}  // namespace vdrum::anim
