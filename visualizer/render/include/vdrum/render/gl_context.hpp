#pragma once
// OpenGL 3.3 core contexts: offscreen through EGL on Mesa's surfaceless platform (no display
// server), or a window through GLFW. Both throw GlError with a one-line message when no OpenGL is
// to be had. GL functions are loaded by libepoxy, which works with both EGL and GLX.
#include <stdexcept>
#include <string>

struct GLFWwindow;

namespace vdrum::render {

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An EGL context with no surface: render into framebuffer objects and read the pixels back. It is
// current on the thread that made it. Several may live at once, on several threads (the contexts
// on one display share it; the last one gone terminates it).
class OffscreenContext {
 public:
  // Contexts on different displays draw at once; on one display llvmpipe rasterises one at a time.
  enum class Display { Surfaceless, SoftwareDevice };
  explicit OffscreenContext(Display display = Display::Surfaceless);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;
  std::string renderer_name() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  void release();
  int which_ = 0;
  void* display_ = nullptr;
  void* context_ = nullptr;
};

// A window with a multisampled default framebuffer and vsync.
class WindowContext {
 public:
  WindowContext(int width, int height, const std::string& title, int samples = 4);
  ~WindowContext();
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;
  GLFWwindow* window() const { return window_; }
  bool should_close() const;
  void swap_and_poll();
  void framebuffer_size(int& w, int& h) const;

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace vdrum::render
