// Exported files read back: the glTF through tinygltf, its animation evaluated independently of
// our sampler at note times; the BVH parsed for its structure.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <tiny_gltf.h>

#include "anim_test_util.hpp"
#include "vdrum/animation/export.hpp"

using namespace vdrum;
using namespace vdrum::anim;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vdrum_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

const float* floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  return reinterpret_cast<const float*>(m.buffers[static_cast<size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset);
}

// A glTF scene graph evaluated at time t, from the file alone (LINEAR channels).
struct GltfEval {
  const tinygltf::Model& m;
  std::vector<int> parent;
  std::map<std::string, int> by_name;

  explicit GltfEval(const tinygltf::Model& model) : m(model), parent(model.nodes.size(), -1) {
    for (size_t i = 0; i < m.nodes.size(); ++i) {
      by_name[m.nodes[i].name] = static_cast<int>(i);
      for (int c : m.nodes[i].children) parent[static_cast<size_t>(c)] = static_cast<int>(i);
    }
  }

  glm::mat4 local(int n, float t) const {
    const tinygltf::Node& node = m.nodes[static_cast<size_t>(n)];
    glm::vec3 tr(0.0f);
    glm::quat r(1, 0, 0, 0);
    if (node.translation.size() == 3) tr = {node.translation[0], node.translation[1], node.translation[2]};
    if (node.rotation.size() == 4)
      r = glm::quat(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                    static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    for (const auto& anim : m.animations)
      for (const auto& ch : anim.channels) {
        if (ch.target_node != n) continue;
        const auto& s = anim.samplers[static_cast<size_t>(ch.sampler)];
        const size_t count = m.accessors[static_cast<size_t>(s.input)].count;
        const float* in = floats(m, s.input);
        const float* out = floats(m, s.output);
        size_t k = static_cast<size_t>(std::upper_bound(in, in + count, t) - in);
        k = std::clamp<size_t>(k, 1, count - 1);
        const float u = std::clamp((t - in[k - 1]) / (in[k] - in[k - 1]), 0.0f, 1.0f);
        if (ch.target_path == "rotation") {
          const float* a = out + 4 * (k - 1);
          const float* b = out + 4 * k;
          r = glm::slerp(glm::quat(a[3], a[0], a[1], a[2]), glm::quat(b[3], b[0], b[1], b[2]), u);
        } else if (ch.target_path == "translation") {
          const float* a = out + 3 * (k - 1);
          const float* b = out + 3 * k;
          tr = glm::mix(glm::vec3(a[0], a[1], a[2]), glm::vec3(b[0], b[1], b[2]), u);
        }
      }
    return glm::translate(glm::mat4(1.0f), tr) * glm::mat4_cast(r);
  }

  glm::vec3 world_point(const std::string& name, float t) const {
    auto it = by_name.find(name);
    REQUIRE(it != by_name.end());
    glm::mat4 w(1.0f);
    for (int n = it->second; n >= 0; n = parent[static_cast<size_t>(n)]) w = local(n, t) * w;
    return glm::vec3(w[3]);
  }
};

}  // namespace

TEST_CASE("glTF export: named nodes, meters, and stick tips on the strike points at note times") {
  const Animation a = Animation::plan(test::drummer(), test::groove(8, 110));
  for (bool binary : {true, false}) {
    const std::string path = temp_path(binary ? "song.glb" : "song.gltf");
    write_gltf(a, path, binary);
    tinygltf::Model m;
    tinygltf::TinyGLTF io;
    std::string err, warn;
    const bool ok = binary ? io.LoadBinaryFromFile(&m, &err, &warn, path) : io.LoadASCIIFromFile(&m, &err, &warn, path);
    std::filesystem::remove(path);
    INFO(err);
    REQUIRE(ok);
    GltfEval g(m);
    for (int i = 0; i < kNodeCount; ++i) CHECK(g.by_name.count(std::string(node_name(static_cast<Node>(i)))));
    for (int p = 0; p < kKitPieceCount; ++p) {
      const std::string piece(kit_piece_name(static_cast<KitPiece>(p)));
      REQUIRE(g.by_name.count(piece));
      REQUIRE(g.by_name.count(piece + "_hit"));
      CHECK(g.parent[static_cast<size_t>(g.by_name[piece + "_hit"])] == g.by_name[piece]);
    }
    CHECK(g.by_name.count("kick_beater_tip"));
    // Meters: the shoulders are a human shoulder width apart.
    const float shoulders = glm::length(g.world_point("l_shoulder", 0.0f) - g.world_point("r_shoulder", 0.0f));
    CHECK(shoulders == Approx(0.36f).margin(0.02f));
    int checked = 0, kicks = 0;
    for (const PlannedHit& h : a.hits()) {
      const float t = static_cast<float>(h.time_s);
      if (h.event == DrumEvent::Bass && kicks < 10) {
        CHECK(glm::length(g.world_point("kick_beater_tip", t) - g.world_point("kick_hit", t)) < 0.01f);
        ++kicks;
      }
      if (h.limb == kNoLimb || !is_arm(static_cast<Limb>(h.limb)) || checked >= 40) continue;
      const std::string piece(kit_piece_name(a.kit().event(h.event).piece));
      const std::string hit = h.event == DrumEvent::HiHatOpen ? "hihat_hit" : piece + "_hit";
      const std::string tip = h.limb == static_cast<int8_t>(Limb::LeftArm) ? "l_stick_tip" : "r_stick_tip";
      INFO(drum_event_name(h.event) << " at " << h.time_s);
      CHECK(glm::length(g.world_point(tip, t) - g.world_point(hit, t)) < 0.01f);
      ++checked;
    }
    CHECK(checked == 40);
    CHECK(kicks == 10);
  }
}

TEST_CASE("glTF export of an unwritable path fails cleanly") {
  const Animation a = Animation::plan(test::drummer(), test::groove(1, 110));
  CHECK_THROWS_AS(write_gltf(a, "/nonexistent-dir/x.glb", true), std::runtime_error);
}

TEST_CASE("BVH export: the H-Anim hierarchy and one line of channels per frame") {
  const Animation a = Animation::plan(test::drummer(), test::groove(2, 110));
  const std::string text = bvh_text(a, 30.0);
  std::istringstream in(text);
  std::string word;
  int joints = 0, channels = 0, frames = -1;
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    ls >> word;
    if (word == "ROOT" || word == "JOINT") {
      ++joints;
      ls >> word;
      names.push_back(word);
    } else if (word == "CHANNELS") {
      int c = 0;
      ls >> c;
      channels += c;
    } else if (word == "Frames:") {
      ls >> frames;
    } else if (word == "Frame") {
      break;
    }
  }
  CHECK(joints == kJointCount);
  CHECK(channels == 6 + 3 * (kJointCount - 1));
  for (const char* n : {"humanoid_root", "sacroiliac", "l_hip", "l_knee", "l_ankle", "vl5", "skullbase", "l_shoulder",
                        "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist", "r_hip", "r_knee", "r_ankle"})
    CHECK(std::find(names.begin(), names.end(), n) != names.end());
  CHECK(frames == static_cast<int>(std::floor(a.duration_s() * 30.0)) + 1);
  int rows = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double v;
    int count = 0;
    while (ls >> v) ++count;
    CHECK(count == channels);
    ++rows;
  }
  CHECK(rows == frames);
}
