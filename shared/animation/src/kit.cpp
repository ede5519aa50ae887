#include "vdrum/animation/kit.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "toml_util.hpp"

namespace vdrum::anim {
namespace {

using tomlu::Ctx;

std::optional<Limb> limb_from_name(std::string_view s) {
  for (int i = 0; i < kLimbCount; ++i)
    if (limb_name(static_cast<Limb>(i)) == s) return static_cast<Limb>(i);
  return std::nullopt;
}

DrumEvent event_named(const std::string& s, const Ctx& c, const std::string& key) {
  auto e = drum_event_from_name(s);
  if (!e) c.fail(key, "unknown drum event \"" + s + "\"");
  return *e;
}

Limb limb_named(const std::string& s, const Ctx& c, const std::string& key) {
  auto l = limb_from_name(s);
  if (!l) c.fail(key, "unknown limb \"" + s + "\" (left_arm, right_arm, left_leg, right_leg)");
  return *l;
}

glm::mat4 piece_frame(glm::vec3 pos, glm::vec2 tilt_deg) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), pos);
  m = glm::rotate(m, glm::radians(tilt_deg.x), {1, 0, 0});
  return glm::rotate(m, glm::radians(tilt_deg.y), {0, 0, 1});
}

Pedal parse_pedal(const toml::table& root, std::string_view k, const Ctx& c) {
  const std::string key(k);
  const toml::table& t = tomlu::table(root.get(k), c, key);
  Pedal p;
  const toml::node* h = t.get("hinge");
  if (!h) c.fail(key + ".hinge", "missing");
  p.hinge = tomlu::vec<3>(*h, c, key + ".hinge");
  p.length_m = static_cast<float>(tomlu::number_or(t, "length", p.length_m, c, key));
  p.down_deg = static_cast<float>(tomlu::number_or(t, "down_deg", p.down_deg, c, key));
  p.up_deg = static_cast<float>(tomlu::number_or(t, "up_deg", p.up_deg, c, key));
  if (p.length_m < 0.1f || p.length_m > 0.5f) c.fail(key + ".length", "must be 0.1 to 0.5 m");
  if (!(p.up_deg > p.down_deg)) c.fail(key, "up_deg must be above down_deg");
  return p;
}

}  // namespace

float Kit::beater_length() const { return glm::length(piece(KitPiece::Kick).frame * glm::vec4(piece(KitPiece::Kick).hit_local, 1.0f) - glm::vec4(beater_pivot, 1.0f)); }

std::optional<DrumEvent> Kit::gm_event(int note) const {
  if (note < kGmPercussionFirst || note > kGmPercussionLast) return std::nullopt;
  return gm[static_cast<size_t>(note - kGmPercussionFirst)];
}

std::optional<DrumEvent> Kit::pair_left(DrumEvent a, DrumEvent b) const {
  for (const auto& p : pairs) {
    if (p.left == a && p.right == b) return a;
    if (p.left == b && p.right == a) return b;
  }
  return std::nullopt;
}

bool Kit::crossing_allowed(DrumEvent left, DrumEvent right) const {
  for (const auto& p : crossings)
    if (p.left == left && p.right == right) return true;
  return false;
}

Kit parse_kit(std::string_view text, const std::string& source_name) {
  const Ctx c{source_name};
  const toml::table root = tomlu::parse(text, c);
  Kit kit;
  kit.source = source_name;
  kit.name = root.get("name") ? tomlu::str(root.get("name"), c, "name") : source_name;
  kit.seat = tomlu::vec_or<3>(root, "seat", kit.seat, c, "seat");

  const toml::table& pieces = tomlu::table(root.get("pieces"), c, "pieces");
  for (auto&& [k, node] : pieces) {
    const std::string key = "pieces." + std::string(k.str());
    auto p = kit_piece_from_name(k.str());
    if (!p) c.fail(key, "unknown kit piece (kick, snare, hihat, tom_high, tom_mid, tom_floor, crash, ride)");
    const toml::table& t = tomlu::table(&node, c, key);
    PieceGeometry& g = kit.pieces[static_cast<size_t>(*p)];
    g.present = true;
    const toml::node* pos = t.get("position");
    if (!pos) c.fail(key + ".position", "missing");
    g.position = tomlu::vec<3>(*pos, c, key + ".position");
    g.diameter_m = static_cast<float>(tomlu::number_or(t, "diameter", g.diameter_m, c, key));
    g.depth_m = static_cast<float>(tomlu::number_or(t, "depth", g.depth_m, c, key));
    if (g.diameter_m < 0.05f || g.diameter_m > 1.0f) c.fail(key + ".diameter", "must be 0.05 to 1 m");
    if (g.depth_m < 0.0f || g.depth_m > 1.0f) c.fail(key + ".depth", "must be 0 to 1 m");
    if (glm::length(g.position) > 5.0f) c.fail(key + ".position", "more than 5 m from the drummer");
    g.tilt_deg = tomlu::vec_or<2>(t, "tilt_deg", g.tilt_deg, c, key);
    const glm::vec2 hit = tomlu::vec_or<2>(t, "hit", glm::vec2(0.0f), c, key);
    if (glm::length(hit) > g.diameter_m * 0.5f) c.fail(key + ".hit", "outside the playing surface");
    g.hit_local = {hit.x, 0.0f, hit.y};
    g.frame = piece_frame(g.position, g.tilt_deg);
    g.swing_deg = static_cast<float>(tomlu::number_or(t, "swing_deg", 0.0, c, key));
    g.swing_hz = static_cast<float>(tomlu::number_or(t, "swing_hz", 1.5, c, key));
    g.swing_decay_s = static_cast<float>(tomlu::number_or(t, "swing_decay_s", 1.0, c, key));
    if (g.swing_hz <= 0.0f || g.swing_decay_s <= 0.0f) c.fail(key, "swing_hz and swing_decay_s must be positive");
  }
  for (int i = 0; i < kKitPieceCount; ++i)
    if (!kit.pieces[i].present) c.fail("pieces." + std::string(kit_piece_name(static_cast<KitPiece>(i))), "missing");

  kit.kick_pedal = parse_pedal(root, "kick_pedal", c);
  kit.hihat_pedal = parse_pedal(root, "hihat_pedal", c);
  {
    const toml::table& b = tomlu::table(root.get("beater"), c, "beater");
    if (!b.get("pivot")) c.fail("beater.pivot", "missing");
    kit.beater_pivot = tomlu::vec<3>(*b.get("pivot"), c, "beater.pivot");
    kit.beater_back_deg = static_cast<float>(tomlu::number_or(b, "back_deg", kit.beater_back_deg, c, "beater"));
    const float len = kit.beater_length();
    if (len < 0.08f || len > 0.4f) c.fail("beater.pivot", "the beater (pivot to kick hit) must be 0.08 to 0.4 m long");
  }
  if (const toml::node* h = root.get("hihat")) {
    const toml::table& t = tomlu::table(h, c, "hihat");
    kit.hihat_open_gap_m = static_cast<float>(tomlu::number_or(t, "open_gap", kit.hihat_open_gap_m, c, "hihat"));
    if (kit.hihat_open_gap_m < 0.0f || kit.hihat_open_gap_m > 0.05f) c.fail("hihat.open_gap", "must be 0 to 0.05 m");
  }

  const toml::table& events = tomlu::table(root.get("events"), c, "events");
  for (auto&& [k, node] : events) {
    const std::string key = "events." + std::string(k.str());
    const DrumEvent e = event_named(std::string(k.str()), c, "events");
    const toml::table& t = tomlu::table(&node, c, key);
    EventSpec& s = kit.events[static_cast<size_t>(e)];
    s.playable = true;
    s.piece = kit_piece_of(e);
    const PieceGeometry& g = kit.piece(s.piece);
    s.hit_local = g.hit_local;
    if (const toml::node* h = t.get("hit")) {
      const glm::vec2 hit = tomlu::vec<2>(*h, c, key + ".hit");
      if (glm::length(hit) > g.diameter_m * 0.5f + 0.01f) c.fail(key + ".hit", "outside the playing surface");
      s.hit_local = {hit.x, 0.0f, hit.y};
    }
    if (e == DrumEvent::HiHatOpen) s.hit_local.y += kit.hihat_open_gap_m;  // the top cymbal is lifted
    s.hit_world = glm::vec3(g.frame * glm::vec4(s.hit_local, 1.0f));
    s.normal_world = glm::normalize(glm::vec3(g.frame * glm::vec4(0, 1, 0, 0)));
    if (s.piece == KitPiece::Kick) s.normal_world = glm::normalize(glm::vec3(g.frame * glm::vec4(0, 0, -1, 0)));
    const toml::array* limbs = t.get("limbs") ? t.get("limbs")->as_array() : nullptr;
    if (!limbs || limbs->empty()) c.fail(key + ".limbs", "expected a non-empty array of limb names");
    for (size_t i = 0; i < limbs->size(); ++i)
      s.limbs[static_cast<size_t>(limb_named(tomlu::str(limbs->get(i), c, key + ".limbs"), c, key + ".limbs"))] = true;
    const bool pedal_event = e == DrumEvent::Bass || e == DrumEvent::HiHatPedal;
    const int arms = s.limbs[0] + s.limbs[1], legs = s.limbs[2] + s.limbs[3];
    if (pedal_event && (legs != 1 || arms != 0)) c.fail(key + ".limbs", "a pedal is played by exactly one leg");
    if (!pedal_event && legs != 0) c.fail(key + ".limbs", "only BASS and HIHAT_PEDAL are played by a leg");
    s.preferred = t.get("preferred") ? limb_named(tomlu::str(t.get("preferred"), c, key + ".preferred"), c, key + ".preferred")
                                     : (s.limbs[1] ? Limb::RightArm : s.limbs[0] ? Limb::LeftArm
                                        : s.limbs[2] ? Limb::LeftLeg : Limb::RightLeg);
    if (!s.limbs[static_cast<size_t>(s.preferred)]) c.fail(key + ".preferred", "not one of the event's limbs");
    s.preference_weight = static_cast<float>(tomlu::number_or(t, "preference_weight", 1.0, c, key));
    s.elasticity = static_cast<float>(tomlu::number_or(t, "elasticity", 0.5, c, key));
    s.chord_priority = static_cast<int>(tomlu::number_or(t, "chord_priority", 0, c, key));
    if (s.elasticity < 0.0f || s.elasticity > 1.0f) c.fail(key + ".elasticity", "must be 0 to 1");
    if (s.preference_weight < 0.0f || s.preference_weight > 100.0f) c.fail(key + ".preference_weight", "must be 0 to 100");
  }
  for (DrumEvent e : {DrumEvent::Bass, DrumEvent::HiHatPedal})
    if (!kit.event(e).playable) c.fail("events." + std::string(drum_event_name(e)), "missing");
  if (kit.event(DrumEvent::Bass).limbs == kit.event(DrumEvent::HiHatPedal).limbs)
    c.fail("events.HIHAT_PEDAL.limbs", "the kick and the hi-hat pedal need different legs");

  const toml::table& gm = tomlu::table(root.get("gm"), c, "gm");
  for (auto&& [k, node] : gm) {
    const std::string key = "gm." + std::string(k.str());
    int note = -1;
    try {
      size_t used = 0;
      note = std::stoi(std::string(k.str()), &used);
      if (used != k.str().size()) note = -1;
    } catch (const std::exception&) {
    }
    if (note < kGmPercussionFirst || note > kGmPercussionLast) c.fail(key, "not a General MIDI percussion note (35 to 81)");
    const std::string v = tomlu::str(&node, c, key);
    if (v == "NONE") continue;
    const DrumEvent e = event_named(v, c, key);
    if (!kit.event(e).playable) c.fail(key, "maps to " + v + ", which has no [events." + v + "]");
    kit.gm[static_cast<size_t>(note - kGmPercussionFirst)] = e;
  }
  for (int n = kGmPercussionFirst; n <= kGmPercussionLast; ++n)
    if (!gm.get(std::to_string(n))) c.fail("gm." + std::to_string(n), "missing (list all 47 sounds; \"NONE\" if unplayable)");

  auto hand_pairs = [&](std::string_view name, std::vector<PairPreference>& out) {
    const toml::node* n = root.get(name);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) c.fail(std::string(name), "expected an array of tables [[" + std::string(name) + "]]");
    for (size_t i = 0; i < a->size(); ++i) {
      const std::string key = std::string(name) + "[" + std::to_string(i) + "]";
      const toml::table& t = tomlu::table(a->get(i), c, key);
      PairPreference p{event_named(tomlu::str(t.get("left"), c, key + ".left"), c, key + ".left"),
                       event_named(tomlu::str(t.get("right"), c, key + ".right"), c, key + ".right")};
      if (!kit.event(p.left).limbs[0]) c.fail(key + ".left", "the left arm cannot play it");
      if (!kit.event(p.right).limbs[1]) c.fail(key + ".right", "the right arm cannot play it");
      out.push_back(p);
    }
  };
  hand_pairs("pairs", kit.pairs);
  hand_pairs("crossings", kit.crossings);
  if (const toml::node* h = root.get("hands")) {
    const toml::table& t = tomlu::table(h, c, "hands");
    kit.home[0] = event_named(tomlu::str(t.get("left_home"), c, "hands.left_home"), c, "hands.left_home");
    kit.home[1] = event_named(tomlu::str(t.get("right_home"), c, "hands.right_home"), c, "hands.right_home");
    for (int i = 0; i < 2; ++i)
      if (!kit.event(kit.home[i]).limbs[i]) c.fail(i ? "hands.right_home" : "hands.left_home", "that arm cannot play it");
    kit.hit_spread_m = static_cast<float>(tomlu::number_or(t, "hit_spread", kit.hit_spread_m, c, "hands"));
    if (kit.hit_spread_m < 0.0f || kit.hit_spread_m > 0.009f) c.fail("hands.hit_spread", "must be 0 to 0.009 m");
  }
  return kit;
}

static std::string read_text(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  if (s.size() > (4u << 20)) throw DataError(path + ": too large for a " + std::string(what));
  return s;
}

Kit load_kit(const std::string& path) { return parse_kit(read_text(path, "kit file"), path); }

std::string read_data_text(const std::string& path, const char* what) { return read_text(path, what); }

std::string data_file(const std::string& rel) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("VDRUM_DATA_DIR")) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "vdrum");
  dirs.emplace_back(VDRUM_INSTALL_DATA_DIR);
  dirs.emplace_back(VDRUM_SOURCE_DATA_DIR);
  for (const auto& d : dirs)
    if (fs::exists(d / rel, ec)) return (d / rel).string();
  throw DataError("data file " + rel + " not found (set VDRUM_DATA_DIR)");
}

std::string default_kit_path() { return data_file("kits/default.toml"); }
std::string default_poses_path() { return data_file("poses/default.toml"); }

}  // namespace vdrum::anim
