#include "vdrum/animation/ik.hpp"

#include <cmath>

namespace vdrum::anim {
namespace {

constexpr int D = kLimbDof;

struct Evaluator {
  const Skeleton& sk;
  JointAngles a;
  Limb limb;
  const std::vector<IkTarget>& targets;
  const LimbPose& q_reg;
  float reg;
  std::array<glm::mat4, kNodeCount> world{};

  // Residuals into r; returns the sum of squares.
  double residuals(const LimbPose& p, std::vector<double>& r) {
    set_limb(a, limb, p);
    sk.forward(a, world);
    r.clear();
    double s = 0.0;
    for (const IkTarget& t : targets) {
      const glm::vec3 d = glm::vec3(world[idx(t.node)] * glm::vec4(t.local, 1.0f)) - t.world;
      for (int k = 0; k < 3; ++k) {
        r.push_back(static_cast<double>(t.weight) * d[k]);
        s += r.back() * r.back();
      }
    }
    for (int k = 0; k < D; ++k) {
      r.push_back(static_cast<double>(reg) * (p.q[k] - q_reg.q[k]));
      s += r.back() * r.back();
    }
    return s;
  }
};

// Solves the D x D system A x = b in place (Gaussian elimination with partial pivoting).
bool solve(std::array<std::array<double, D>, D> A, std::array<double, D>& b) {
  for (int c = 0; c < D; ++c) {
    int piv = c;
    for (int r = c + 1; r < D; ++r)
      if (std::abs(A[r][c]) > std::abs(A[piv][c])) piv = r;
    if (std::abs(A[piv][c]) < 1e-15) return false;
    std::swap(A[c], A[piv]);
    std::swap(b[c], b[piv]);
    for (int r = c + 1; r < D; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < D; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int c = D - 1; c >= 0; --c) {
    for (int k = c + 1; k < D; ++k) b[c] -= A[c][k] * b[k];
    b[c] /= A[c][c];
  }
  return true;
}

}  // namespace

glm::vec3 node_point(const Skeleton& sk, const JointAngles& a, Node n, glm::vec3 local) {
  std::array<glm::mat4, kNodeCount> w;
  sk.forward(a, w);
  return glm::vec3(w[idx(n)] * glm::vec4(local, 1.0f));
}

IkResult solve_ik(const Skeleton& sk, const JointAngles& base, Limb limb, const LimbPose& init,
                  const std::vector<IkTarget>& targets, const LimbPose& q_reg, float reg_weight, int iterations) {
  Evaluator ev{sk, base, limb, targets, q_reg, reg_weight};
  LimbPose p = init;
  std::vector<double> r, rp, rm;
  double cost = ev.residuals(p, r);
  const size_t m = r.size();
  std::vector<std::array<double, D>> J(m);
  double lambda = 1e-2;
  constexpr float h = 1e-3f;
  for (int it = 0; it < iterations && cost > 1e-14; ++it) {
    for (int k = 0; k < D; ++k) {
      LimbPose a = p, b = p;
      a.q[k] += h;
      b.q[k] -= h;
      ev.residuals(a, rp);
      ev.residuals(b, rm);
      for (size_t i = 0; i < m; ++i) J[i][k] = (rp[i] - rm[i]) / (2.0 * h);
    }
    std::array<std::array<double, D>, D> JtJ{};
    std::array<double, D> g{};
    for (size_t i = 0; i < m; ++i)
      for (int a = 0; a < D; ++a) {
        g[a] -= J[i][a] * r[i];
        for (int b = 0; b < D; ++b) JtJ[a][b] += J[i][a] * J[i][b];
      }
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      auto A = JtJ;
      auto step = g;
      for (int a = 0; a < D; ++a) A[a][a] += lambda * (JtJ[a][a] + 1e-6);
      if (!solve(A, step)) break;
      LimbPose cand = p;
      for (int a = 0; a < D; ++a) cand.q[a] += static_cast<float>(step[a]);
      const double c = ev.residuals(cand, rp);
      if (c < cost) {
        p = cand;
        cost = c;
        r = rp;
        lambda = std::max(1e-7, lambda * 0.3);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  IkResult res;
  res.pose = p;
  JointAngles a = base;
  set_limb(a, limb, p);
  res.error_m = targets.empty() ? 0.0f
                                : glm::length(node_point(sk, a, targets[0].node, targets[0].local) - targets[0].world);
  return res;
}

}  // namespace vdrum::anim
