#pragma once
// Writing a planned performance: glTF 2.0 (binary .glb or text .gltf with an embedded buffer)
// and BVH (the skeleton's motion).
#include <string>

#include "vdrum/animation/animation.hpp"

namespace vdrum::anim {

struct ExportOptions {
  double fps = 60.0;  // samples per second; every key frame (every contact) is also sampled exactly
  bool meshes = true;
};

// Node names: the H-Anim joints, l_stick, r_stick, l_stick_tip, r_stick_tip; the kit pieces
// kick, snare, hihat, tom_high, tom_mid, tom_floor, crash, ride, each with a child <piece>_hit
// (and <piece>_hit_<event> for events struck elsewhere on the piece, such as ride_hit_ride_bell);
// kick_pedal, hihat_pedal, kick_beater with child kick_beater_tip. The `hihat` node is the top
// cymbal and moves with the pedal. Meters, +Y up, the drummer faces +Z. Writes atomically;
// throws std::runtime_error.
void write_gltf(const Animation& anim, const std::string& path, bool binary, const ExportOptions& opt = {});

// BVH in centimetres, channels Xrotation Zrotation Yrotation (the skeleton's own Euler order).
std::string bvh_text(const Animation& anim, double fps = 60.0);
void write_bvh(const Animation& anim, const std::string& path, double fps = 60.0);

// Writes `data` to `path` through a temporary file renamed into place.
void write_file_atomically(const std::string& path, const std::string& data);

}  // namespace vdrum::anim
