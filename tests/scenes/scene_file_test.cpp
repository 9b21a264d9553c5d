// Tests of scenes/scene_file.cpp: exact round trips through scene.json and the errors a bad
// scene file gives.

#include "scenes/scene_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "scenes/generator.hpp"

namespace sylva::scenes {
namespace {

// A complete, minimal scene: one material, a 2 x 2 terrain, one tree record, one rock.
constexpr const char* kMinimalScene = R"({
  "format": "sylva.scene", "version": 1, "stand": "test", "seed": 3, "size_m": [10, 12],
  "materials": [{"name": "rock", "rgb": [0.4, 0.4, 0.38], "nir": 0.42, "lidar_903": 0.4}],
  "terrain": {"nx": 2, "ny": 2, "x0": -5, "y0": -6, "dx": 10, "dy": 12, "material": 0,
              "heights": [0, 1, 2, 3]},
  "trees": [{"trunk_id": 1, "crown_id": 0, "species": "oak", "base": [1, 2, 0.5], "dbh_m": 0.3,
             "height_m": 12, "crown_base_m": 12, "crown_radius_m": 0, "dead": true}],
  "objects": [{"id": 1, "class": "rock", "kind": "rock", "tree": -1,
               "parts": [["ellipsoid", 0, 1, 2, 0.5, 1, 0, 0, 0, 0.5, 0.4, 0.3]]}]
})";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the scene";
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// SceneFromJson must throw SceneFileError; returns its message.
std::string LoadError(const std::string& text, const std::string& source = "bad_scene.json") {
  try {
    SceneFromJson(text, source);
  } catch (const SceneFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SceneFileError for:\n" << text.substr(0, 300);
  return "";
}

void ExpectContains(const std::string& msg, const std::string& what) {
  EXPECT_NE(msg.find(what), std::string::npos) << "'" << what << "' not in: " << msg;
}

TEST(SceneFileTest, MinimalSceneLoadsEveryField) {
  const Forest f = SceneFromJson(kMinimalScene, "minimal.json");
  EXPECT_EQ(f.stand, "test");
  EXPECT_EQ(f.seed, 3u);
  EXPECT_EQ(f.size_x, 10.0);
  EXPECT_EQ(f.size_y, 12.0);
  ASSERT_EQ(f.materials.size(), 1u);
  EXPECT_EQ(f.materials[0].nir, 0.42);
  EXPECT_EQ(f.terrain.nx, 2);
  EXPECT_EQ(f.terrain.Height(5, 6), 3.0);
  ASSERT_EQ(f.trees.size(), 1u);
  EXPECT_TRUE(f.trees[0].dead);
  EXPECT_EQ(f.trees[0].base, Eigen::Vector3d(1, 2, 0.5));
  ASSERT_EQ(f.objects.size(), 1u);
  const Object& o = f.objects[0];
  EXPECT_EQ(o.cls, SemanticClass::kRock);
  ASSERT_EQ(o.parts.size(), 1u);
  EXPECT_EQ(o.parts[0].shape, Shape::kEllipsoid);
  EXPECT_EQ(o.parts[0].pos, Eigen::Vector3d(1, 2, 0.5));
  EXPECT_EQ(o.parts[0].quat.w(), 1.0);  // stored w x y z
  EXPECT_EQ(o.parts[0].size, Eigen::Vector3d(0.5, 0.4, 0.3));
}

TEST(SceneFileTest, RoundTripGivesIdenticalBytesAndValues) {
  for (const std::string& type : {std::string("mixed_broadleaf"), std::string("sparse_burned")}) {
    const Forest f = GenerateForest(StandPreset(type), 40, 40, 11);
    const std::string bytes = SceneToJson(f);
    const Forest g = SceneFromJson(bytes, "memory");
    EXPECT_EQ(SceneToJson(g), bytes) << type;
    // Values are exact, not merely close: doubles are written with round-trip precision.
    ASSERT_EQ(g.objects.size(), f.objects.size());
    ASSERT_EQ(g.trees.size(), f.trees.size());
    EXPECT_EQ(g.terrain.heights, f.terrain.heights);
    for (std::size_t i = 0; i < f.objects.size(); ++i) {
      const Object &a = f.objects[i], &b = g.objects[i];
      ASSERT_EQ(a.id, b.id);
      ASSERT_EQ(a.cls, b.cls);
      ASSERT_EQ(a.kind, b.kind);
      ASSERT_EQ(a.tree, b.tree);
      ASSERT_EQ(a.parts.size(), b.parts.size());
      for (std::size_t k = 0; k < a.parts.size(); ++k) {
        ASSERT_EQ(a.parts[k].shape, b.parts[k].shape);
        ASSERT_EQ(a.parts[k].material, b.parts[k].material);
        ASSERT_EQ(a.parts[k].pos, b.parts[k].pos);
        ASSERT_EQ(a.parts[k].quat.coeffs(), b.parts[k].quat.coeffs());
        ASSERT_EQ(a.parts[k].size, b.parts[k].size);
      }
    }
    for (std::size_t i = 0; i < f.trees.size(); ++i) {
      ASSERT_EQ(f.trees[i].base, g.trees[i].base);
      ASSERT_EQ(f.trees[i].height_m, g.trees[i].height_m);
      ASSERT_EQ(f.trees[i].dead, g.trees[i].dead);
      ASSERT_EQ(f.trees[i].crown_id, g.trees[i].crown_id);
    }
  }
}

TEST(SceneFileTest, SaveAndLoadThroughAFile) {
  const Forest f = GenerateForest(StandPreset("clearing_edge"), 40, 40, 5);
  const std::string path = testing::TempDir() + "sylva_scene_file_test.json";
  SaveScene(f, path);
  EXPECT_EQ(ReadFile(path), SceneToJson(f));
  EXPECT_EQ(SceneToJson(LoadScene(path)), SceneToJson(f));
  std::remove(path.c_str());
}

TEST(SceneFileTest, FileErrorsNameTheFile) {
  const std::string missing = testing::TempDir() + "no_such_dir_sylva/scene.json";
  try {
    LoadScene(missing);
    FAIL() << "expected SceneFileError";
  } catch (const SceneFileError& e) {
    ExpectContains(e.what(), missing);
  }
  try {
    SaveScene(SceneFromJson(kMinimalScene, "minimal"), missing);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    ExpectContains(e.what(), missing);
  }
  // A bad file on disk: the message names the path it was loaded from.
  const std::string path = testing::TempDir() + "sylva_scene_file_test_bad.json";
  std::ofstream(path) << "{\"format\": \"sylva.scene\",";
  try {
    LoadScene(path);
    FAIL() << "expected SceneFileError";
  } catch (const SceneFileError& e) {
    ExpectContains(e.what(), path);
    ExpectContains(e.what(), "byte");
  }
  std::remove(path.c_str());
}

TEST(SceneFileTest, InvalidJsonGivesTheByteOffset) {
  // Truncated after 35 bytes: the parser fails at the end of the input.
  const std::string text = std::string(kMinimalScene).substr(0, 35);
  const std::string msg = LoadError(text, "cut.json");
  ExpectContains(msg, "cut.json");
  ExpectContains(msg, "byte");
  const std::string garbage = LoadError("{\"format\": sylva}", "garbage.json");
  ExpectContains(garbage, "garbage.json");
  ExpectContains(garbage, "at byte 12");  // 1-based offset of the 's' of the bare word
}

TEST(SceneFileTest, MissingKeyIsNamedWithItsPath) {
  struct Case {
    std::string from, to, named;
  };
  const Case cases[] = {
      {"\"stand\"", "\"stnad\"", "'stand'"},
      {"\"heights\"", "\"height\"", "'terrain.heights'"},
      {"\"lidar_903\"", "\"lidar\"", "'materials[].lidar_903'"},
      {"\"crown_id\"", "\"crownid\"", "'trees[].crown_id'"},
      {"\"parts\"", "\"part\"", "'objects[].parts'"},
  };
  for (const Case& c : cases) {
    const std::string msg = LoadError(Replace(kMinimalScene, c.from, c.to));
    ExpectContains(msg, "bad_scene.json");
    ExpectContains(msg, "missing key " + c.named);
  }
}

TEST(SceneFileTest, SchemaErrorsNameTheProblem) {
  struct Case {
    std::string from, to, says;
  };
  const Case cases[] = {
      {"\"class\": \"rock\"", "\"class\": \"boulder\"", "unknown class 'boulder'"},
      {"\"ellipsoid\"", "\"box\"", "unknown shape 'box'"},
      {"\"sylva.scene\"", "\"other.scene\"", "format"},
      {"\"version\": 1", "\"version\": 2", "version"},
      {"\"id\": 1", "\"id\": 0", "increasing and > 0"},
      {"[\"ellipsoid\", 0,", "[\"ellipsoid\", 1,", "material index out of range"},
      {"[0, 1, 2, 3]", "[0, 1, 2]", "terrain.heights"},
      {"0.5, 0.4, 0.3]", "0.5, 0.4]", "12 fields"},
      {"\"nx\": 2", "\"nx\": \"two\"", "bad_scene.json"},  // a type error from the JSON library
      // Semantic checks: what MJCF, Embree and the pictures rely on.
      {"\"dx\": 10", "\"dx\": 0", "dx and dy must be > 0"},
      {"\"material\": 0,", "\"material\": 9,", "'terrain.material' index out of range"},
      {"1, 2, 0.5, 1, 0, 0, 0,", "1, 2, 0.5, 0, 0, 0, 0,", "quaternion is not unit length"},
      {"0.5, 0.4, 0.3]", "0.5, -0.4, 0.3]", "size must be > 0"},
      {"\"tree\": -1", "\"tree\": 5", "'tree' index out of range"},
      {"\"trunk_id\": 1", "\"trunk_id\": 7", "trunk_id 7 is no object"},
      {"\"size_m\": [10, 12]", "\"size_m\": [10, 20]", "does not span"},
      {"\"parts\": [[\"ellipsoid\", 0, 1, 2, 0.5, 1, 0, 0, 0, 0.5, 0.4, 0.3]]", "\"parts\": []",
       "at least one part"},
  };
  for (const Case& c : cases) {
    const std::string msg = LoadError(Replace(kMinimalScene, c.from, c.to));
    ExpectContains(msg, "bad_scene.json");
    ExpectContains(msg, c.says);
  }
  // Object errors say which object.
  ExpectContains(LoadError(Replace(kMinimalScene, "\"class\": \"rock\"", "\"class\": \"boulder\"")),
                 "objects[0]");
}

}  // namespace
}  // namespace sylva::scenes
