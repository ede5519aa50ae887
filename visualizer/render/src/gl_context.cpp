#include "vdrum/render/gl_context.hpp"

#include <cstdlib>
#include <cstring>
#include <mutex>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace vdrum::render {
namespace {

const char* egl_error_name(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    default: return "EGL error";
  }
}

std::string egl_failure(const std::string& what) {
  return "no OpenGL: " + what + " (" + egl_error_name(eglGetError()) + ")";
}

void check_version() {
  if (epoxy_gl_version() < 33) throw GlError("no OpenGL: version 3.3 core needed, the driver offers " +
                                             std::to_string(epoxy_gl_version() / 10) + "." +
                                             std::to_string(epoxy_gl_version() % 10));
}

// Each of the process's EGL displays is shared by the contexts made on it (eglGetPlatformDisplayEXT
// gives the same handle each time, and eglTerminate is not counted): the last one terminates it.
std::mutex g_display_mutex;
int g_display_users[2] = {0, 0};

void release_display(EGLDisplay dpy, int which) {
  std::lock_guard<std::mutex> lock(g_display_mutex);
  if (--g_display_users[which] == 0) eglTerminate(dpy);
}

// Mesa's software device, as a display of the device platform: a display apart from the
// surfaceless one, so with a rasteriser of its own.
EGLDisplay software_device_display() {
  if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_device") ||
      !epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration"))
    return EGL_NO_DISPLAY;
  EGLDeviceEXT devices[16];
  EGLint n = 0;
  if (!eglQueryDevicesEXT(16, devices, &n)) return EGL_NO_DISPLAY;
  for (EGLint i = 0; i < n; ++i) {
    const char* ext = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
    if (ext && std::strstr(ext, "EGL_MESA_device_software"))
      return eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
  }
  return EGL_NO_DISPLAY;
}

}  // namespace

OffscreenContext::OffscreenContext(Display display) : which_(display == Display::SoftwareDevice ? 1 : 0) {
  setenv("EGL_LOG_LEVEL", "fatal", 0);  // our one-line error says it; Mesa need not add its own lines
  if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
    throw GlError("no OpenGL: EGL has no Mesa surfaceless platform (install libegl-mesa0 and libgl1-mesa-dri)");
  EGLDisplay dpy = which_ == 1 ? software_device_display()
                                : eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) throw GlError(egl_failure(which_ == 1 ? "no software EGL device" : "no surfaceless EGL display"));
  {
    std::lock_guard<std::mutex> lock(g_display_mutex);
    EGLint major = 0, minor = 0;
    if (g_display_users[which_] == 0 && !eglInitialize(dpy, &major, &minor))
      throw GlError(egl_failure("eglInitialize failed"));
    ++g_display_users[which_];
  }
  display_ = dpy;
  try {
    if (!eglBindAPI(EGL_OPENGL_API)) throw GlError(egl_failure("EGL cannot bind desktop OpenGL"));  // per thread
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(dpy, config_attribs, &config, 1, &count) || count < 1) {
      // Surfaceless displays may offer configs without pbuffer support: any OpenGL config will do.
      const EGLint any_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      if (!eglChooseConfig(dpy, any_attribs, &config, 1, &count) || count < 1)
        throw GlError(egl_failure("no EGL config for OpenGL"));
    }
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
    if (context_ == EGL_NO_CONTEXT) {
      context_ = nullptr;
      throw GlError(egl_failure("cannot create an OpenGL 3.3 core context"));
    }
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw GlError(egl_failure("cannot make the context current without a surface"));
    check_version();
  } catch (...) {
    release();
    throw;
  }
}

void OffscreenContext::release() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_) eglDestroyContext(display_, context_);
  release_display(display_, which_);
  context_ = display_ = nullptr;
}

OffscreenContext::~OffscreenContext() {
  if (display_) release();
}

std::string OffscreenContext::renderer_name() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "?";
}

WindowContext::WindowContext(int width, int height, const std::string& title, int samples) {
  if (!glfwInit()) throw GlError("no OpenGL window: GLFW cannot initialise (no display server? set DISPLAY)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, samples);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw GlError("no OpenGL window: cannot create a 3.3 core window");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  try {
    check_version();
  } catch (...) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw;
  }
}

WindowContext::~WindowContext() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool WindowContext::should_close() const { return glfwWindowShouldClose(window_); }
void WindowContext::swap_and_poll() {
  glfwSwapBuffers(window_);
  glfwPollEvents();
}
void WindowContext::framebuffer_size(int& w, int& h) const { glfwGetFramebufferSize(window_, &w, &h); }

}  // namespace vdrum::render
