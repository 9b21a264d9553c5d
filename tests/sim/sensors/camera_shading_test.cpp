#include "sim/sensors/camera_shading.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <gtest/gtest.h>

#include "sim/sensors/egl_context.hpp"

namespace sylva::sim {
namespace {

// Every kind of light the program unrolls compiles and links, with and without the ids, and the
// program's samplers and agents' id are set as documented. The default forest has two directional
// lights only: the positional and spotlight terms are compiled here alone.
TEST(CameraShading, ProgramsForEveryKindOfLightCompileWithTheirUniformsSet) {
  const EglContext gl(0, 0);
  const std::array<float, 4> agent_id = {1.0f, 0.0f, 0.5f, 1.0f};
  for (const std::vector<bool>& directional : std::vector<std::vector<bool>>{
           {}, {true}, {true, false}, {false, false, true, true, false, true, false, true}}) {
    for (const bool ids : {false, true}) {
      const GLuint program = CompileCameraProgram(ids, directional, agent_id);
      ASSERT_NE(program, 0u);
      GLint linked = 0;
      glGetProgramiv(program, GL_LINK_STATUS, &linked);
      EXPECT_EQ(linked, GL_TRUE);
      GLint unit = -1;
      glGetUniformiv(program, glGetUniformLocation(program, "surface"), &unit);
      EXPECT_EQ(unit, 0);
      if (ids) {
        glGetUniformiv(program, glGetUniformLocation(program, "surface_id"), &unit);
        EXPECT_EQ(unit, 1);
        float id[4] = {};
        glGetUniformfv(program, glGetUniformLocation(program, "agent_id"), id);
        for (int i = 0; i < 4; ++i) EXPECT_EQ(id[i], agent_id[i]) << i;
      }
      GLint current = -1;
      glGetIntegerv(GL_CURRENT_PROGRAM, &current);
      EXPECT_EQ(current, 0) << "the program is left bound";
      glDeleteProgram(program);
    }
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace
}  // namespace sylva::sim
