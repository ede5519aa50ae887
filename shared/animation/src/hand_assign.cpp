#include "vdrum/animation/hand_assign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vdrum/animation/collision.hpp"

namespace vdrum::anim {
namespace {

constexpr int E = kDrumEventCount;
constexpr int kLast = 3;  // last played: 0 left, 1 right, 2 both
constexpr int kStates = E * E * kLast;
constexpr float kInf = std::numeric_limits<float>::infinity();

int state_of(int l, int r, int last) { return (l * E + r) * kLast + last; }

struct Option {
  int8_t ev[2];  // event index per arm, -1 if the arm does not play
  int8_t n;      // index of the group's events played by the left/right arm (for back-tracking)
};

struct Group {
  double t;
  int first, count;  // into the hand-event index list
};

LimbPose mix(const LimbPose& a, const LimbPose& b, float u) {
  LimbPose p;
  for (int i = 0; i < kLimbDof; ++i) p.q[i] = a.q[i] + (b.q[i] - a.q[i]) * u;
  return p;
}

}  // namespace

HandPositionTable hand_position_table(const Kit& kit, const PoseSet& ps, const AssignWeights& w) {
  HandPositionTable t;
  std::array<glm::mat4, kNodeCount> world;
  for (int l = 0; l < E; ++l)
    for (int r = 0; r < E; ++r) {
      t.distance_m[l][r] = glm::length(kit.events[l].hit_world - kit.events[r].hit_world);
      if (!ps.valid[0][l] || !ps.valid[1][r]) {
        t.cost[l][r] = kInf;
        continue;
      }
      float c = 0.0f;
      // Both hands anywhere between UP and DOWN over their drums must keep clear.
      float gap = 1.0f;
      for (float ul : {0.0f, 0.5f, 1.0f})
        for (float ur : {0.0f, 0.5f, 1.0f}) {
          if (l == r && ul == 0.0f && ur == 0.0f) continue;  // one event never has both hands down at once
          JointAngles a = ps.base;
          // Both hands on one drum take turns: their strokes rise along the roll UP poses.
          set_limb(a, Limb::LeftArm, mix(ps.down[0][l], l == r ? ps.up_roll[0][l] : ps.up[0][l], ul));
          set_limb(a, Limb::RightArm, mix(ps.down[1][r], l == r ? ps.up_roll[1][r] : ps.up[1][r], ur));
          ps.skeleton.forward(a, world);
          const Clearance cl = clearance(world, ps.skeleton.dims);
          gap = std::min({gap, cl.arm_arm_m, cl.stick_stick_m});
        }
      if (gap < 0.01f) c += w.collision;
      // Crossed: the left hand to the right of the right hand (the drummer's left is +X).
      const float dx = kit.events[l].hit_world.x - kit.events[r].hit_world.x;
      if (dx < -0.05f && !kit.crossing_allowed(static_cast<DrumEvent>(l), static_cast<DrumEvent>(r))) c += w.crossing;
      t.cost[l][r] = c;
    }
  // Moves of one arm (through the after_before script) past the other arm hovering over its drum.
  const auto& sc = ps.data.arm_scripts[static_cast<size_t>(Segment::AfterBefore)];
  for (int arm = 0; arm < 2; ++arm) {
    const int other = 1 - arm;
    for (int a = 0; a < E; ++a)
      for (int b = 0; b < E; ++b) {
        if (!ps.valid[arm][a] || !ps.valid[arm][b] || a == b) continue;
        for (int c = 0; c < E; ++c) {
          if (!ps.valid[other][c]) continue;
          float gap = 1.0f;
          for (float u : {0.2f, 0.4f, 0.6f, 0.8f})
            for (float uo : {0.5f, 1.0f}) {
              LimbPose p;
              // Joining or leaving the drum the other hand plays: both are in a roll there.
              const LimbPose& pa = a == c ? ps.up_roll[arm][a] : ps.up[arm][a];
              const LimbPose& pb = b == c ? ps.up_roll[arm][b] : ps.up[arm][b];
              const LimbPose& po = a == c || b == c ? ps.up_roll[other][c] : ps.up[other][c];
              constexpr int dof_joint[kLimbDof] = {0, 0, 0, 1, 1, 2, 2};
              for (int i = 0; i < kLimbDof; ++i) p.q[i] = pa.q[i] + (pb.q[i] - pa.q[i]) * sc[dof_joint[i]](u);
              JointAngles ang = ps.base;
              set_limb(ang, static_cast<Limb>(arm), p);
              set_limb(ang, static_cast<Limb>(other), mix(ps.down[other][c], po, uo));
              ps.skeleton.forward(ang, world);
              const Clearance cl = clearance(world, ps.skeleton.dims);
              gap = std::min({gap, cl.arm_arm_m, cl.stick_stick_m});
            }
          t.move_collides[arm][a][b][c] = gap < 0.01f;
        }
      }
  }
  return t;
}

std::vector<int8_t> assign_limbs(const Kit& kit, const PoseSet& ps, const HandPositionTable& table,
                                 const std::vector<AnimEvent>& events, PlanReport& report, const AssignWeights& w,
                                 const std::vector<std::array<float, 2>>* penalty) {
  std::vector<int8_t> limb(events.size(), kNoLimb);
  std::vector<int> hand;  // indices of hand events
  hand.reserve(events.size());
  for (size_t i = 0; i < events.size(); ++i) {
    const EventSpec& s = kit.event(events[i].event);
    if (s.limbs[2] || s.limbs[3]) limb[i] = static_cast<int8_t>(s.limbs[2] ? Limb::LeftLeg : Limb::RightLeg);
    else hand.push_back(static_cast<int>(i));
  }

  // Time stamps, keeping at most two hand events each (the documented chord rule).
  std::vector<Group> groups;
  std::vector<int> kept;
  kept.reserve(hand.size());
  for (size_t i = 0; i < hand.size();) {
    size_t j = i + 1;
    while (j < hand.size() && events[hand[j]].time_s - events[hand[i]].time_s < w.chord_window_s) ++j;
    std::vector<int> g(hand.begin() + static_cast<long>(i), hand.begin() + static_cast<long>(j));
    auto piece = [&](int k) { return kit.event(events[k].event).piece; };
    if (g.size() > 2 || (g.size() == 2 && piece(g[0]) == piece(g[1]))) {
      // The chord rule: the highest chord_priority (then velocity, then file order) is played, and
      // with it the highest-ranked event on another piece; one piece is struck by one stick.
      std::stable_sort(g.begin(), g.end(), [&](int a, int b) {
        const int pa = kit.event(events[a].event).chord_priority, pb = kit.event(events[b].event).chord_priority;
        if (pa != pb) return pa > pb;
        return events[a].velocity > events[b].velocity;
      });
      std::vector<int> play{g[0]};
      for (size_t k = 1; k < g.size() && play.size() < 2; ++k)
        if (piece(g[k]) != piece(g[0])) play.push_back(g[k]);
      std::string played = std::string(drum_event_name(events[play[0]].event));
      if (play.size() > 1) played += " and " + std::string(drum_event_name(events[play[1]].event));
      for (int k : g)
        if (std::find(play.begin(), play.end(), k) == play.end())
          report.chord_dropped.push_back({events[k].time_s, events[k].event,
                                          std::to_string(g.size()) + " hand events at once; played " + played});
      g = play;
      std::sort(g.begin(), g.end());
    }
    groups.push_back({events[hand[i]].time_s, static_cast<int>(kept.size()), static_cast<int>(g.size())});
    kept.insert(kept.end(), g.begin(), g.end());
    i = j;
  }
  if (groups.empty()) return limb;

  const int home[2] = {static_cast<int>(kit.home[0]), static_cast<int>(kit.home[1])};

  // Index into `kept` of the event an arm plays under an option (in a pair, the matching one).
  auto played_by = [&](const Group& g, const Option& op, int arm) {
    int k = g.first;
    if (g.count == 2 && static_cast<int>(events[kept[k]].event) != op.ev[arm]) ++k;
    return k;
  };

  // Options of a group: which arm plays which of its (one or two) events.
  auto options = [&](const Group& g, std::array<Option, 2>& out) {
    int n = 0;
    const int a = static_cast<int>(events[kept[g.first]].event);
    const EventSpec& sa = kit.events[a];
    if (g.count == 1) {
      if (sa.limbs[0]) out[n++] = {{static_cast<int8_t>(a), -1}, 0};
      if (sa.limbs[1]) out[n++] = {{-1, static_cast<int8_t>(a)}, 1};
    } else {
      const int b = static_cast<int>(events[kept[g.first + 1]].event);
      const EventSpec& sb = kit.events[b];
      if (sa.limbs[0] && sb.limbs[1]) out[n++] = {{static_cast<int8_t>(a), static_cast<int8_t>(b)}, 0};
      if (sb.limbs[0] && sa.limbs[1]) out[n++] = {{static_cast<int8_t>(b), static_cast<int8_t>(a)}, 1};
    }
    return n;
  };

  struct Cell {
    float cost = kInf;
    double t[2] = {-1e9, -1e9};
  };
  std::vector<Cell> cur(kStates), next(kStates);
  std::vector<int16_t> back(groups.size() * kStates, -1);
  std::vector<int8_t> choice(groups.size() * kStates, -1);
  cur[state_of(home[0], home[1], 2)].cost = 0.0f;
  double t_prev = -1e9;

  auto move_cost = [&](int arm, int from, int to, double dt, bool* impossible) {
    const float d = from == to ? 0.0f : table.distance_m[from][to];
    const double speed = d / std::max(dt, 1e-3);
    float c = w.distance_per_m * d + w.speed_per_m2s2 * static_cast<float>(speed * speed);
    if (speed > w.max_hand_speed_m_s || dt < w.min_repeat_s) {
      c += w.impossible;
      if (impossible) *impossible = true;
    }
    (void)arm;
    return c;
  };

  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    std::array<Option, 2> opts;
    const int n_opts = options(g, opts);
    const double gap = g.t - t_prev;
    const float pref_scale = static_cast<float>(std::min(1.0, gap / w.preference_full_gap_s));
    std::array<float, 2> option_penalty{0.0f, 0.0f};
    if (penalty)
      for (int o = 0; o < n_opts; ++o)
        for (int arm = 0; arm < 2; ++arm) {
          if (opts[o].ev[arm] < 0) continue;
          option_penalty[o] += (*penalty)[static_cast<size_t>(kept[played_by(g, opts[o], arm)])][arm];
        }
    std::optional<DrumEvent> pair_left;
    if (g.count == 2) pair_left = kit.pair_left(events[kept[g.first]].event, events[kept[g.first + 1]].event);
    for (Cell& c : next) c.cost = kInf;
    for (int s = 0; s < kStates; ++s) {
      const Cell& c = cur[s];
      if (c.cost == kInf) continue;
      const int last = s % kLast;
      int pos[2] = {(s / kLast) / E, (s / kLast) % E};
      for (int arm = 0; arm < 2; ++arm)
        if (g.t - c.t[arm] > ps.data.timing.idle_home_s) pos[arm] = home[arm];
      for (int o = 0; o < n_opts; ++o) {
        const Option& op = opts[o];
        float cost = c.cost;
        int np[2] = {pos[0], pos[1]};
        for (int arm = 0; arm < 2; ++arm) {
          if (op.ev[arm] < 0) continue;
          const int e = op.ev[arm];
          np[arm] = e;
          cost += move_cost(arm, pos[arm], e, g.t - c.t[arm], nullptr);
          if (table.move_collides[arm][pos[arm]][e][pos[1 - arm]]) cost += w.collision;
          const EventSpec& spec = kit.events[e];
          if (static_cast<int>(spec.preferred) != arm && !pair_left)
            cost += w.preference * spec.preference_weight * pref_scale;
          if (g.count == 1 && last == arm && gap < w.alternation_gap_s) {
            const double u = 1.0 - gap / w.alternation_gap_s;
            cost += w.alternation * static_cast<float>(u * u);
          }
          const double own_gap = g.t - c.t[arm];
          if (own_gap < w.single_hand_min_gap_s)
            cost += w.over_rate * static_cast<float>(w.single_hand_min_gap_s / std::max(own_gap, 1e-3) - 1.0);
        }
        if (pair_left && static_cast<int>(*pair_left) != op.ev[0]) cost += w.pair;
        if (penalty) cost += option_penalty[o];
        cost += table.cost[np[0]][np[1]];
        const int nlast = g.count == 2 ? 2 : (op.ev[0] >= 0 ? 0 : 1);
        const int ns = state_of(np[0], np[1], nlast);
        if (cost < next[ns].cost) {
          next[ns].cost = cost;
          next[ns].t[0] = op.ev[0] >= 0 ? g.t : c.t[0];
          next[ns].t[1] = op.ev[1] >= 0 ? g.t : c.t[1];
          back[gi * kStates + ns] = static_cast<int16_t>(s);
          choice[gi * kStates + ns] = static_cast<int8_t>(o);
        }
      }
    }
    std::swap(cur, next);
    t_prev = g.t;
  }

  int best = 0;
  for (int s = 1; s < kStates; ++s)
    if (cur[s].cost < cur[best].cost) best = s;
  std::vector<int8_t> picked(groups.size());
  for (size_t gi = groups.size(); gi-- > 0;) {
    picked[gi] = choice[gi * kStates + best];
    best = back[gi * kStates + best];
  }

  // Apply, and report the moves no human could make.
  double last_t[2] = {-1e9, -1e9};
  int pos[2] = {home[0], home[1]};
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    std::array<Option, 2> opts;
    options(g, opts);
    const Option& op = opts[static_cast<size_t>(picked[gi])];
    for (int arm = 0; arm < 2; ++arm) {
      if (op.ev[arm] < 0) continue;
      if (g.t - last_t[arm] > ps.data.timing.idle_home_s) pos[arm] = home[arm];
      bool impossible = false;
      move_cost(arm, pos[arm], op.ev[arm], g.t - last_t[arm], &impossible);
      limb[static_cast<size_t>(kept[played_by(g, op, arm)])] = static_cast<int8_t>(arm);
      if (impossible) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s moves %.2f m in %.0f ms", arm ? "right hand" : "left hand",
                      pos[arm] == op.ev[arm] ? 0.0 : table.distance_m[pos[arm]][op.ev[arm]], (g.t - last_t[arm]) * 1000.0);
        report.too_fast.push_back({g.t, static_cast<DrumEvent>(op.ev[arm]), buf});
      }
      pos[arm] = op.ev[arm];
      last_t[arm] = g.t;
    }
  }
  return limb;
}

}  // namespace vdrum::anim
