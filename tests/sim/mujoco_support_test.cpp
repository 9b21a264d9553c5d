#include "sim/mujoco_support.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace sylva::sim {
namespace {

TEST(MujocoSupport, WarningsAreCountedNotPrintedAndWaitedOn) {
  // Named "...Warning..." so the suite's listener expects the warning it provokes.
  InstallMujocoHandlers();
  const long before = MujocoWarningCount();
  mju_warning("sylva test warning");
  EXPECT_EQ(MujocoWarningCount(), before + 1);
  EXPECT_EQ(LastMujocoWarning(), "sylva test warning");
}

TEST(MujocoSupport, ErrorsThrowInsteadOfWaitingForEnter) {
  InstallMujocoHandlers();
  try {
    mju_error("sylva test error");
    FAIL() << "mju_error returned";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("sylva test error"), std::string::npos);
  }
}

TEST(MujocoSupport, LoadsMjcfFromMemoryWithExtraFiles) {
  const std::string xml = R"(<mujoco><asset><hfield name="h" file="h.bin" size="1 1 1 0.1"/></asset>
    <worldbody><geom type="hfield" hfield="h"/><geom type="sphere" size="0.1" pos="0 0 2"/></worldbody></mujoco>)";
  std::string hfield(8 + 4 * 4, '\0');
  const std::int32_t dims[2] = {2, 2};
  std::memcpy(hfield.data(), dims, 8);
  const MjModelPtr m = LoadMjcfString(xml, "test", {{"h.bin", hfield}});
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->ngeom, 2);
  EXPECT_EQ(m->nhfield, 1);
  EXPECT_EQ(m->hfield_nrow[0], 2);
}

TEST(MujocoSupport, CompileErrorsNameTheModel) {
  try {
    LoadMjcfString("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>", "my model");
    FAIL() << "bad MJCF compiled";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("my model"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sylva::sim
