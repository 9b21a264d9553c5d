#include "sim/sensors/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace sylva::sim {
namespace {

std::string Hex(EGLint e) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04x", e);
  return buf;
}

// A context on `d`, current on the calling thread; its GL_RENDERER string in *renderer.
EGLContext CreateContext(EGLDisplay d, std::string* renderer) {
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_COLOR_BUFFER_TYPE,
                               EGL_RGB_BUFFER,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(d, attributes, &config, 1, &n) || n < 1)
    throw std::runtime_error("EGL: no RGBA8 + depth24 config");
  if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: cannot bind the OpenGL API");
  EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, nullptr);
  if (c == EGL_NO_CONTEXT)
    throw std::runtime_error("EGL: cannot create a context (" + Hex(eglGetError()) + ")");
  if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
    eglDestroyContext(d, c);
    throw std::runtime_error("EGL: cannot make the context current (" + Hex(eglGetError()) + ")");
  }
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  *renderer = r ? r : "unknown";
  return c;
}

// The headless displays, opened on first use: Mesa's surfaceless platform, then each EGL device
// (on Mesa, its software device; elsewhere the GPUs). Each is its own driver screen.
class Displays {
 public:
  static Displays& Get() {
    static Displays displays;
    return displays;
  }
  // The display of `slot` (modulo the displays there are), initialised with `raster_threads`
  // llvmpipe threads when it is the first to open it (negative: llvmpipe's default; the
  // LP_NUM_THREADS of the environment wins).
  EGLDisplay Open(int slot, int raster_threads) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (int tries = 0; tries < static_cast<int>(candidates_.size()); ++tries) {
      Candidate& c = candidates_[static_cast<std::size_t>(slot + tries) % candidates_.size()];
      if (c.state == kUnopened) {
        c.state = kFailed;
        EGLDisplay d = get_platform_display_(c.platform, c.native, nullptr);
        if (d == EGL_NO_DISPLAY) continue;
        if (raster_threads >= 0 && !user_threads_)
          setenv("LP_NUM_THREADS", std::to_string(raster_threads).c_str(), 1);
        EGLint major = 0, minor = 0;
        if (!eglInitialize(d, &major, &minor)) continue;
        c.display = d;
        c.state = kOpen;
      }
      if (c.state == kOpen) return c.display;
    }
    throw std::runtime_error("EGL: no surfaceless Mesa display and no EGL device (" +
                             Hex(eglGetError()) + ")");
  }

  // The GL renderer of an open display (a probe context, once per display; afterwards the
  // calling thread has no current context).
  std::string RendererOf(EGLDisplay d) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (Candidate& c : candidates_) {
      if (c.display != d) continue;
      if (c.renderer.empty()) {
        EGLContext probe = CreateContext(d, &c.renderer);
        eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(d, probe);
      }
      return c.renderer;
    }
    return {};
  }

 private:
  enum State { kUnopened, kOpen, kFailed };
  struct Candidate {
    EGLenum platform;
    void* native;
    State state = kUnopened;
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string renderer;  // GL_RENDERER, once probed
  };
  Displays() : user_threads_(std::getenv("LP_NUM_THREADS") != nullptr) {
    get_platform_display_ = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display_)
      throw std::runtime_error("EGL: eglGetPlatformDisplayEXT is missing");
    candidates_.push_back(
        {EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, kUnopened, EGL_NO_DISPLAY, {}});
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (query_devices && query_devices(8, devices, &n)) {
      for (EGLint i = 0; i < n; ++i)
        candidates_.push_back({EGL_PLATFORM_DEVICE_EXT, devices[i], kUnopened, EGL_NO_DISPLAY, {}});
    }
  }
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display_ = nullptr;
  std::vector<Candidate> candidates_;
  const bool user_threads_;
  std::mutex mutex_;
};

}  // namespace

EglContext::EglContext(int slot, int raster_threads) {
  // Another slot's display only where its renderer is slot 0's: images must not depend on which
  // renderer drew them (a GPU device beside Mesa's software one would draw other pixels).
  Displays& displays = Displays::Get();
  EGLDisplay first = displays.Open(0, raster_threads);
  EGLDisplay d = slot == 0 ? first : displays.Open(slot, raster_threads);
  if (d != first && displays.RendererOf(d) != displays.RendererOf(first)) d = first;
  display_ = d;
  context_ = CreateContext(d, &renderer_);
}

EglContext::~EglContext() {
  if (context_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
  }
}

void EglContext::Release() const {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

void EglContext::MakeCurrent() const {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw std::runtime_error("EGL: cannot make the context current (" + Hex(eglGetError()) + ")");
}

}  // namespace sylva::sim
