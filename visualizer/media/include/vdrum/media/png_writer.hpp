#pragma once
// RGB pictures to PNG files (stb_image_write), written atomically.
#include <cstdint>
#include <string>

namespace vdrum::media {

// rgb: width * height * 3 bytes, top row first. Throws std::runtime_error with a one-line message.
void write_png(const std::string& path, const uint8_t* rgb, int width, int height);

}  // namespace vdrum::media
