// Tests of scenes/topdown.cpp: the PNG file, its size from the options, and its errors.

#include "scenes/topdown.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

#include "scenes/generator.hpp"

namespace sylva::scenes {
namespace {

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint32_t BigEndian32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  }
  return v;
}

std::uint32_t Crc32(const std::string& s, std::size_t from, std::size_t n) {  // PNG's CRC-32
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = from; i < from + n; ++i) {
    c ^= static_cast<unsigned char>(s[i]);
    for (int k = 0; k < 8; ++k) {
      c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
  }
  return c ^ 0xFFFFFFFFu;
}

struct Png {
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;
  std::vector<std::string> chunks;  // chunk types in order
};

// Parses and checks the chunk structure (lengths and CRCs); fails the test on a broken file.
Png ParsePng(const std::string& bytes) {
  Png png;
  EXPECT_GE(bytes.size(), 8u + 25u + 12u);
  if (bytes.size() < 45 ||
      bytes.compare(0, 8, reinterpret_cast<const char*>(kPngSignature), 8) != 0) {
    ADD_FAILURE() << "not a PNG signature";
    return png;
  }
  for (std::size_t at = 8; at + 12 <= bytes.size();) {
    const std::uint32_t len = BigEndian32(bytes, at);
    if (at + 12 + len > bytes.size()) {
      ADD_FAILURE() << "chunk runs past the end of the file";
      break;
    }
    const std::string type = bytes.substr(at + 4, 4);
    EXPECT_EQ(BigEndian32(bytes, at + 8 + len), Crc32(bytes, at + 4, 4 + len)) << "CRC of " << type;
    if (type == "IHDR") {
      png.width = BigEndian32(bytes, at + 8);
      png.height = BigEndian32(bytes, at + 12);
      png.bit_depth = static_cast<unsigned char>(bytes[at + 16]);
      png.colour_type = static_cast<unsigned char>(bytes[at + 17]);
    }
    png.chunks.push_back(type);
    at += 12 + len;
  }
  return png;
}

class TopdownTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    forest_ = new Forest(GenerateForest(StandPreset("mixed_broadleaf"), 40, 60, 3));
  }
  static void TearDownTestSuite() { delete forest_; }
  std::string Path(const std::string& name) const {
    return testing::TempDir() + "sylva_topdown_test_" + name + ".png";
  }
  void TearDown() override {
    for (const std::string& p : written_) {
      std::remove(p.c_str());
    }
  }
  // Writes the picture and returns the file's bytes.
  std::string Write(const Forest& f, const TopdownOptions& opt, const std::string& name) {
    written_.push_back(Path(name));
    WriteTopdownPng(f, opt, written_.back());
    return ReadFile(written_.back());
  }
  static Forest* forest_;
  std::vector<std::string> written_;
};
Forest* TopdownTest::forest_ = nullptr;

// Picture size: the map (ceil(size * scale)) plus 40 px margins, a 190 px legend and a 30 px
// title bar.
int ExpectedWidth(double size_x, double scale) {
  return static_cast<int>(std::ceil(size_x * scale)) + 2 * 40 + 190;
}
int ExpectedHeight(double size_y, double scale) {
  return static_cast<int>(std::ceil(size_y * scale)) + 2 * 40 + 30;
}

TEST_F(TopdownTest, WritesAPngOfTheSizeTheScaleGives) {
  TopdownOptions opt;
  opt.pixels_per_m = 4;
  const Png png = ParsePng(Write(*forest_, opt, "scale"));
  EXPECT_EQ(png.width, static_cast<std::uint32_t>(ExpectedWidth(40, 4)));    // 160 + 270 = 430
  EXPECT_EQ(png.height, static_cast<std::uint32_t>(ExpectedHeight(60, 4)));  // 240 + 110 = 350
  EXPECT_EQ(png.bit_depth, 8);
  ASSERT_FALSE(png.chunks.empty());
  EXPECT_EQ(png.chunks.front(), "IHDR");
  EXPECT_EQ(png.chunks.back(), "IEND");
  EXPECT_NE(std::find(png.chunks.begin(), png.chunks.end(), "IDAT"), png.chunks.end());
}

TEST_F(TopdownTest, FitsTheLongerSideIntoMaxSide) {
  TopdownOptions opt;
  opt.max_side_px = 300;  // 60 m -> 300 px: 5 px/m
  const Png png = ParsePng(Write(*forest_, opt, "fit"));
  EXPECT_EQ(png.width, static_cast<std::uint32_t>(ExpectedWidth(40, 5.0)));    // 200 + 270
  EXPECT_EQ(png.height, static_cast<std::uint32_t>(ExpectedHeight(60, 5.0)));  // 300 + 110
}

TEST_F(TopdownTest, RoundsFractionalMapSizesUp) {
  const Forest f = GenerateForest(StandPreset("sparse_burned"), 41, 23, 3);
  TopdownOptions opt;
  opt.pixels_per_m = 2.5;  // 102.5 x 57.5 px of map -> 103 x 58
  const Png png = ParsePng(Write(f, opt, "ceil"));
  EXPECT_EQ(png.width, 103u + 270u);
  EXPECT_EQ(png.height, 58u + 110u);
}

TEST_F(TopdownTest, DrawsAFlownPath) {
  TopdownOptions opt;
  opt.pixels_per_m = 4;
  const std::string without = Write(*forest_, opt, "no_path");
  opt.path = {{-15, -25, 10}, {0, 0, 10}, {15, 20, 12}};
  opt.path_label = "test path";
  const std::string with = Write(*forest_, opt, "path");
  const Png png = ParsePng(with);
  EXPECT_EQ(png.width, static_cast<std::uint32_t>(ExpectedWidth(40, 4)));
  EXPECT_NE(with, without);  // the path (and its legend entry) changed the pixels
  // A single point is no path: nothing is drawn for it.
  opt.path = {{0, 0, 10}};
  EXPECT_EQ(Write(*forest_, opt, "one_point"), without);
}

TEST_F(TopdownTest, UnwritablePathThrowsNamingTheFile) {
  const std::string bad = testing::TempDir() + "no_such_dir_sylva/map.png";
  try {
    WriteTopdownPng(*forest_, TopdownOptions{}, bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(ClassColourTest, EveryClassHasItsOwnColour) {
  std::set<std::tuple<double, double, double>> seen;
  for (int i = 0; i < kNumSemanticClasses; ++i) {
    const Eigen::Vector3d c = ClassColour(static_cast<SemanticClass>(i));
    EXPECT_GE(c.minCoeff(), 0.0) << i;
    EXPECT_LE(c.maxCoeff(), 1.0) << i;
    EXPECT_TRUE(seen.insert({c.x(), c.y(), c.z()}).second) << "class " << i << " shares a colour";
  }
  // Canopy is green-dominant, trunks brown (red > green > blue).
  const Eigen::Vector3d canopy = ClassColour(SemanticClass::kCanopy);
  EXPECT_GT(canopy.y(), canopy.x());
  const Eigen::Vector3d trunk = ClassColour(SemanticClass::kTrunk);
  EXPECT_GT(trunk.x(), trunk.y());
  EXPECT_GT(trunk.y(), trunk.z());
}

}  // namespace
}  // namespace sylva::scenes
