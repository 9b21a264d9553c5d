#pragma once
// A headless OpenGL context for MuJoCo's offscreen rendering: EGL on Mesa's surfaceless
// platform, or the first EGL device by enumeration (EGL_DEFAULT_DISPLAY fails on a machine
// without a display). One per thread that renders; made current on construction.

#include <string>

namespace sylva::sim {

class EglContext {
 public:
  EglContext();  // throws std::runtime_error saying which step failed
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void MakeCurrent() const;
  // Leaves the calling thread without a current context (so another thread may take this one).
  void Release() const;
  const std::string& renderer() const { return renderer_; }  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string renderer_;
};

}  // namespace sylva::sim
