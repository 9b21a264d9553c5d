#include "sim/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <stdexcept>
#include <string>

namespace sylva::sim {
namespace {

std::string Hex(EGLint e) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", e);
  return buf;
}

EGLDisplay OpenDisplay() {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) throw std::runtime_error("EGL: eglGetPlatformDisplayEXT is missing");
  EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  // Fall back to the first device (NVIDIA and other EGL device drivers).
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  EGLDeviceEXT devices[8];
  EGLint n = 0;
  if (query_devices && query_devices(8, devices, &n) && n > 0) {
    d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  }
  throw std::runtime_error("EGL: no surfaceless Mesa display and no EGL device (" + Hex(eglGetError()) + ")");
}

}  // namespace

EglContext::EglContext() {
  EGLDisplay d = OpenDisplay();
  const EGLint attributes[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
                               EGL_STENCIL_SIZE, 8, EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(d, attributes, &config, 1, &n) || n < 1) throw std::runtime_error("EGL: no RGBA8 + depth24 config");
  if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: cannot bind the OpenGL API");
  EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, nullptr);
  if (c == EGL_NO_CONTEXT) throw std::runtime_error("EGL: cannot create a context (" + Hex(eglGetError()) + ")");
  display_ = d;
  context_ = c;
  MakeCurrent();
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  renderer_ = r ? r : "unknown";
}

EglContext::~EglContext() {
  if (context_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
  }
}

void EglContext::Release() const { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

void EglContext::MakeCurrent() const {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw std::runtime_error("EGL: cannot make the context current (" + Hex(eglGetError()) + ")");
}

}  // namespace sylva::sim
