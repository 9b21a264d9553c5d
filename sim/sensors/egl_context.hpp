#pragma once
// A headless OpenGL context for MuJoCo's offscreen rendering, on one of the headless EGL displays:
// Mesa's surfaceless platform, then each EGL device by enumeration (EGL_DEFAULT_DISPLAY fails on
// a machine without a display). One per thread that renders; made current on construction.
// Contexts of different slots get different displays where there are several: Mesa's llvmpipe
// rasterises one scene at a time per display (its screen holds one rasteriser behind a lock), so
// two renderers on one display wait for each other, and on two (surfaceless and the software
// device) they do not.

#include <string>

namespace sylva::sim {

class EglContext {
 public:
  // slot: which display, modulo the displays there are. raster_threads: llvmpipe's rasteriser
  // threads for a display this context is the first to open (negative: llvmpipe's default, one
  // per core; 0: none, the rendering thread rasterises itself; the environment's LP_NUM_THREADS
  // wins). Throws std::runtime_error saying which step failed.
  explicit EglContext(int slot = 0, int raster_threads = -1);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void MakeCurrent() const;
  // Leaves the calling thread without a current context (so another thread may take this one).
  void Release() const;
  const std::string& renderer() const {
    return renderer_;
  }  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string renderer_;
};

}  // namespace sylva::sim
