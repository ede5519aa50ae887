#pragma once
// Cameras: a look-at camera, the four presets framing the kit, and a mouse orbit.
#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

namespace vdrum::render {

struct Camera {
  glm::vec3 eye{0.0f, 1.4f, 3.0f};
  glm::vec3 target{0.0f, 0.8f, 0.3f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_deg = 40.0f;
  float near_m = 0.05f, far_m = 60.0f;

  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
  glm::mat4 view_projection(float aspect) const { return projection(aspect) * view(); }
};

// Mixes two cameras (t = 0: a, 1: b), for moves within a shot.
Camera blend(const Camera& a, const Camera& b, float t);

enum class CameraPreset { Front, Drummer, Overhead, Side, Count };
inline constexpr int kCameraPresetCount = static_cast<int>(CameraPreset::Count);
std::string_view preset_name(CameraPreset p);  // "front", "drummer", "overhead", "side"
std::optional<CameraPreset> parse_preset(std::string_view name);

// A preset framing the kit around `centre` (the middle of the kit's pieces).
Camera preset_camera(CameraPreset p, glm::vec3 centre);

// Orbit about a target: yaw about +Y (0 = in front of the drummer, looking back at him), pitch
// above the horizon, distance. Mouse drags change yaw/pitch, the wheel the distance.
struct Orbit {
  glm::vec3 target{0.0f, 0.8f, 0.35f};
  float yaw_rad = 0.0f, pitch_rad = 0.3f, distance_m = 3.0f;
  static Orbit from(const Camera& c);
  Camera camera() const;
  void drag(float dx_px, float dy_px);  // pixels
  void zoom(float wheel_steps);
};

}  // namespace vdrum::render
