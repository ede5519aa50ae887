#include "vdrum/animation/poses.hpp"

#include <cmath>

#include "toml_util.hpp"
#include "vdrum/animation/ik.hpp"

namespace vdrum::anim {

std::string read_data_text(const std::string& path, const char* what);  // kit.cpp

namespace {

using tomlu::Ctx;

float rad(float deg) { return deg * 3.14159265358979f / 180.0f; }

LimbPose parse_limb(const toml::table& t, const char* j0, const char* j1, const char* j2, const Ctx& c,
                    const std::string& key) {
  LimbPose p;
  const glm::vec3 a = tomlu::vec_or<3>(t, j0, glm::vec3(0.0f), c, key);
  const glm::vec2 b = tomlu::vec_or<2>(t, j1, glm::vec2(0.0f), c, key);
  const glm::vec2 w = tomlu::vec_or<2>(t, j2, glm::vec2(0.0f), c, key);
  p.q = {rad(a.x), rad(a.y), rad(a.z), rad(b.x), rad(b.y), rad(w.x), rad(w.y)};
  return p;
}

StrokeShape parse_shape(const toml::table& t, StrokeShape s, const Ctx& c, const std::string& key) {
  s.lift_m = static_cast<float>(tomlu::number_or(t, "lift_m", s.lift_m, c, key));
  s.grip_lift_m = static_cast<float>(tomlu::number_or(t, "grip_lift_m", s.grip_lift_m, c, key));
  s.pitch_deg = static_cast<float>(tomlu::number_or(t, "pitch_deg", s.pitch_deg, c, key));
  s.inward_deg = static_cast<float>(tomlu::number_or(t, "inward_deg", s.inward_deg, c, key));
  s.roll_spread_m = static_cast<float>(tomlu::number_or(t, "roll_spread_m", s.roll_spread_m, c, key));
  if (s.lift_m < 0.0f || s.lift_m > 0.6f) c.fail(key + ".lift_m", "must be 0 to 0.6 m");
  if (s.grip_lift_m < 0.0f || s.grip_lift_m > 0.3f) c.fail(key + ".grip_lift_m", "must be 0 to 0.3 m");
  if (s.pitch_deg < -30.0f || s.pitch_deg > 60.0f) c.fail(key + ".pitch_deg", "must be -30 to 60 degrees");
  if (s.inward_deg < -45.0f || s.inward_deg > 45.0f) c.fail(key + ".inward_deg", "must be -45 to 45 degrees");
  if (s.roll_spread_m < 0.0f || s.roll_spread_m > 0.3f) c.fail(key + ".roll_spread_m", "must be 0 to 0.3 m");
  return s;
}

JointScript parse_script(const toml::node& n, const Ctx& c, const std::string& key) {
  const toml::table& t = tomlu::table(&n, c, key);
  JointScript s;
  s.delay = static_cast<float>(tomlu::number_or(t, "delay", 0.0, c, key));
  s.power = static_cast<float>(tomlu::number_or(t, "power", 2.0, c, key));
  if (s.delay < 0.0f || s.delay > 0.9f) c.fail(key + ".delay", "must be 0 to 0.9");
  if (s.power < 1.0f || s.power > 6.0f) c.fail(key + ".power", "must be 1 to 6");
  if (const toml::node* e = t.get("ease")) {
    const std::string v = tomlu::str(e, c, key + ".ease");
    if (v == "linear") s.ease = Ease::Linear;
    else if (v == "in") s.ease = Ease::In;
    else if (v == "out") s.ease = Ease::Out;
    else if (v == "in_out") s.ease = Ease::InOut;
    else c.fail(key + ".ease", "expected linear, in, out or in_out");
  }
  return s;
}

}  // namespace

std::string_view segment_name(Segment s) {
  constexpr std::array<std::string_view, kSegmentCount> n{"before_contact", "contact_after", "after_before"};
  return n.at(static_cast<size_t>(s));
}

// x^p, cheap for the usual whole powers (the sampler calls this per joint per frame).
static float ipow(float x, float p) {
  if (p == 2.0f) return x * x;
  if (p == 3.0f) return x * x * x;
  return std::pow(x, p);
}

float JointScript::operator()(float u) const {
  float x = (u - delay) / (1.0f - delay);
  x = x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x);
  switch (ease) {
    case Ease::In: return ipow(x, power);
    case Ease::Out: return 1.0f - ipow(1.0f - x, power);
    case Ease::InOut: return x < 0.5f ? 0.5f * ipow(2.0f * x, power) : 1.0f - 0.5f * ipow(2.0f - 2.0f * x, power);
    default: return x;
  }
}

PoseData parse_poses(std::string_view text, const std::string& source_name) {
  const Ctx c{source_name};
  const toml::table root = tomlu::parse(text, c);
  PoseData d;
  d.source = source_name;
  const toml::table& neutral = tomlu::table(root.get("neutral"), c, "neutral");
  d.right_arm_neutral = parse_limb(tomlu::table(neutral.get("right_arm"), c, "neutral.right_arm"), "shoulder", "elbow",
                                   "wrist", c, "neutral.right_arm");
  d.right_leg_neutral = parse_limb(tomlu::table(neutral.get("right_leg"), c, "neutral.right_leg"), "hip", "knee",
                                   "ankle", c, "neutral.right_leg");
  d.vl5 = glm::radians(tomlu::vec_or<3>(neutral, "vl5", glm::vec3(0.0f), c, "neutral"));
  d.skullbase = glm::radians(tomlu::vec_or<3>(neutral, "skullbase", glm::vec3(0.0f), c, "neutral"));

  if (const toml::node* s = root.get("stroke")) {
    const toml::table& t = tomlu::table(s, c, "stroke");
    StrokeTiming& tm = d.timing;
    tm.before_s = tomlu::number_or(t, "before_s", tm.before_s, c, "stroke");
    tm.after_s = tomlu::number_or(t, "after_s", tm.after_s, c, "stroke");
    tm.min_lift = static_cast<float>(tomlu::number_or(t, "min_lift", tm.min_lift, c, "stroke"));
    tm.travel_max_s = tomlu::number_or(t, "travel_max_s", tm.travel_max_s, c, "stroke");
    tm.idle_home_s = tomlu::number_or(t, "idle_home_s", tm.idle_home_s, c, "stroke");
    if (tm.before_s < 0.01 || tm.before_s > 1.0) c.fail("stroke.before_s", "must be 0.01 to 1 s");
    if (tm.after_s < 0.01 || tm.after_s > 1.0) c.fail("stroke.after_s", "must be 0.01 to 1 s");
    if (tm.min_lift < 0.0f || tm.min_lift > 1.0f) c.fail("stroke.min_lift", "must be 0 to 1");
    if (tm.travel_max_s < 0.05 || tm.travel_max_s > 5.0) c.fail("stroke.travel_max_s", "must be 0.05 to 5 s");
    if (tm.idle_home_s < 0.1 || tm.idle_home_s > 60.0) c.fail("stroke.idle_home_s", "must be 0.1 to 60 s");
  }

  if (const toml::node* n = root.get("torso")) {
    const toml::table& t = tomlu::table(n, c, "torso");
    const double twist = tomlu::number_or(t, "lean_twist_deg", 0.0, c, "torso");
    const double bend = tomlu::number_or(t, "lean_bend_deg", 0.0, c, "torso");
    if (twist < 0.0 || twist > 15.0) c.fail("torso.lean_twist_deg", "must be 0 to 15 degrees");
    if (bend < 0.0 || bend > 15.0) c.fail("torso.lean_bend_deg", "must be 0 to 15 degrees");
    d.lean_twist = static_cast<float>(glm::radians(twist));
    d.lean_bend = static_cast<float>(glm::radians(bend));
  }

  StrokeShape def;
  const toml::table* strokes = root.get("strokes") ? root.get("strokes")->as_table() : nullptr;
  if (root.get("strokes") && !strokes) c.fail("strokes", "expected a table");
  if (strokes && strokes->get("default")) def = parse_shape(tomlu::table(strokes->get("default"), c, "strokes.default"), def, c, "strokes.default");
  for (auto& per_limb : d.shapes) per_limb.fill(def);
  if (strokes) {
    for (auto&& [k, node] : *strokes) {
      if (k.str() == "default") continue;
      const std::string key = "strokes." + std::string(k.str());
      auto e = drum_event_from_name(k.str());
      if (!e) c.fail(key, "unknown drum event");
      const toml::table& t = tomlu::table(&node, c, key);
      const StrokeShape s = parse_shape(t, def, c, key);
      for (int l = 0; l < kLimbCount; ++l) {
        const std::string ln(limb_name(static_cast<Limb>(l)));
        d.shapes[static_cast<size_t>(*e)][l] =
            t.get(ln) ? parse_shape(tomlu::table(t.get(ln), c, key + "." + ln), s, c, key + "." + ln) : s;
      }
      for (auto&& [k2, n2] : t)
        if (!n2.is_table() && k2.str() != "lift_m" && k2.str() != "grip_lift_m" && k2.str() != "pitch_deg" &&
            k2.str() != "inward_deg" && k2.str() != "roll_spread_m")
          c.fail(key + "." + std::string(k2.str()), "unknown key");
    }
  }

  const toml::table& scripts = tomlu::table(root.get("scripts"), c, "scripts");
  for (int s = 0; s < kSegmentCount; ++s) {
    const std::string sn(segment_name(static_cast<Segment>(s)));
    const toml::table& t = tomlu::table(scripts.get(sn), c, "scripts." + sn);
    const char* arm[3] = {"shoulder", "elbow", "wrist"};
    const char* leg[3] = {"hip", "knee", "ankle"};
    for (int j = 0; j < 3; ++j) {
      const std::string ka = "scripts." + sn + "." + arm[j], kl = "scripts." + sn + "." + leg[j];
      if (!t.get(arm[j])) c.fail(ka, "missing");
      d.arm_scripts[s][j] = parse_script(*t.get(arm[j]), c, ka);
      d.leg_scripts[s][j] = t.get(leg[j]) ? parse_script(*t.get(leg[j]), c, kl) : JointScript{};
    }
  }
  return d;
}

PoseData load_poses(const std::string& path) { return parse_poses(read_data_text(path, "pose file"), path); }

namespace {

LimbPose mirror(const LimbPose& p) {
  LimbPose m = p;
  m.q[1] = -p.q[1];
  m.q[2] = -p.q[2];
  m.q[4] = -p.q[4];
  m.q[6] = -p.q[6];
  return m;
}

LimbPose wrap_near(LimbPose p, const LimbPose& ref) {
  constexpr float kTurn = 6.28318530718f;
  for (int i = 0; i < kLimbDof; ++i) p.q[i] -= kTurn * std::round((p.q[i] - ref.q[i]) / kTurn);
  return p;
}

std::string what(Limb l, DrumEvent e) { return std::string(limb_name(l)) + " on " + std::string(drum_event_name(e)); }

}  // namespace

PoseSet solve_poses(const Kit& kit, const PoseData& data) {
  PoseSet ps{Skeleton({}, kit.seat), data, {}, {}, {}, {}, {}, {}, {}, {}, 0.0f};
  const Skeleton& sk = ps.skeleton;
  ps.base[idx(Node::vl5)] = data.vl5;
  ps.base[idx(Node::skullbase)] = data.skullbase;
  const std::array<LimbPose, kLimbCount> neutral{mirror(data.right_arm_neutral), data.right_arm_neutral,
                                                 mirror(data.right_leg_neutral), data.right_leg_neutral};
  JointAngles base = ps.base;
  for (int l = 0; l < kLimbCount; ++l) set_limb(base, static_cast<Limb>(l), neutral[l]);
  std::array<glm::mat4, kNodeCount> world;
  for (int k = 0; k < kLeanCount; ++k) {
    const float side = static_cast<float>(k - kUpright);  // +1: towards +X, the drummer's left
    ps.lean_vl5[k] = data.vl5 + glm::vec3(0.0f, side * data.lean_twist, -side * data.lean_bend);
  }
  // Upright first: its failures are the kit's errors; a leaning torso that cannot reach a drum
  // just does not lean for it.
  for (int k : {kUpright, 0, 2}) {
    const bool upright = k == kUpright;
    if (!upright && data.lean_twist == 0.0f && data.lean_bend == 0.0f) {
      ps.lean[k] = ps.lean[kUpright];
      continue;
    }
    base[idx(Node::vl5)] = ps.lean_vl5[k];
    sk.forward(base, world);
    PoseSet::ArmSet& set = ps.lean[k];
    for (int li = 0; li < 2; ++li) {
      const Limb limb = static_cast<Limb>(li);
      const Node shoulder = li == 0 ? Node::l_shoulder : Node::r_shoulder;
      const Node stick = li == 0 ? Node::l_stick : Node::r_stick;
      const Node tip = li == 0 ? Node::l_stick_tip : Node::r_stick_tip;
      const glm::vec3 s = glm::vec3(world[idx(shoulder)][3]);
      for (int ei = 0; ei < kDrumEventCount; ++ei) {
        const EventSpec& ev = kit.events[ei];
        if (!ev.playable || !ev.limbs[li]) continue;
        const StrokeShape& shape = data.shapes[ei][li];
        const glm::vec3 piece_x = glm::vec3(kit.piece(ev.piece).frame * glm::vec4(1, 0, 0, 0));
        const glm::vec3 H = ev.hit_world + (li == 0 ? 1.0f : -1.0f) * kit.hit_spread_m * piece_x, n = ev.normal_world;
        glm::vec3 h = H - s;
        h = glm::normalize(h - glm::dot(h, n) * n);
        glm::vec3 side = glm::normalize(glm::cross(n, h));
        if ((li == 1) != (side.x > 0.0f)) side = -side;  // towards the body's midline
        const float in = rad(shape.inward_deg), p = rad(shape.pitch_deg);
        const glm::vec3 dir = glm::normalize(std::cos(in) * h + std::sin(in) * side);
        const glm::vec3 d = glm::normalize(std::cos(p) * dir - std::sin(p) * n);
        const glm::vec3 grip_goal = H - d * sk.dims.stick_front;
        // The elbow hangs below the shoulder, a little out and forward, rising as the hand does.
        const float out = li == 0 ? 0.3f : -0.3f;
        const glm::vec3 to_grip = glm::normalize(grip_goal - s);
        const glm::vec3 elbow_goal = s + sk.dims.upper_arm * glm::normalize(glm::normalize(glm::vec3(out, -1.0f, 0.2f)) + 0.6f * to_grip);
        const Node elbow = li == 0 ? Node::l_elbow : Node::r_elbow;
        std::vector<IkTarget> tg{{tip, {}, H, 1.0f}, {stick, {}, grip_goal, 0.5f}, {elbow, {}, elbow_goal, 0.3f}};
        // Leaning, start from the upright solution: the same branch, so leans blend smoothly.
        IkResult r = solve_ik(sk, base, limb, upright ? neutral[li] : ps.down[li][ei], tg, neutral[li], 0.05f, 300);
        tg[1].weight = 0.05f;
        tg[2].weight = 0.03f;
        r = solve_ik(sk, base, limb, r.pose, tg, r.pose, 0.002f, 200);
        if (r.error_m > 0.002f && !upright) continue;
        if (r.error_m > 0.002f)
          throw DataError(kit.source + ": " + what(limb, ev.playable ? static_cast<DrumEvent>(ei) : DrumEvent::Snare) +
                          ": the strike point is out of reach (misses by " + std::to_string(r.error_m * 100.0f) + " cm)");
        ps.max_tip_error_m = std::max(ps.max_tip_error_m, r.error_m);
        LimbPose down = r.pose;
        down.lift = 0.0f;
        // UP: the tip lifted off the surface and pulled back a little, the hand raised.
        std::vector<IkTarget> up{{tip, {}, H + n * shape.lift_m - dir * 0.04f, 1.0f},
                                 {stick, {}, grip_goal + glm::vec3(0, shape.grip_lift_m, 0), 1.0f}};
        IkResult u = solve_ik(sk, base, limb, down, up, down, 0.05f, 200);
        u.pose.lift = 1.0f;
        up[0].world -= side * shape.roll_spread_m;  // `side` points to the midline, the other hand
        IkResult ur = solve_ik(sk, base, limb, u.pose, up, u.pose, 0.05f, 200);
        ur.pose.lift = 1.0f;
        // The same rotations, each angle within half a turn of neutral: moves between drums then
        // take the short way round (a shoulder twisted -201 degrees would swing through the body).
        set.down[li][ei] = wrap_near(down, neutral[li]);
        set.up[li][ei] = wrap_near(u.pose, neutral[li]);
        set.up_roll[li][ei] = wrap_near(ur.pose, neutral[li]);
        set.valid[li][ei] = true;
        if (upright) {
          ps.down[li][ei] = set.down[li][ei];
          ps.up[li][ei] = set.up[li][ei];
          ps.up_roll[li][ei] = set.up_roll[li][ei];
          ps.valid[li][ei] = true;
        }
      }
    }
  }
  base[idx(Node::vl5)] = data.vl5;
  sk.forward(base, world);

  for (DrumEvent e : {DrumEvent::Bass, DrumEvent::HiHatPedal}) {
    const EventSpec& ev = kit.event(e);
    const int li = ev.limbs[2] ? 2 : 3;
    const Limb limb = static_cast<Limb>(li);
    const Node ankle = li == 2 ? Node::l_ankle : Node::r_ankle;
    const Pedal& pd = e == DrumEvent::Bass ? kit.kick_pedal : kit.hihat_pedal;
    const float foot = sk.dims.heel_back + sk.dims.toe_front;
    auto toe_at = [&](float deg) {
      return pd.hinge + foot * glm::vec3(0.0f, std::sin(rad(deg)), std::cos(rad(deg)));
    };
    std::vector<IkTarget> tg{{ankle, sk.toe_local(), toe_at(pd.down_deg), 1.0f}, {ankle, sk.heel_local(), pd.hinge, 1.0f}};
    IkResult r = solve_ik(sk, base, limb, neutral[li], tg, neutral[li], 0.05f, 300);
    r = solve_ik(sk, base, limb, r.pose, tg, r.pose, 0.002f, 200);
    if (r.error_m > 0.005f)
      throw DataError(kit.source + ": " + what(limb, e) + ": the pedal is out of reach (misses by " +
                      std::to_string(r.error_m * 100.0f) + " cm)");
    tg[0].world = toe_at(pd.up_deg);
    IkResult u = solve_ik(sk, base, limb, r.pose, tg, r.pose, 0.05f, 200);
    r.pose.lift = 0.0f;
    u.pose.lift = 1.0f;
    ps.down[li][static_cast<size_t>(e)] = r.pose;
    ps.up[li][static_cast<size_t>(e)] = u.pose;
    ps.valid[li][static_cast<size_t>(e)] = true;
    // At rest the kick foot is up (beater back) and the hi-hat foot down (closed).
    ps.rest[li] = e == DrumEvent::Bass ? u.pose : r.pose;
  }
  for (int li = 0; li < 2; ++li) {
    const DrumEvent home = kit.home[li];
    if (!ps.valid[li][static_cast<size_t>(home)])
      throw DataError(kit.source + ": " + what(static_cast<Limb>(li), home) + ": home event not playable");
    ps.rest[li] = ps.up[li][static_cast<size_t>(home)];
  }
  return ps;
}

}  // namespace vdrum::anim
