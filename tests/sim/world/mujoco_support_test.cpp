#include "sim/world/mujoco_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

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

// More files than MuJoCo's virtual file system holds (2000), as a forest's render model has:
// binary MSH meshes, each a tetrahedron; the temporary folder is gone afterwards.
TEST(MujocoSupport, LoadsMoreFilesThanMujocosVirtualFileSystemHolds) {
  const int n = 2100;
  std::string msh;
  const std::int32_t header[4] = {4, 0, 0, 4};
  const float vertices[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::int32_t faces[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  msh.append(reinterpret_cast<const char*>(header), sizeof(header));
  msh.append(reinterpret_cast<const char*>(vertices), sizeof(vertices));
  msh.append(reinterpret_cast<const char*>(faces), sizeof(faces));
  std::string assets, geoms;
  std::vector<std::pair<std::string, std::string>> files;
  for (int i = 0; i < n; ++i) {
    assets += "<mesh name=\"m" + std::to_string(i) + "\" file=\"m" + std::to_string(i) + ".msh\"/>";
    geoms +=
        "<geom type=\"mesh\" mesh=\"m" + std::to_string(i) + "\" contype=\"0\" conaffinity=\"0\"/>";
    files.emplace_back("m" + std::to_string(i) + ".msh", msh);
  }
  // A temporary folder of this test's own (TMPDIR, which temp_directory_path reads), to see it
  // empty afterwards.
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("sylva_vfs_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  const char* old = std::getenv("TMPDIR");
  const std::string old_tmpdir = old ? old : "";
  ::setenv("TMPDIR", tmp.c_str(), 1);
  const MjModelPtr m = LoadMjcfString(
      "<mujoco><asset>" + assets + "</asset><worldbody>" + geoms + "</worldbody></mujoco>", "many",
      files);
  if (old) {
    ::setenv("TMPDIR", old_tmpdir.c_str(), 1);
  } else {
    ::unsetenv("TMPDIR");
  }
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->nmesh, n);
  EXPECT_EQ(m->nmeshvert, 4 * n);
  EXPECT_EQ(m->nmeshface, 4 * n);
  EXPECT_TRUE(std::filesystem::is_empty(tmp));  // the model's folder is gone
  std::filesystem::remove_all(tmp);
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
