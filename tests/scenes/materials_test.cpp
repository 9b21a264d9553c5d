// Tests of scenes/materials.cpp: the material library's names and reflectances.

#include "scenes/materials.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>

namespace sylva::scenes {
namespace {

const Material& Find(const std::string& name) {
  for (const Material& m : MaterialLibrary()) {
    if (m.name == name) {
      return m;
    }
  }
  throw std::out_of_range(name);
}

TEST(MaterialLibraryTest, NamesAreUniqueAndValuesAreReflectances) {
  std::set<std::string> names;
  for (const Material& m : MaterialLibrary()) {
    EXPECT_TRUE(names.insert(m.name).second) << "duplicate " << m.name;
    for (double c : m.rgb) {
      EXPECT_GE(c, 0.0) << m.name;
      EXPECT_LE(c, 1.0) << m.name;
    }
    EXPECT_GE(m.nir, 0.0) << m.name;
    EXPECT_LE(m.nir, 1.0) << m.name;
    EXPECT_GE(m.lidar_903, 0.0) << m.name;
    EXPECT_LE(m.lidar_903, 1.0) << m.name;
  }
  // Materials the generator asks for by name, besides those of species and presets.
  for (const char* name : {"shrub", "grass", "rock", "dead_wood", "charred_wood", "soil"}) {
    EXPECT_EQ(names.count(name), 1u) << name;
  }
}

TEST(MaterialLibraryTest, VegetationIsBrightInNirAndDarkInRed) {
  // The red edge: foliage reflects several times more at ~850 nm than in red (NDVI > 0.5).
  for (const char* name : {"foliage_pine", "foliage_broadleaf", "foliage_eucalyptus", "shrub"}) {
    const Material& m = Find(name);
    const double ndvi = (m.nir - m.rgb[0]) / (m.nir + m.rgb[0]);
    EXPECT_GT(ndvi, 0.5) << name;
    EXPECT_GT(m.rgb[1], m.rgb[0]) << name;  // green
  }
  // Bare ground and wood have no red edge (NDVI < 0.3).
  for (const char* name : {"soil", "litter", "bark_pine", "rock", "ash"}) {
    const Material& m = Find(name);
    EXPECT_LT((m.nir - m.rgb[0]) / (m.nir + m.rgb[0]), 0.3) << name;
  }
  // Ash and charred wood are dark in every band; birch bark is the brightest bark.
  for (const char* name : {"ash", "charred_wood"}) {
    const Material& m = Find(name);
    EXPECT_LT(std::max({m.rgb[0], m.rgb[1], m.rgb[2], m.nir, m.lidar_903}), 0.1) << name;
  }
  EXPECT_GT(Find("bark_birch").lidar_903, Find("bark_pine").lidar_903);
}

}  // namespace
}  // namespace sylva::scenes
