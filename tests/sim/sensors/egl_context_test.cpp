#include "sim/sensors/egl_context.hpp"

#include <GL/gl.h>
#include <gtest/gtest.h>

#include <thread>

namespace sylva::sim {
namespace {

TEST(EglContext, OpensAHeadlessContextThatDraws) {
  EglContext c;
  EXPECT_FALSE(c.renderer().empty());
  EXPECT_NE(c.renderer(), "unknown");
  // Current on this thread: a GL call answers.
  GLint viewport[4] = {-1, -1, -1, -1};
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  c.Release();
}

TEST(EglContext, EverySlotHasTheRendererOfSlotZero) {
  // Slots may get displays of their own (Mesa: surfaceless, then the software device), but never
  // another renderer: images must not depend on which renderer drew them.
  EglContext zero(0);
  const std::string renderer = zero.renderer();
  zero.Release();
  for (int slot = 1; slot < 4; ++slot) {
    EglContext other(slot, 1);
    EXPECT_EQ(other.renderer(), renderer) << "slot " << slot;
    other.Release();
  }
}

TEST(EglContext, AContextReleasedOnOneThreadIsTakenOnAnother) {
  EglContext c(1);
  c.Release();
  bool ok = false;
  std::thread([&] {
    c.MakeCurrent();
    ok = glGetString(GL_RENDERER) != nullptr;
    c.Release();
  }).join();
  EXPECT_TRUE(ok);
}

}  // namespace
}  // namespace sylva::sim
