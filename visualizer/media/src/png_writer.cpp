#include "vdrum/media/png_writer.hpp"

#include <cstdio>
#include <stdexcept>

#include <stb/stb_image_write.h>

#include "vdrum/media/atomic_output.hpp"

namespace vdrum::media {
namespace {
struct Sink {
  std::FILE* f;
  bool ok;
};
void write_chunk(void* ctx, void* data, int size) {
  auto* s = static_cast<Sink*>(ctx);
  if (s->ok && std::fwrite(data, 1, static_cast<size_t>(size), s->f) != static_cast<size_t>(size)) s->ok = false;
}
}  // namespace

void write_png(const std::string& path, const uint8_t* rgb, int width, int height) {
  AtomicOutput out(path);
  std::FILE* f = std::fopen(out.temp_path().c_str(), "wb");
  if (!f) throw std::runtime_error(path + ": cannot write");
  Sink sink{f, true};
  stbi_write_png_compression_level = 4;  // fast; the frames compress well anyway
  const int ok = stbi_write_png_to_func(write_chunk, &sink, width, height, 3, rgb, width * 3);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !sink.ok || !closed) throw std::runtime_error(path + ": cannot write the PNG (disk full?)");
  out.commit();
}

}  // namespace vdrum::media
