// The kit and pose files: the shipped ones load and follow the rules; bad ones are refused
// with one clear line; the parsers survive mutated input; DOWN poses reach the strike points.
#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <sstream>

#include "anim_test_util.hpp"
#include "vdrum/animation/ik.hpp"

using namespace vdrum;
using namespace vdrum::anim;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

std::string kit_error(const std::string& text) {
  try {
    const Kit k = parse_kit(text, "bad.toml");
    (void)solve_poses(k, load_poses(default_poses_path()));
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the shipped kits map all 47 GM sounds and give each limb its events") {
  for (const char* name : {"default", "left_handed", "open_handed"}) {
    INFO(name);
    const Kit kit = load_kit(data_file(std::string("kits/") + name + ".toml"));
    for (const GmPercussionSound& s : gm_percussion()) {
      INFO("note " << int(s.note));
      // The kit file agrees with the core table of the General MIDI sounds.
      REQUIRE(kit.gm_event(s.note) == s.event);
    }
    const bool lefty = std::string(name) == "left_handed";
    const EventSpec& bass = kit.event(DrumEvent::Bass);
    const EventSpec& pedal = kit.event(DrumEvent::HiHatPedal);
    CHECK(bass.limbs == std::array<bool, 4>{false, false, lefty, !lefty});
    CHECK(pedal.limbs == std::array<bool, 4>{false, false, !lefty, lefty});
    for (int e = 0; e < kDrumEventCount; ++e) {
      const DrumEvent ev = static_cast<DrumEvent>(e);
      if (ev == DrumEvent::Bass || ev == DrumEvent::HiHatPedal) continue;
      CHECK(kit.events[e].limbs == std::array<bool, 4>{true, true, false, false});
    }
  }
}

TEST_CASE("the left-handed kit is the default mirrored, in data alone") {
  const Kit a = load_kit(data_file("kits/default.toml"));
  const Kit b = load_kit(data_file("kits/left_handed.toml"));
  for (int e = 0; e < kDrumEventCount; ++e) {
    INFO(drum_event_name(static_cast<DrumEvent>(e)));
    const glm::vec3 p = a.events[e].hit_world, q = b.events[e].hit_world;
    CHECK(q.x == Approx(-p.x).margin(1e-5));
    CHECK(q.y == Approx(p.y).margin(1e-5));
    CHECK(q.z == Approx(p.z).margin(1e-5));
    if (is_arm(a.events[e].preferred)) CHECK(b.events[e].preferred == other_arm(a.events[e].preferred));
  }
}

TEST_CASE("malformed kit files are refused with one line naming the key") {
  const std::string good = slurp(data_file("kits/default.toml"));
  REQUIRE(kit_error(good).empty());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {replace_once(good, "[pieces.snare]\nposition = [0.06, 0.64, 0.40]", "[pieces.snare]\nposition = [0.06, 0.64]"),
       "pieces.snare.position: expected an array of 3 numbers"},
      {replace_once(good, "[pieces.snare]", "[pieces.snare_drum]"), "pieces.snare_drum: unknown kit piece"},
      {replace_once(good, "38 = \"SNARE\"", "38 = \"SNAER\""), "unknown drum event \"SNAER\""},
      {replace_once(good, "38 = \"SNARE\"\n", ""), "gm.38: missing"},
      {replace_once(good, "limbs = [\"right_leg\"]", "limbs = [\"left_arm\"]"), "events.BASS.limbs: a pedal is played by exactly one leg"},
      {replace_once(good, "limbs = [\"right_leg\"]", "limbs = [\"right_foot\"]"), "unknown limb \"right_foot\""},
      {replace_once(good, "elasticity = 0.7", "elasticity = 7"), "events.SNARE.elasticity: must be 0 to 1"},
      {replace_once(good, "diameter = 0.356", "diameter = \"wide\""), "pieces.snare.diameter: expected a number"},
      {replace_once(good, "[hands]", "[hands"), "bad.toml:"},
      {replace_once(good, "position = [0.42, 1.24, 0.66]", "position = [0.42, 2.60, 0.66]"), "out of reach"},
      {replace_once(good, "pivot = [-0.05, 0.08, 0.50]", "pivot = [-0.05, 0.27, 0.57]"), "beater.pivot"},
      {"", "pieces: missing"},
  };
  for (const auto& [text, expected] : cases) {
    INFO(expected);
    const std::string msg = kit_error(text);
    CHECK_THAT(msg, Catch::Contains(expected));
    CHECK(msg.find('\n') == std::string::npos);
  }
}

TEST_CASE("malformed pose files are refused with one line naming the key") {
  const std::string good = slurp(default_poses_path());
  REQUIRE_NOTHROW(parse_poses(good, "p.toml"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {replace_once(good, "ease = \"out\", power = 2.5", "ease = \"snap\", power = 2.5"), "expected linear, in, out or in_out"},
      {replace_once(good, "[scripts.after_before]", "[scripts.after_befor]"), "scripts.after_before: missing"},
      {replace_once(good, "wrist = { delay = 0.35", "wrist = { delay = 1.35"), "scripts.before_contact.wrist.delay: must be 0 to 0.9"},
      {replace_once(good, "before_s = 0.12", "before_s = -1"), "stroke.before_s"},
      {replace_once(good, "[strokes.CRASH]", "[strokes.CRASHH]"), "strokes.CRASHH: unknown drum event"},
      {replace_once(good, "lift_m = 0.12\npitch_deg = 12.0", "lift_m = 0.12\npitch = 12.0"), "strokes.RIDE.pitch: unknown key"},
      {replace_once(good, "elbow = [-80.0, -60.0]", "elbow = [-80.0]"), "neutral.right_arm.elbow: expected an array of 2 numbers"},
  };
  for (const auto& [text, expected] : cases) {
    INFO(expected);
    std::string msg;
    try {
      parse_poses(text, "p.toml");
    } catch (const DataError& e) {
      msg = e.what();
    }
    CHECK_THAT(msg, Catch::Contains(expected));
    CHECK(msg.find('\n') == std::string::npos);
  }
}

// The fuzz entry point's contract on deterministic mutations: parse or DataError, nothing else.
TEST_CASE("mutated kit and pose files never crash the parsers") {
  const std::string kit = slurp(data_file("kits/default.toml")), poses = slurp(default_poses_path());
  std::mt19937 rng(1234);
  int refused = 0, accepted = 0;
  for (int i = 0; i < 600; ++i) {
    std::string s = i % 2 ? kit : poses;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const size_t at = rng() % s.size();
      switch (rng() % 4) {
        case 0: s[at] = static_cast<char>(rng() % 256); break;
        case 1: s.erase(at, rng() % 40); break;
        case 2: s.insert(at, s.substr(rng() % s.size(), rng() % 30)); break;
        default: s.resize(at); break;
      }
      if (s.empty()) s = "x";
    }
    try {
      if (i % 2) parse_kit(s, "fuzz.toml");
      else parse_poses(s, "fuzz.toml");
      ++accepted;
    } catch (const DataError& e) {
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
      ++refused;
    }
  }
  CHECK(refused > 300);  // most mutations break the file, and each says why
  CHECK(accepted + refused == 600);
}

TEST_CASE("DOWN poses put the stick tip on every strike point (IK at load time)") {
  for (const char* name : {"default", "left_handed", "open_handed"}) {
    INFO(name);
    const Drummer& d = test::drummer(name);
    CHECK(d.poses.max_tip_error_m < 0.001f);
    for (int arm = 0; arm < 2; ++arm)
      for (int e = 0; e < kDrumEventCount; ++e) {
        if (!d.poses.valid[arm][e]) continue;
        JointAngles a = d.poses.base;
        set_limb(a, static_cast<Limb>(arm), d.poses.down[arm][e]);
        const glm::vec3 tip = node_point(d.poses.skeleton, a, arm ? Node::r_stick_tip : Node::l_stick_tip, {});
        const Animation none = Animation::plan(d, {});
        CHECK(glm::length(tip - none.strike_point(static_cast<Limb>(arm), static_cast<DrumEvent>(e))) < 0.001f);
        // UP is clear of the surface.
        set_limb(a, static_cast<Limb>(arm), d.poses.up[arm][e]);
        const glm::vec3 up = node_point(d.poses.skeleton, a, arm ? Node::r_stick_tip : Node::l_stick_tip, {});
        CHECK(glm::dot(up - d.kit.events[e].hit_world, d.kit.events[e].normal_world) > 0.04f);
      }
  }
}
