#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <tiny_gltf.h>

#include "vdrum/animation/export.hpp"
#include "vdrum/animation/mesh.hpp"

namespace vdrum::anim {
namespace {

struct Builder {
  tinygltf::Model m;
  std::vector<unsigned char>& buf;

  Builder() : buf((m.buffers.emplace_back(), m.buffers.back().data)) {}

  int view(const void* data, size_t bytes, int target) {
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    if (target) v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    m.bufferViews.push_back(v);
    return static_cast<int>(m.bufferViews.size() - 1);
  }

  int accessor(int view_index, int component, int type, size_t count, std::vector<double> mn = {},
               std::vector<double> mx = {}) {
    tinygltf::Accessor a;
    a.bufferView = view_index;
    a.componentType = component;
    a.type = type;
    a.count = count;
    a.minValues = std::move(mn);
    a.maxValues = std::move(mx);
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size() - 1);
  }

  int node(const std::string& name, int parent, glm::vec3 t = glm::vec3(0.0f), glm::quat r = glm::quat(1, 0, 0, 0)) {
    tinygltf::Node n;
    n.name = name;
    if (t != glm::vec3(0.0f)) n.translation = {t.x, t.y, t.z};
    if (r != glm::quat(1, 0, 0, 0)) n.rotation = {r.x, r.y, r.z, r.w};
    m.nodes.push_back(n);
    const int i = static_cast<int>(m.nodes.size() - 1);
    if (parent >= 0) m.nodes[static_cast<size_t>(parent)].children.push_back(i);
    return i;
  }

  int mesh(const std::string& name, const Mesh& me) {
    if (me.positions.empty()) return -1;
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (const auto& p : me.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const int pv = view(me.positions.data(), me.positions.size() * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
    const int nv = view(me.normals.data(), me.normals.size() * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
    const int iv = view(me.indices.data(), me.indices.size() * sizeof(uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = accessor(pv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, me.positions.size(),
                                           {lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z});
    prim.attributes["NORMAL"] = accessor(nv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, me.normals.size());
    prim.indices = accessor(iv, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, me.indices.size());
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Material mat;
    mat.name = name;
    mat.pbrMetallicRoughness.baseColorFactor = {me.color.r, me.color.g, me.color.b, me.color.a};
    mat.pbrMetallicRoughness.metallicFactor = me.metallic;
    mat.pbrMetallicRoughness.roughnessFactor = me.roughness;
    m.materials.push_back(mat);
    prim.material = static_cast<int>(m.materials.size() - 1);
    tinygltf::Mesh gm;
    gm.name = name;
    gm.primitives.push_back(prim);
    m.meshes.push_back(gm);
    return static_cast<int>(m.meshes.size() - 1);
  }
};

glm::quat quat_of(const glm::mat4& m) { return glm::normalize(glm::quat_cast(glm::mat3(m))); }

// Decompose a rigid world-from-parent transform into translation and rotation.
void trs(const glm::mat4& local, glm::vec3& t, glm::quat& r) {
  t = glm::vec3(local[3]);
  r = quat_of(local);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
  }
}

void write_gltf(const Animation& anim, const std::string& path, bool binary, const ExportOptions& opt) {
  const Kit& kit = anim.kit();
  const Skeleton& sk = anim.poses().skeleton;
  Builder b;
  b.m.asset.version = "2.0";
  b.m.asset.generator = "vdrum-visualizer";

  // Time samples: a uniform grid plus every key frame, strictly increasing as floats.
  std::vector<double> times = anim.key_times();
  const double dur = std::max(anim.duration_s(), 1.0 / opt.fps);
  for (double t = 0.0; t <= dur + 1e-9; t += 1.0 / opt.fps) times.push_back(t);
  std::sort(times.begin(), times.end());
  std::vector<float> tf;
  tf.reserve(times.size());
  std::vector<double> used;
  for (double t : times) {
    if (t < 0.0) continue;
    const float f = static_cast<float>(t);
    if (!tf.empty() && !(f > tf.back())) continue;
    tf.push_back(f);
    used.push_back(t);
  }
  const size_t n = tf.size();

  // Nodes.
  tinygltf::Scene scene;
  scene.name = "vdrum";
  std::array<int, kNodeCount> skel{};
  Frame f0;
  anim.sample(used.front(), f0);
  for (int i = 0; i < kNodeCount; ++i) {
    const Node nd = static_cast<Node>(i);
    const int parent = i == 0 ? -1 : skel[idx(node_parent(nd))];
    const glm::quat r = i < kJointCount ? quat_of(joint_rotation(f0.angles[i])) : glm::quat(1, 0, 0, 0);
    skel[i] = b.node(std::string(node_name(nd)), parent, sk.offset[i], r);
    if (opt.meshes) {
      const int me = b.mesh(std::string(node_name(nd)), avatar_mesh(sk, nd));
      if (me >= 0) b.m.nodes[static_cast<size_t>(skel[i])].mesh = me;
    }
  }
  scene.nodes.push_back(skel[0]);
  const int kit_root = b.node("kit", -1);
  scene.nodes.push_back(kit_root);
  std::map<std::string, Mesh> meshes;
  for (auto& km : kit_meshes(kit)) meshes[km.name] = km.mesh;
  auto attach = [&](int node, const std::string& name) {
    if (opt.meshes && meshes.count(name)) b.m.nodes[static_cast<size_t>(node)].mesh = b.mesh(name, meshes[name]);
  };
  std::array<int, kKitPieceCount> piece_node{}, body_node{};
  for (int p = 0; p < kKitPieceCount; ++p) {
    const std::string name(kit_piece_name(static_cast<KitPiece>(p)));
    glm::vec3 t;
    glm::quat r;
    trs(kit.pieces[p].frame, t, r);
    piece_node[p] = b.node(name, kit_root, t, r);
    b.node(name + "_hit", piece_node[p], kit.pieces[p].hit_local);
    for (int e = 0; e < kDrumEventCount; ++e) {
      const EventSpec& ev = kit.events[e];
      if (ev.playable && static_cast<int>(ev.piece) == p && ev.hit_local != kit.pieces[p].hit_local) {
        std::string en(drum_event_name(static_cast<DrumEvent>(e)));
        std::transform(en.begin(), en.end(), en.begin(), [](unsigned char c) { return std::tolower(c); });
        // The open hi-hat is struck where the top cymbal is when open: the hihat node moves.
        glm::vec3 local = ev.hit_local;
        if (static_cast<DrumEvent>(e) == DrumEvent::HiHatOpen) local.y -= kit.hihat_open_gap_m;
        if (local != kit.pieces[p].hit_local) b.node(name + "_hit_" + en, piece_node[p], local);
      }
    }
    body_node[p] = b.node(name + "_body", piece_node[p]);
    attach(body_node[p], name + "_body");
  }
  {
    glm::vec3 t;
    glm::quat r;
    trs(kit.piece(KitPiece::HiHat).frame, t, r);
    attach(b.node("hihat_stand", kit_root, t, r), "hihat_stand");
    attach(b.node("throne", kit_root, kit.seat - glm::vec3(0, 0.07f, 0)), "throne");
  }
  const int kick_pedal = b.node("kick_pedal", kit_root, kit.kick_pedal.hinge);
  attach(kick_pedal, "kick_pedal");
  const int hihat_pedal = b.node("hihat_pedal", kit_root, kit.hihat_pedal.hinge);
  attach(hihat_pedal, "hihat_pedal");
  const int beater = b.node("kick_beater", kit_root, kit.beater_pivot);
  attach(beater, "kick_beater");
  b.node("kick_beater_tip", beater, {0, kit.beater_length(), 0});
  b.m.scenes.push_back(scene);
  b.m.defaultScene = 0;

  // Sample everything.
  enum Path { Rot, Trans };
  struct Channel {
    int node;
    Path path;
    std::vector<float> data;
  };
  std::vector<Channel> ch;
  for (int i = 0; i < kJointCount; ++i) ch.push_back({skel[i], Rot, {}});
  const int first_kit = static_cast<int>(ch.size());
  for (int p = 0; p < kKitPieceCount; ++p) {
    const KitPiece piece = static_cast<KitPiece>(p);
    if (piece == KitPiece::HiHat) ch.push_back({piece_node[p], Trans, {}});
    else if (piece == KitPiece::Crash || piece == KitPiece::Ride) ch.push_back({body_node[p], Rot, {}});
    else ch.push_back({body_node[p], Trans, {}});
  }
  ch.push_back({kick_pedal, Rot, {}});
  ch.push_back({hihat_pedal, Rot, {}});
  ch.push_back({beater, Rot, {}});
  for (auto& c : ch) c.data.reserve(n * 4);
  Frame f;
  std::vector<glm::quat> prev(ch.size(), glm::quat(1, 0, 0, 0));
  auto put_rot = [&](size_t c, glm::quat q) {
    if (glm::dot(q, prev[c]) < 0.0f) q = -q;  // keep the hemisphere for interpolation
    prev[c] = q;
    ch[c].data.insert(ch[c].data.end(), {q.x, q.y, q.z, q.w});
  };
  auto put_t = [&](size_t c, glm::vec3 t) { ch[c].data.insert(ch[c].data.end(), {t.x, t.y, t.z}); };
  for (double t : used) {
    anim.sample(t, f);
    for (int i = 0; i < kJointCount; ++i) put_rot(static_cast<size_t>(i), quat_of(joint_rotation(f.angles[i])));
    for (int p = 0; p < kKitPieceCount; ++p) {
      const size_t c = static_cast<size_t>(first_kit + p);
      const KitPiece piece = static_cast<KitPiece>(p);
      const glm::mat4 local = glm::inverse(kit.pieces[p].frame) * f.pieces[p].body;
      if (piece == KitPiece::HiHat) put_t(c, glm::vec3(f.pieces[p].body[3]));
      else if (ch[c].path == Rot) put_rot(c, quat_of(local));
      else put_t(c, glm::vec3(local[3]));
    }
    const size_t k = static_cast<size_t>(first_kit + kKitPieceCount);
    put_rot(k, quat_of(f.kick_pedal));
    put_rot(k + 1, quat_of(f.hihat_pedal));
    put_rot(k + 2, quat_of(f.kick_beater));
  }

  tinygltf::Animation a;
  a.name = "performance";
  const int tv = b.view(tf.data(), tf.size() * sizeof(float), 0);
  const int input = b.accessor(tv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, n, {tf.front()}, {tf.back()});
  for (const Channel& c : ch) {
    const int dv = b.view(c.data.data(), c.data.size() * sizeof(float), 0);
    const int out = b.accessor(dv, TINYGLTF_COMPONENT_TYPE_FLOAT, c.path == Rot ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, n);
    tinygltf::AnimationSampler s;
    s.input = input;
    s.output = out;
    s.interpolation = "LINEAR";
    a.samplers.push_back(s);
    tinygltf::AnimationChannel chn;
    chn.sampler = static_cast<int>(a.samplers.size() - 1);
    chn.target_node = c.node;
    chn.target_path = c.path == Rot ? "rotation" : "translation";
    a.channels.push_back(chn);
  }
  b.m.animations.push_back(a);
  b.m.buffers[0].uri.clear();

  tinygltf::TinyGLTF io;
  std::ostringstream os;
  if (!io.WriteGltfSceneToStream(&b.m, os, !binary, binary)) throw std::runtime_error(path + ": glTF serialisation failed");
  write_file_atomically(path, os.str());
}

}  // namespace vdrum::anim
