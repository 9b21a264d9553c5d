// Tests of scenes/mjcf.cpp: the MJCF text's geoms, the hfield and its binary file, and the
// options. (Loading it in MuJoCo is tested in tests/sim; this test reads the text only.)

#include "scenes/mjcf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "scenes/generator.hpp"

namespace sylva::scenes {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// Value of attribute `name` in the first element starting with `tag` (e.g. "<hfield ").
std::string Attribute(const std::string& xml, const std::string& tag, const std::string& name,
                      std::size_t from = 0) {
  const std::size_t element = xml.find(tag, from);
  if (element == std::string::npos) {
    return "";
  }
  const std::size_t end = xml.find('>', element);
  const std::size_t at = xml.find(" " + name + "=\"", element);
  if (at == std::string::npos || at > end) {
    return "";
  }
  const std::size_t start = at + name.size() + 3;
  return xml.substr(start, xml.find('"', start) - start);
}

std::vector<double> Numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  for (double v; in >> v;) {
    out.push_back(v);
  }
  return out;
}

class MjcfTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    forest_ = new Forest(GenerateForest(StandPreset("mixed_broadleaf"), 40, 30, 4));
    xml_ = new std::string(ForestToMjcf(*forest_));
  }
  static void TearDownTestSuite() {
    delete forest_;
    delete xml_;
  }
  static Forest* forest_;
  static std::string* xml_;
};
Forest* MjcfTest::forest_ = nullptr;
std::string* MjcfTest::xml_ = nullptr;

TEST_F(MjcfTest, OneGeomPerPartPlusTheTerrain) {
  const Forest& f = *forest_;
  EXPECT_EQ(Count(*xml_, "<geom "), static_cast<int>(f.PartCount()) + 1);
  EXPECT_EQ(Attribute(*xml_, "<geom ", "name"), "terrain");  // geom 0 is the terrain
  EXPECT_EQ(Attribute(*xml_, "<geom ", "type"), "hfield");
  int ellipsoids = 0, canopy = 0;
  for (const Object& o : f.objects) {
    for (const Part& p : o.parts) {
      ellipsoids += p.shape == Shape::kEllipsoid;
      canopy += o.cls == SemanticClass::kCanopy;
    }
  }
  EXPECT_EQ(Count(*xml_, "type=\"ellipsoid\""), ellipsoids);
  EXPECT_EQ(Count(*xml_, "group=\"1\""), canopy);  // canopy in group 1, the rest in group 0
  EXPECT_EQ(Count(*xml_, "contype=\"0\""), static_cast<int>(f.PartCount()));
}

TEST_F(MjcfTest, GeomsFollowForestOrderWithTheirPoseAndSize) {
  // Geom g >= 1 is part g - 1: check the first part and the last part.
  const Part& first = forest_->objects.front().parts.front();
  const std::size_t geom1 = xml_->find("<geom ", xml_->find("<geom ") + 1);
  const auto pos = Numbers(Attribute(*xml_, "<geom ", "pos", geom1));
  const auto quat = Numbers(Attribute(*xml_, "<geom ", "quat", geom1));
  const auto size = Numbers(Attribute(*xml_, "<geom ", "size", geom1));
  ASSERT_EQ(pos.size(), 3u);
  ASSERT_EQ(quat.size(), 4u);
  // 9 significant digits on values below 100 m: 1e-6 m.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(pos[i], first.pos[i], 1e-6);
  }
  EXPECT_NEAR(quat[0], first.quat.w(), 1e-8);
  EXPECT_NEAR(quat[3], first.quat.z(), 1e-8);
  ASSERT_EQ(size.size(), first.shape == Shape::kEllipsoid ? 3u : 2u);  // MuJoCo's size arity
  EXPECT_NEAR(size[0], first.size.x(), 1e-6 * first.size.x());         // 7 significant digits

  const Part& last = forest_->objects.back().parts.back();
  const std::size_t last_geom = xml_->rfind("<geom ");
  const auto last_pos = Numbers(Attribute(*xml_, "<geom ", "pos", last_geom));
  ASSERT_EQ(last_pos.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(last_pos[i], last.pos[i], 1e-6);
  }
}

// The hfield file's grid: header int32 nrow, int32 ncol, then nrow * ncol float32 elevations.
struct Hfield {
  std::int32_t nrow = 0, ncol = 0;
  std::vector<float> elevation;
};

Hfield ParseHfield(const std::string& bytes) {
  Hfield h;
  if (bytes.size() < 8) {
    ADD_FAILURE() << "hfield file shorter than its header";
    return h;
  }
  std::memcpy(&h.nrow, bytes.data(), 4);
  std::memcpy(&h.ncol, bytes.data() + 4, 4);
  h.elevation.resize((bytes.size() - 8) / 4);
  std::memcpy(h.elevation.data(), bytes.data() + 8, 4 * h.elevation.size());
  EXPECT_EQ(bytes.size(), 8 + 4 * h.elevation.size()) << "trailing bytes";
  return h;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(MjcfTest, HfieldMatchesTheTerrain) {
  const Terrain& t = forest_->terrain;
  EXPECT_EQ(Attribute(*xml_, "<hfield ", "file"), "terrain.hfield");
  const double lo = t.MinHeight(), range = t.MaxHeight() - lo;
  const auto size = Numbers(Attribute(*xml_, "<hfield ", "size"));
  ASSERT_EQ(size.size(), 4u);
  EXPECT_NEAR(size[0], 20.0, 1e-9);  // half extents of the 40 x 30 m forest
  EXPECT_NEAR(size[1], 15.0, 1e-9);
  EXPECT_NEAR(size[2], range, 1e-8 * range);  // 9 significant digits

  const Hfield h = ParseHfield(TerrainHfield(t));
  EXPECT_EQ(h.nrow, t.ny);  // rows along y, as Terrain::heights
  EXPECT_EQ(h.ncol, t.nx);
  ASSERT_EQ(h.elevation.size(), t.heights.size());
  float e_min = 1, e_max = 0;
  for (std::size_t i = 0; i < h.elevation.size(); ++i) {
    e_min = std::min(e_min, h.elevation[i]), e_max = std::max(e_max, h.elevation[i]);
    // Same row-major order as Terrain::heights; float32 keeps 24 bits (6e-8) of values <= 1.
    ASSERT_NEAR(lo + h.elevation[i] * range, t.heights[i], 1e-6 * range) << "vertex " << i;
  }
  EXPECT_EQ(e_min, 0.0f);
  EXPECT_EQ(e_max, 1.0f);
  // The terrain geom is centred on the grid and raised to the lowest height.
  const auto geom_pos = Numbers(Attribute(*xml_, "<geom ", "pos"));
  ASSERT_EQ(geom_pos.size(), 3u);
  EXPECT_NEAR(geom_pos[0], 0.0, 1e-9);
  EXPECT_NEAR(geom_pos[1], 0.0, 1e-9);
  EXPECT_NEAR(geom_pos[2], lo, 1e-8);
}

TEST(MjcfFlatTest, FlatTerrainGetsAPositiveHfieldHeight) {
  StandConfig c;
  c.slope_pct = 0, c.relief_m = 0;
  const Forest f = GenerateForest(c, 20, 20, 1);
  const auto size = Numbers(Attribute(ForestToMjcf(f), "<hfield ", "size"));
  ASSERT_EQ(size.size(), 4u);
  EXPECT_EQ(size[2], 1e-3);  // MuJoCo rejects a zero elevation scale: the 1 mm floor
  for (float e : ParseHfield(TerrainHfield(f.terrain)).elevation) {
    ASSERT_EQ(e, 0.0f);
  }
}

TEST_F(MjcfTest, WriteMjcfWritesTheModelAndItsHfieldFile) {
  MjcfOptions opt;
  opt.hfield_file = "ground.hfield";
  // A directory of its own: other tests may write a scene.xml into the temp directory.
  const std::string dir = testing::TempDir() + "sylva_mjcf_test";
  std::filesystem::create_directories(dir);
  WriteMjcf(*forest_, dir, opt);
  const std::string xml = ReadFile(dir + "/scene.xml");
  EXPECT_EQ(xml, ForestToMjcf(*forest_, opt));
  EXPECT_EQ(Attribute(xml, "<hfield ", "file"), "ground.hfield");
  EXPECT_EQ(ReadFile(dir + "/ground.hfield"), TerrainHfield(forest_->terrain));
  std::filesystem::remove_all(dir);

  const std::string bad = dir + "/no_such_dir_sylva";
  try {
    WriteMjcf(*forest_, bad, opt);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST_F(MjcfTest, OptionsArePlacedInTheModel) {
  MjcfOptions opt;
  opt.model_name = "test_model";
  opt.extra_worldbody = "    <body name=\"uav\" mocap=\"true\"/>\n";
  opt.offscreen_width = 640;
  opt.offscreen_height = 480;
  const std::string xml = ForestToMjcf(*forest_, opt);
  EXPECT_EQ(xml.rfind("<mujoco model=\"test_model\">", 0), 0u);
  const std::size_t body = xml.find("<body name=\"uav\"");
  ASSERT_NE(body, std::string::npos);
  EXPECT_GT(body, xml.rfind("<geom "));       // after the forest
  EXPECT_LT(body, xml.find("</worldbody>"));  // inside the world body
  EXPECT_EQ(Attribute(xml, "<global ", "offwidth"), "640");
  EXPECT_EQ(Attribute(xml, "<global ", "offheight"), "480");
  EXPECT_EQ(Count(xml, "<mujoco "), 1);
  EXPECT_EQ(xml.substr(xml.size() - 10), "</mujoco>\n");
}

}  // namespace
}  // namespace sylva::scenes
