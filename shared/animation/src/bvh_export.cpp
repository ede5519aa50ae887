#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "vdrum/animation/export.hpp"

namespace vdrum::anim {

std::string bvh_text(const Animation& anim, double fps) {
  const Skeleton& sk = anim.poses().skeleton;
  constexpr float kCm = 100.0f;
  std::string out = "HIERARCHY\n";
  char buf[256];
  std::vector<int> order;  // joints in the order their channels appear
  std::function<void(int, int)> emit = [&](int j, int depth) {
    const std::string pad(static_cast<size_t>(depth) * 2, ' ');
    const glm::vec3 o = j == 0 ? glm::vec3(0.0f) : sk.offset[j] * kCm;  // the root moves by its channels
    out += pad + (j == 0 ? "ROOT " : "JOINT ") + std::string(node_name(static_cast<Node>(j))) + "\n" + pad + "{\n";
    std::snprintf(buf, sizeof buf, "%s  OFFSET %.4f %.4f %.4f\n", pad.c_str(), o.x, o.y, o.z);
    out += buf;
    out += pad + (j == 0 ? "  CHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation\n"
                         : "  CHANNELS 3 Xrotation Zrotation Yrotation\n");
    order.push_back(j);
    bool child = false;
    for (int c = 1; c < kJointCount; ++c)
      if (idx(node_parent(static_cast<Node>(c))) == j) {
        emit(c, depth + 1);
        child = true;
      }
    if (!child) {
      // End sites: the stick tip for the wrists, the ball of the foot for the ankles, the head top.
      glm::vec3 e(0.0f, 0.2f, 0.0f);
      const Node n = static_cast<Node>(j);
      if (n == Node::l_wrist || n == Node::r_wrist)
        e = sk.offset[idx(Node::l_stick)] + sk.offset[idx(Node::l_stick_tip)];
      else if (n == Node::l_ankle || n == Node::r_ankle)
        e = sk.toe_local();
      e *= kCm;
      std::snprintf(buf, sizeof buf, "%s  End Site\n%s  {\n%s    OFFSET %.4f %.4f %.4f\n%s  }\n", pad.c_str(),
                    pad.c_str(), pad.c_str(), e.x, e.y, e.z, pad.c_str());
      out += buf;
    }
    out += pad + "}\n";
  };
  emit(0, 0);
  const double dt = 1.0 / fps;
  const int frames = static_cast<int>(std::floor(anim.duration_s() * fps)) + 1;
  std::snprintf(buf, sizeof buf, "MOTION\nFrames: %d\nFrame Time: %.7f\n", frames, dt);
  out += buf;
  Frame f;
  constexpr float kDeg = 57.29577951f;
  for (int i = 0; i < frames; ++i) {
    anim.sample(i * dt, f);
    const glm::vec3 r = sk.root_position * kCm;
    std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f", r.x, r.y, r.z);
    out += buf;
    for (int j : order) {
      const glm::vec3 a = f.angles[j] * kDeg;
      std::snprintf(buf, sizeof buf, " %.4f %.4f %.4f", a.x, a.z, a.y);
      out += buf;
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const Animation& anim, const std::string& path, double fps) {
  write_file_atomically(path, bvh_text(anim, fps));
}

}  // namespace vdrum::anim
