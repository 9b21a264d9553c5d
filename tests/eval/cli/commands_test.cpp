#include "eval/cli/commands.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "eval/config/config_error.hpp"
#include "scenes/scene_file.hpp"

namespace sylva::eval::cli {
namespace {

namespace fs = std::filesystem;

TEST(SceneCommand, WritesTheSceneFileMjcfAndPicture) {
  const fs::path dir = fs::temp_directory_path() / "sylva_scene_cmd";
  fs::remove_all(dir);
  SceneArgs a;
  a.stand = "pine_plantation";
  a.size = "60x40";
  a.seed = "7";
  a.out = dir.string();
  ASSERT_EQ(Scene(a), 0);
  for (const char* f : {"scene.json", "scene.xml", "terrain.hfield", "topdown.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const scenes::Forest f = scenes::LoadScene((dir / "scene.json").string());
  EXPECT_EQ(f.stand, "pine_plantation");
  EXPECT_EQ(f.size_x, 60);
  EXPECT_EQ(f.size_y, 40);
  EXPECT_EQ(f.seed, 7u);
  fs::remove_all(dir);
}

TEST(SceneCommand, RejectsABadSize) {
  SceneArgs a;
  a.size = "100 by 100";
  a.out = "/tmp/never";
  EXPECT_THROW(Scene(a), ConfigError);
}

TEST(RunCommand, RunsAScenarioFromASceneFile) {
  const fs::path dir = fs::temp_directory_path() / "sylva_run_cmd";
  fs::remove_all(dir);
  SceneArgs s;
  s.size = "40x40";
  s.out = (dir / "scene").string();
  ASSERT_EQ(Scene(s), 0);
  RunArgs r;
  r.out = (dir / "run").string();
  r.quiet = true;
  r.overrides = {"scene.file=" + (dir / "scene" / "scene.json").string(),
                 "flight.lawnmower.margin_m=5", "duration_s=15"};
  ASSERT_EQ(cli::Run(r), 0);
  EXPECT_TRUE(fs::exists(dir / "run" / "gt.tum"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sylva::eval::cli
