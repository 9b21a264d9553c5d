// Tests of scenes/stand.cpp: the built-in stand types and species templates.

#include "scenes/stand.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "scenes/generator.hpp"
#include "scenes/materials.hpp"
#include "scenes/tree_builder.hpp"

namespace sylva::scenes {
namespace {

bool HasMaterial(const std::string& name) {
  const auto& lib = MaterialLibrary();
  return std::any_of(lib.begin(), lib.end(), [&](const Material& m) { return m.name == name; });
}

TEST(StandTypesTest, ListsTheFiveTypesInAStableOrder) {
  const std::vector<std::string> expected = {"pine_plantation", "mixed_broadleaf",
                                             "dense_understory", "sparse_burned", "clearing_edge"};
  EXPECT_EQ(StandTypes(), expected);
}

TEST(StandPresetTest, EveryPresetIsValidAndNamesItsType) {
  for (const std::string& type : StandTypes()) {
    const StandConfig c = StandPreset(type);
    EXPECT_EQ(c.type, type);
    EXPECT_EQ(ValidateStand(c), "") << type;
    for (const SpeciesShare& s : c.species) {
      EXPECT_NO_THROW(SpeciesTemplate(s.species)) << type << ": " << s.species;
    }
    EXPECT_TRUE(HasMaterial(c.ground_material)) << type << ": " << c.ground_material;
  }
}

TEST(StandPresetTest, UnknownTypeThrowsListingTheKnownTypes) {
  try {
    StandPreset("tundra");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tundra"), std::string::npos) << msg;
    for (const std::string& type : StandTypes()) {
      EXPECT_NE(msg.find(type), std::string::npos) << "missing '" << type << "' in: " << msg;
    }
  }
  EXPECT_THROW(StandPreset(""), std::invalid_argument);
  EXPECT_THROW(StandPreset("Mixed_Broadleaf"), std::invalid_argument);  // names are exact
}

TEST(StandPresetTest, PresetsDescribeTheirStands) {
  // mixed_broadleaf is the declared default of StandConfig.
  const StandConfig def, mixed = StandPreset("mixed_broadleaf");
  EXPECT_EQ(mixed.stems_per_ha, def.stems_per_ha);
  EXPECT_EQ(mixed.dbh_mean_cm, def.dbh_mean_cm);
  EXPECT_EQ(mixed.species.size(), def.species.size());

  const StandConfig pine = StandPreset("pine_plantation");
  EXPECT_EQ(pine.layout, Layout::kRows);
  ASSERT_EQ(pine.species.size(), 1u);
  EXPECT_EQ(pine.species[0].species, "maritime_pine");
  EXPECT_EQ(pine.ground_material, "needle_litter");

  const StandConfig burned = StandPreset("sparse_burned");
  EXPECT_EQ(burned.ground_material, "ash");
  EXPECT_GT(burned.dead_fraction, 0.5);                // mostly snags
  EXPECT_LT(burned.stems_per_ha, mixed.stems_per_ha);  // sparse
  EXPECT_GT(burned.logs_per_ha, mixed.logs_per_ha);    // fallen wood

  const StandConfig dense = StandPreset("dense_understory");
  EXPECT_GT(dense.shrubs_per_ha, 5 * mixed.shrubs_per_ha);
  EXPECT_GT(dense.shrub_height_max_m, mixed.shrub_height_max_m);

  const StandConfig edge = StandPreset("clearing_edge");
  EXPECT_GT(edge.stand_fraction, 0.0);
  EXPECT_LT(edge.stand_fraction, 1.0);  // leaves open ground
  EXPECT_GT(edge.open_grass_tufts_per_ha, edge.grass_tufts_per_ha);
}

TEST(SpeciesTemplateTest, EveryTemplateIsConsistent) {
  EXPECT_EQ(SpeciesNames().size(), 5u);
  for (const std::string& name : SpeciesNames()) {
    const Species s = SpeciesTemplate(name);
    EXPECT_EQ(s.name, name);
    EXPECT_TRUE(HasMaterial(s.bark_material)) << name << ": " << s.bark_material;
    EXPECT_TRUE(HasMaterial(s.foliage_material)) << name << ": " << s.foliage_material;
    EXPECT_LE(s.clumps_min, s.clumps_max) << name;
    EXPECT_GT(s.clumps_min, 1) << name;  // a crown is several clumps
    EXPECT_GT(s.crown_ratio, 0.0) << name;
    EXPECT_LT(s.crown_ratio, 1.0) << name;
    // Plausible mature heights (1.3 + a) for these species: 15 to 45 m.
    EXPECT_GT(AllometricHeight(s, 1000), 15.0) << name;
    EXPECT_LT(AllometricHeight(s, 1000), 45.0) << name;
  }
  EXPECT_EQ(SpeciesTemplate("maritime_pine").crown_shape, CrownShape::kConical);
  EXPECT_EQ(SpeciesTemplate("oak").crown_shape, CrownShape::kEllipsoidal);
  // Eucalyptus is the tallest at the same DBH, birch the most slender crown.
  EXPECT_GT(AllometricHeight(SpeciesTemplate("eucalyptus"), 40),
            AllometricHeight(SpeciesTemplate("oak"), 40));
  EXPECT_LT(SpeciesTemplate("birch").crown_radius_b_m, SpeciesTemplate("oak").crown_radius_b_m);
}

TEST(SpeciesTemplateTest, UnknownSpeciesThrowsListingTheKnownOnes) {
  try {
    SpeciesTemplate("spruce");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("spruce"), std::string::npos) << msg;
    for (const std::string& name : SpeciesNames()) {
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace sylva::scenes
