#include "vdrum/render/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace vdrum::render {

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }
glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fov_y_deg), aspect, near_m, far_m);
}

Camera blend(const Camera& a, const Camera& b, float t) {
  Camera c = a;
  c.eye = glm::mix(a.eye, b.eye, t);
  c.target = glm::mix(a.target, b.target, t);
  c.up = glm::normalize(glm::mix(a.up, b.up, t));
  c.fov_y_deg = a.fov_y_deg + (b.fov_y_deg - a.fov_y_deg) * t;
  return c;
}

namespace {
constexpr std::array<std::string_view, kCameraPresetCount> kNames{"front", "drummer", "overhead", "side"};
}

std::string_view preset_name(CameraPreset p) { return kNames.at(static_cast<size_t>(p)); }
std::optional<CameraPreset> parse_preset(std::string_view name) {
  for (int i = 0; i < kCameraPresetCount; ++i)
    if (kNames[i] == name) return static_cast<CameraPreset>(i);
  return std::nullopt;
}

Camera preset_camera(CameraPreset p, glm::vec3 c) {
  Camera cam;
  switch (p) {
    case CameraPreset::Front:  // the audience's view, a little above the cymbals
      cam.eye = {c.x - 0.35f, 1.65f, c.z + 2.9f};
      cam.target = {c.x, 0.78f, c.z - 0.1f};
      cam.fov_y_deg = 38.0f;
      break;
    case CameraPreset::Drummer:  // over the drummer's left shoulder, onto the snare and the hi-hat
      cam.eye = {0.42f, 1.72f, -0.32f};
      cam.target = {-0.02f, 0.68f, 0.48f};
      cam.fov_y_deg = 55.0f;
      break;
    case CameraPreset::Overhead:  // straight down, the audience at the top of the picture
      cam.eye = {c.x, 3.3f, c.z - 0.25f};
      cam.target = {c.x, 0.6f, c.z - 0.05f};
      cam.up = {0.0f, 0.0f, 1.0f};
      cam.fov_y_deg = 40.0f;
      break;
    case CameraPreset::Side:  // from the drummer's left (the hi-hat side)
      cam.eye = {c.x + 2.5f, 1.35f, c.z - 0.05f};
      cam.target = {c.x - 0.05f, 0.8f, c.z - 0.05f};
      cam.fov_y_deg = 40.0f;
      break;
    default: break;
  }
  return cam;
}

Orbit Orbit::from(const Camera& c) {
  Orbit o;
  o.target = c.target;
  const glm::vec3 d = c.eye - c.target;
  o.distance_m = std::max(glm::length(d), 0.3f);
  o.yaw_rad = std::atan2(d.x, d.z);
  o.pitch_rad = std::asin(std::clamp(d.y / o.distance_m, -1.0f, 1.0f));
  o.pitch_rad = std::clamp(o.pitch_rad, -0.2f, 1.5f);
  return o;
}

Camera Orbit::camera() const {
  Camera c;
  c.target = target;
  c.eye = target + distance_m * glm::vec3(std::cos(pitch_rad) * std::sin(yaw_rad), std::sin(pitch_rad),
                                          std::cos(pitch_rad) * std::cos(yaw_rad));
  return c;
}

void Orbit::drag(float dx_px, float dy_px) {
  yaw_rad -= dx_px * 0.008f;
  pitch_rad = std::clamp(pitch_rad + dy_px * 0.008f, -0.2f, 1.5f);
}

void Orbit::zoom(float wheel_steps) { distance_m = std::clamp(distance_m * std::pow(0.9f, wheel_steps), 0.6f, 12.0f); }

}  // namespace vdrum::render
