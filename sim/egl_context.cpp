#include "sim/egl_context.hpp"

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

// The headless displays, opened on first use: Mesa's surfaceless platform, then each EGL device
// (on Mesa, its software device; elsewhere the GPUs). Each is its own driver screen.
class Displays {
 public:
  static Displays& Get() {
    static Displays displays;
    return displays;
  }
  // The display of `slot` (modulo the displays there are), initialised with `raster_threads`
  // llvmpipe threads when it is the first to open it (0: llvmpipe's default; the LP_NUM_THREADS
  // of the environment wins).
  EGLDisplay Open(int slot, int raster_threads) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (int tries = 0; tries < static_cast<int>(candidates_.size()); ++tries) {
      Candidate& c = candidates_[static_cast<std::size_t>(slot + tries) % candidates_.size()];
      if (c.state == kUnopened) {
        c.state = kFailed;
        EGLDisplay d = get_platform_display_(c.platform, c.native, nullptr);
        if (d == EGL_NO_DISPLAY) continue;
        if (raster_threads > 0 && !user_threads_) setenv("LP_NUM_THREADS", std::to_string(raster_threads).c_str(), 1);
        EGLint major = 0, minor = 0;
        if (!eglInitialize(d, &major, &minor)) continue;
        c.display = d;
        c.state = kOpen;
      }
      if (c.state == kOpen) return c.display;
    }
    throw std::runtime_error("EGL: no surfaceless Mesa display and no EGL device (" + Hex(eglGetError()) + ")");
  }

 private:
  enum State { kUnopened, kOpen, kFailed };
  struct Candidate {
    EGLenum platform;
    void* native;
    State state = kUnopened;
    EGLDisplay display = EGL_NO_DISPLAY;
  };
  Displays() : user_threads_(std::getenv("LP_NUM_THREADS") != nullptr) {
    get_platform_display_ = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display_) throw std::runtime_error("EGL: eglGetPlatformDisplayEXT is missing");
    candidates_.push_back({EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY});
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (query_devices && query_devices(8, devices, &n)) {
      for (EGLint i = 0; i < n; ++i) candidates_.push_back({EGL_PLATFORM_DEVICE_EXT, devices[i]});
    }
  }
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display_ = nullptr;
  std::vector<Candidate> candidates_;
  const bool user_threads_;
  std::mutex mutex_;
};

}  // namespace

namespace {

// A context on `d`, current on the calling thread; its GL_RENDERER string in *renderer.
EGLContext CreateContext(EGLDisplay d, std::string* renderer) {
  const EGLint attributes[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
                               EGL_STENCIL_SIZE, 8, EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(d, attributes, &config, 1, &n) || n < 1) throw std::runtime_error("EGL: no RGBA8 + depth24 config");
  if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: cannot bind the OpenGL API");
  EGLContext c = eglCreateContext(d, config, EGL_NO_CONTEXT, nullptr);
  if (c == EGL_NO_CONTEXT) throw std::runtime_error("EGL: cannot create a context (" + Hex(eglGetError()) + ")");
  if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
    eglDestroyContext(d, c);
    throw std::runtime_error("EGL: cannot make the context current (" + Hex(eglGetError()) + ")");
  }
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  *renderer = r ? r : "unknown";
  return c;
}

}  // namespace

EglContext::EglContext(int slot, int raster_threads) {
  // Slot 0's display sets the renderer every other slot must match: images must not depend on
  // which renderer drew them (a GPU device beside Mesa's software one would draw other pixels).
  EGLDisplay first = Displays::Get().Open(0, raster_threads);
  EGLDisplay d = slot == 0 ? first : Displays::Get().Open(slot, raster_threads);
  EGLContext c = CreateContext(d, &renderer_);
  if (d != first) {
    static std::mutex mutex;
    static std::string reference;
    std::string reference_renderer;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (reference.empty()) {
        eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        EGLContext probe = CreateContext(first, &reference);
        eglMakeCurrent(first, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(first, probe);
        if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c))
          throw std::runtime_error("EGL: cannot make the context current (" + Hex(eglGetError()) + ")");
      }
      reference_renderer = reference;
    }
    if (renderer_ != reference_renderer) {
      eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(d, c);
      d = first;
      c = CreateContext(d, &renderer_);
    }
  }
  display_ = d;
  context_ = c;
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
