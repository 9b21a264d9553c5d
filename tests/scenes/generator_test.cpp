// Tests of scenes/generator.cpp: stand validation, determinism, the structural invariants of
// every forest, and stand statistics against each built-in stand type's configuration.
//
// Statistics pool four 100 x 100 m forests per stand type from fixed seeds, so they are
// deterministic; tolerances are 4 standard errors of the statistic (a correct generator passes
// for all but ~1 in 16 000 seed sets) unless a comment says otherwise.

#include "scenes/generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "scenes/materials.hpp"
#include "scenes/scene_file.hpp"
#include "scenes/tree_builder.hpp"

namespace sylva::scenes {
namespace {

constexpr double kStatSize = 100;  // m, side of the forests used for statistics
constexpr double kSmallSize = 40;  // m, side of the forests used for structure checks
constexpr std::uint64_t kSeed = 2024;
constexpr int kStatForests = 4;  // forests pooled per statistic (seeds kSeed, kSeed + 1, ...)

// x of the boundary between the open part (x < x_split) and the stand.
double XSplit(const StandConfig& c, double size_x) {
  return size_x / 2 - c.stand_fraction * size_x;
}
double StandHa(const StandConfig& c, double size_x, double size_y) {
  return c.stand_fraction * size_x * size_y / 1e4;
}

// ---------------------------------------------------------------------------------------------
// ValidateStand and GenerateForest's argument checks.

struct BadField {
  const char* field;
  void (*edit)(StandConfig*);
};

TEST(ValidateStandTest, DefaultConfigIsValid) { EXPECT_EQ(ValidateStand(StandConfig{}), ""); }

TEST(ValidateStandTest, NamesTheFieldOfABadValue) {
  const BadField cases[] = {
      {"dbh_mean_cm", [](StandConfig* c) { c->dbh_mean_cm = 90; }},  // above dbh_max_cm (80)
      {"dbh_mean_cm", [](StandConfig* c) { c->dbh_mean_cm = 5; }},   // below dbh_min_cm (8)
      {"dbh_min_cm", [](StandConfig* c) { c->dbh_min_cm = 0; }},
      {"dbh_sd_cm", [](StandConfig* c) { c->dbh_sd_cm = -1; }},
      {"slope_pct", [](StandConfig* c) { c->slope_pct = -2; }},
      {"slope_pct",
       [](StandConfig* c) { c->slope_pct = std::numeric_limits<double>::quiet_NaN(); }},
      {"slope_pct", [](StandConfig* c) { c->slope_pct = 61; }},
      {"stems_per_ha", [](StandConfig* c) { c->stems_per_ha = 6000; }},
      {"species", [](StandConfig* c) { c->species.clear(); }},
      {"species",
       [](StandConfig* c) {
         c->species = {{"spruce", 1}};
       }},
      {"species.fraction", [](StandConfig* c) { c->species[0].fraction = 0; }},
      {"dead_fraction", [](StandConfig* c) { c->dead_fraction = 1.5; }},
      {"min_spacing_m", [](StandConfig* c) { c->min_spacing_m = 0.1; }},
      {"row_spacing_m", [](StandConfig* c) { c->row_spacing_m = 0.5; }},
      {"missing_fraction", [](StandConfig* c) { c->missing_fraction = 1; }},
      {"stand_fraction", [](StandConfig* c) { c->stand_fraction = 0; }},
      {"logs_per_ha", [](StandConfig* c) { c->logs_per_ha = -1; }},
      {"tree_spacing_m", [](StandConfig* c) { c->tree_spacing_m = 0.1; }},
      {"row_jitter_m", [](StandConfig* c) { c->row_jitter_m = -1; }},
      {"stems_per_ha", [](StandConfig* c) { c->stems_per_ha = 3000; }},
      {"shrub_height_max_m", [](StandConfig* c) { c->shrub_height_max_m = 0.2; }},
      {"relief_m", [](StandConfig* c) { c->relief_m = -1; }},
      {"relief_wavelength_m", [](StandConfig* c) { c->relief_wavelength_m = 1; }},
      {"terrain_resolution_m", [](StandConfig* c) { c->terrain_resolution_m = 0.1; }},
      {"ground_material", [](StandConfig* c) { c->ground_material = "lava"; }},
  };
  for (const BadField& bad : cases) {
    StandConfig c;
    bad.edit(&c);
    const std::string msg = ValidateStand(c);
    // The message starts with the field name, then the rule.
    EXPECT_EQ(msg.rfind(std::string(bad.field) + ":", 0), 0u) << bad.field << " -> '" << msg << "'";
    EXPECT_GT(msg.size(), std::string(bad.field).size() + 3) << "no rule given: " << msg;
  }
  StandConfig unknown_species;
  unknown_species.species = {{"spruce", 1}};
  EXPECT_NE(ValidateStand(unknown_species).find("spruce"), std::string::npos);
  // Rows ignore stems_per_ha (the row geometry sets the density).
  StandConfig rows;
  rows.layout = Layout::kRows;
  rows.stems_per_ha = 6000;
  EXPECT_EQ(ValidateStand(rows), "");
}

TEST(GenerateForestTest, RejectsInvalidConfigAndSize) {
  StandConfig bad;
  bad.slope_pct = -1;
  try {
    GenerateForest(bad, 40, 40, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), ValidateStand(bad));
  }
  EXPECT_THROW(GenerateForest(StandConfig{}, 5, 40, 1), std::invalid_argument);
  EXPECT_THROW(GenerateForest(StandConfig{}, 40, 2001, 1), std::invalid_argument);
  EXPECT_NO_THROW(GenerateForest(StandConfig{}, 10, 10, 1));  // the smallest allowed
}

// ---------------------------------------------------------------------------------------------
// Determinism.

TEST(GenerateForestTest, SameSeedGivesAByteIdenticalSceneFile) {
  for (const std::string& type : {std::string("mixed_broadleaf"), std::string("pine_plantation")}) {
    const StandConfig c = StandPreset(type);
    const std::string a = SceneToJson(GenerateForest(c, kSmallSize, kSmallSize, 7));
    const std::string b = SceneToJson(GenerateForest(c, kSmallSize, kSmallSize, 7));
    const std::string other = SceneToJson(GenerateForest(c, kSmallSize, kSmallSize, 8));
    EXPECT_EQ(a, b) << type;
    EXPECT_NE(a, other) << type;
  }
  // Different seeds move the trees, not only some digits.
  const Forest f7 = GenerateForest(StandConfig{}, kSmallSize, kSmallSize, 7);
  const Forest f8 = GenerateForest(StandConfig{}, kSmallSize, kSmallSize, 8);
  ASSERT_FALSE(f7.trees.empty());
  for (const Tree& t : f8.trees) {
    EXPECT_NE(t.base, f7.trees[0].base);
  }
}

TEST(GenerateForestTest, RecordsItsInputs) {
  const StandConfig c = StandPreset("sparse_burned");
  const Forest f = GenerateForest(c, 40, 60, 99);
  EXPECT_EQ(f.stand, "sparse_burned");
  EXPECT_EQ(f.seed, 99u);
  EXPECT_EQ(f.size_x, 40.0);
  EXPECT_EQ(f.size_y, 60.0);
  EXPECT_EQ(f.materials.size(), MaterialLibrary().size());
  EXPECT_EQ(f.materials[f.terrain.material].name, "ash");
  EXPECT_NEAR(f.terrain.size_x(), 40.0, 1e-12);  // rounding of (nx - 1) * dx
  EXPECT_NEAR(f.terrain.size_y(), 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.terrain.x0, -20.0);
}

// ---------------------------------------------------------------------------------------------
// Structural invariants, for every stand type.

class EveryStandTest : public testing::TestWithParam<std::string> {};

TEST_P(EveryStandTest, ObjectsAreWellFormed) {
  const Forest f = GenerateForest(StandPreset(GetParam()), kSmallSize, kSmallSize, kSeed);
  ASSERT_FALSE(f.objects.empty());
  std::uint32_t last_id = 0;
  for (const Object& o : f.objects) {
    ASSERT_GT(o.id, last_id) << "ids must be unique, increasing and > 0";
    last_id = o.id;
    ASSERT_LT(static_cast<int>(o.cls), kNumSemanticClasses) << o.id;
    EXPECT_NE(o.cls, SemanticClass::kGround)
        << o.id << ": the ground is the terrain, not an object";
    ASSERT_FALSE(o.parts.empty()) << o.id;
    for (const Part& p : o.parts) {
      ASSERT_LT(p.material, f.materials.size()) << o.id;
      EXPECT_NEAR(p.quat.norm(), 1.0, 1e-12)
          << o.id;  // unit quaternions (MuJoCo normalises anyway)
      if (p.shape == Shape::kEllipsoid) {
        EXPECT_GT(p.size.minCoeff(), 0.0) << o.id;
      } else {
        EXPECT_GT(p.size.x(), 0.0) << o.id;
        EXPECT_GT(p.size.y(), 0.0) << o.id;
      }
    }
    if (o.tree >= 0) {
      ASSERT_LT(o.tree, static_cast<int>(f.trees.size())) << o.id;
    } else {
      EXPECT_TRUE(o.kind == "shrub" || o.kind == "grass" || o.kind == "log" || o.kind == "rock")
          << o.kind;
    }
  }
  EXPECT_EQ(f.FindObject(f.objects.back().id), &f.objects.back());
}

TEST_P(EveryStandTest, TreesReferToTheirTrunkAndCrown) {
  const Forest f = GenerateForest(StandPreset(GetParam()), kSmallSize, kSmallSize, kSeed);
  ASSERT_FALSE(f.trees.empty());
  for (std::size_t i = 0; i < f.trees.size(); ++i) {
    const Tree& t = f.trees[i];
    const Object* trunk = f.FindObject(t.trunk_id);
    ASSERT_NE(trunk, nullptr) << "tree " << i;
    EXPECT_EQ(trunk->cls, SemanticClass::kTrunk) << "tree " << i;
    EXPECT_EQ(trunk->tree, static_cast<int>(i));
    EXPECT_EQ(trunk->kind, t.dead ? "snag" : "trunk");
    // Trunks: stacked cylinders tapering upward.
    double last_r = 1e9;
    for (const Part& p : trunk->parts) {
      ASSERT_EQ(p.shape, Shape::kCylinder) << "tree " << i;
      EXPECT_LE(p.size.x(), last_r) << "tree " << i << ": radius grows upward";
      last_r = p.size.x();
    }
    EXPECT_LT(trunk->parts.back().size.x(), trunk->parts.front().size.x()) << "tree " << i;
    EXPECT_GT(trunk->parts.back().pos.z(), trunk->parts.front().pos.z()) << "tree " << i;
    if (t.dead) {
      EXPECT_EQ(t.crown_id, 0u) << "tree " << i;
      continue;
    }
    const Object* crown = f.FindObject(t.crown_id);
    ASSERT_NE(crown, nullptr) << "tree " << i;
    EXPECT_EQ(crown->cls, SemanticClass::kCanopy) << "tree " << i;
    EXPECT_EQ(crown->tree, static_cast<int>(i));
    int clumps = 0, branches = 0;
    for (const Part& p : crown->parts) {
      clumps += p.shape == Shape::kEllipsoid;
      branches += p.shape == Shape::kCapsule;
    }
    EXPECT_GT(clumps, 1) << "tree " << i;
    EXPECT_GE(branches, 1) << "tree " << i;
    EXPECT_EQ(clumps + branches, static_cast<int>(crown->parts.size())) << "no cylinders in crowns";
  }
}

TEST_P(EveryStandTest, TreesStandOnTheTerrainInsideTheStand) {
  const StandConfig c = StandPreset(GetParam());
  const Forest f = GenerateForest(c, kSmallSize, kSmallSize, kSeed);
  const double x_split = XSplit(c, kSmallSize);
  for (const Tree& t : f.trees) {
    EXPECT_EQ(t.base.z(), f.terrain.Height(t.base.x(), t.base.y()));
    EXPECT_GE(t.base.x(), x_split);
    EXPECT_LE(t.base.x(), kSmallSize / 2);
    EXPECT_LE(std::abs(t.base.y()), kSmallSize / 2);
    EXPECT_GE(t.dbh_m * 100, c.dbh_min_cm);
    EXPECT_LE(t.dbh_m * 100, c.dbh_max_cm);
    EXPECT_GE(t.height_m, t.dead ? 0.55 * 3.0 : 3.0);  // live trees are at least 3 m
  }
  if (c.layout == Layout::kRandom) {  // hard-core process: no two stems closer than min spacing
    for (std::size_t i = 0; i < f.trees.size(); ++i) {
      for (std::size_t j = i + 1; j < f.trees.size(); ++j) {
        ASSERT_GE((f.trees[i].base - f.trees[j].base).head<2>().norm(), c.min_spacing_m)
            << i << ", " << j;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(StandTypes, EveryStandTest, testing::ValuesIn(StandTypes()),
                         [](const auto& info) { return info.param; });

// ---------------------------------------------------------------------------------------------
// Stand statistics against the configuration, 100 x 100 m, for every stand type.

// Mean of a normal(mean, sd) truncated to [lo, hi] (what TruncatedNormal draws).
double TruncatedMean(double mean, double sd, double lo, double hi) {
  auto pdf = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); };
  auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double a = (lo - mean) / sd, b = (hi - mean) / sd;
  return mean + sd * (pdf(a) - pdf(b)) / (cdf(b) - cdf(a));
}

class StandStatisticsTest : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    config_ = StandPreset(GetParam());
    for (int k = 0; k < kStatForests; ++k) {
      forests_.push_back(GenerateForest(config_, kStatSize, kStatSize, kSeed + k));
      trees_.insert(trees_.end(), forests_.back().trees.begin(), forests_.back().trees.end());
    }
  }
  StandConfig config_;
  std::vector<Forest> forests_;
  std::vector<Tree> trees_;  // of all forests
};

TEST_P(StandStatisticsTest, StemDensityMatchesTheConfiguration) {
  const double ha = StandHa(config_, kStatSize, kStatSize);
  if (config_.layout == Layout::kRandom) {
    // The hard-core process places exactly round(stems_per_ha * ha) stems: at <= 500 /ha and
    // 1.8 m spacing the discs cover ~13 % of the ground, far from jamming (~55 %).
    for (const Forest& f : forests_) {
      EXPECT_EQ(static_cast<double>(f.trees.size()), std::round(config_.stems_per_ha * ha))
          << f.seed;
    }
    return;
  }
  // Rows: 1e4 / (row_spacing * tree_spacing) planting positions per ha, missing_fraction empty.
  const double expected_per_ha =
      1e4 / (config_.row_spacing_m * config_.tree_spacing_m) * (1 - config_.missing_fraction);
  // Counted in a half-open window whose sides are multiples of both spacings (84 m = 21 x 4 m =
  // 28 x 3 m): it holds exactly 588 positions whatever the lattice offset, which a count over
  // the whole stand does not (one row or column more or less: +-7 %).
  ASSERT_EQ(config_.row_angle_deg, 0.0) << "the window below assumes rows along x";
  const double w = 84;
  int n = 0;
  for (const Tree& t : trees_) {
    n += t.base.x() >= -w / 2 && t.base.x() < w / 2 && t.base.y() >= -w / 2 && t.base.y() < w / 2;
  }
  const double positions = kStatForests * w * w / (config_.row_spacing_m * config_.tree_spacing_m);
  const double p = config_.missing_fraction;
  // Binomial sd sqrt(4 * 588 * 0.08 * 0.92) = 13 trees; jitter (0.25 m) moves a few boundary
  // trees in or out per forest. 4 binomial sd + 4 trees per forest: 69 trees, 3.2 % (ignoring
  // missing_fraction would be +8.7 %).
  const double tol = 4 * std::sqrt(positions * p * (1 - p)) + 4 * kStatForests;
  EXPECT_NEAR(n, kStatForests * expected_per_ha * w * w / 1e4, tol);
  // The whole stand of each forest, allowing one extra row and column: within 10 %.
  for (const Forest& f : forests_) {
    EXPECT_NEAR(f.trees.size() / ha, expected_per_ha, 0.10 * expected_per_ha) << f.seed;
  }
}

TEST_P(StandStatisticsTest, MeanDbhMatchesTheConfiguration) {
  const auto& trees = trees_;
  double sum = 0;
  for (const Tree& t : trees) {
    sum += 100 * t.dbh_m;
  }
  const double mean = sum / trees.size();
  const StandConfig& c = config_;
  // DBH is normal(dbh_mean_cm, dbh_sd_cm) truncated to [dbh_min_cm, dbh_max_cm]; truncation
  // shifts the mean by at most 0.31 cm for the presets.
  const double expected = TruncatedMean(c.dbh_mean_cm, c.dbh_sd_cm, c.dbh_min_cm, c.dbh_max_cm);
  EXPECT_NEAR(expected, c.dbh_mean_cm, 0.35);
  EXPECT_NEAR(mean, expected, 4 * c.dbh_sd_cm / std::sqrt(trees.size()))
      << "n = " << trees.size() << ", configured " << c.dbh_mean_cm << " cm";
}

TEST_P(StandStatisticsTest, HeightsFollowTheAllometry) {
  double live_sum = 0, dead_sum = 0;
  int live = 0, dead = 0;
  for (const Tree& t : trees_) {
    const double ratio = t.height_m / AllometricHeight(SpeciesTemplate(t.species), 100 * t.dbh_m);
    (t.dead ? dead_sum : live_sum) += ratio;
    (t.dead ? dead : live) += 1;
  }
  ASSERT_GT(live, 20);
  // Live: H = allometric * (1 + N(0, 0.06)): mean ratio 1, standard error 0.06 / sqrt(n).
  EXPECT_NEAR(live_sum / live, 1.0, 4 * 0.06 / std::sqrt(live)) << live << " live trees";
  // Dead: tops broken at U(0.55, 0.95): mean ratio 0.75, sd ~sqrt(0.115^2 + 0.045^2) = 0.125.
  if (dead >= 10) {
    EXPECT_NEAR(dead_sum / dead, 0.75, 4 * 0.125 / std::sqrt(dead)) << dead << " dead";
  }
}

TEST_P(StandStatisticsTest, DeadFractionAndSpeciesSharesMatchTheConfiguration) {
  const double n = trees_.size();
  int dead = 0;
  std::map<std::string, int> count;
  for (const Tree& t : trees_) {
    dead += t.dead, ++count[t.species];
  }
  const double p = config_.dead_fraction;
  EXPECT_NEAR(dead / n, p, 4 * std::sqrt(p * (1 - p) / n)) << dead << " of " << n;

  double total = 0;
  for (const SpeciesShare& s : config_.species) {
    total += s.fraction;
  }
  for (const SpeciesShare& s : config_.species) {
    const double q = s.fraction / total;
    EXPECT_NEAR(count[s.species] / n, q, 4 * std::sqrt(q * (1 - q) / n) + 1e-12) << s.species;
  }
  EXPECT_EQ(count.size(), config_.species.size());  // no species from elsewhere
}

TEST_P(StandStatisticsTest, UnderstoryCountsMatchTheConfiguration) {
  // Understory counts are round(per_ha * ha) in the stand, plus the open part's own densities.
  const StandConfig& c = config_;
  const double stand_ha = StandHa(c, kStatSize, kStatSize),
               open_ha = kStatSize * kStatSize / 1e4 - stand_ha;
  std::map<std::string, int> kinds;
  for (const Object& o : forests_.front().objects) {
    ++kinds[o.kind];
  }
  auto round = [](double v) { return static_cast<int>(std::lround(v)); };
  EXPECT_EQ(kinds["shrub"],
            round(c.shrubs_per_ha * stand_ha) + round(0.2 * c.shrubs_per_ha * open_ha));
  EXPECT_EQ(kinds["grass"],
            round(c.grass_tufts_per_ha * stand_ha) + round(c.open_grass_tufts_per_ha * open_ha));
  EXPECT_EQ(kinds["log"], round(c.logs_per_ha * stand_ha));
  EXPECT_EQ(kinds["rock"], round(c.rocks_per_ha * stand_ha) + round(c.rocks_per_ha * open_ha));
}

INSTANTIATE_TEST_SUITE_P(StandTypes, StandStatisticsTest, testing::ValuesIn(StandTypes()),
                         [](const auto& info) { return info.param; });

TEST(StandStatisticsTest, SparseBurnedIsMostlyCharredSnags) {
  const StandConfig c = StandPreset("sparse_burned");
  const Forest f = GenerateForest(c, kStatSize, kStatSize, kSeed);
  // Most stems are snags (the fraction itself: StandStatisticsTest.DeadFraction...).
  int dead = 0;
  for (const Tree& t : f.trees) {
    dead += t.dead;
  }
  EXPECT_GT(dead, 0.5 * f.trees.size());
  const std::uint16_t charred = f.MaterialIndex("charred_wood");
  for (const Tree& t : f.trees) {
    if (!t.dead) {
      continue;
    }
    EXPECT_EQ(f.FindObject(t.trunk_id)->parts[0].material, charred);
  }
  for (const Object& o : f.objects) {
    if (o.kind == "log") {
      EXPECT_EQ(o.parts[0].material, charred);
    }
  }
}

TEST(StandStatisticsTest, ClearingEdgeHasNoTreesInItsOpenPart) {
  const StandConfig c = StandPreset("clearing_edge");
  const Forest f = GenerateForest(c, kStatSize, kStatSize, kSeed);
  const double x_split = XSplit(c, kStatSize);  // 0 m for stand_fraction 0.5
  ASSERT_FALSE(f.trees.empty());
  for (const Tree& t : f.trees) {
    EXPECT_GE(t.base.x(), x_split);
  }
  // The open part is grassland: grass tufts at open_grass_tufts_per_ha (tufts sit exactly on
  // their sampled point, so the count per side is exact).
  int open_tufts = 0;
  for (const Object& o : f.objects) {
    open_tufts += o.kind == "grass" && o.parts[0].pos.x() < x_split;
  }
  const double open_ha = (x_split + kStatSize / 2) * kStatSize / 1e4;
  EXPECT_EQ(open_tufts, std::lround(c.open_grass_tufts_per_ha * open_ha));
}

TEST(StandStatisticsTest, DenseUnderstoryHasMoreFuelThanMixedBroadleaf) {
  auto fuel_per_ha = [](const std::string& type) {
    const StandConfig c = StandPreset(type);
    const Forest f = GenerateForest(c, kStatSize, kStatSize, kSeed);
    int fuel = 0;
    for (const Object& o : f.objects) {
      fuel += o.cls == SemanticClass::kFuel;
    }
    return fuel / StandHa(c, kStatSize, kStatSize);
  };
  const double dense = fuel_per_ha("dense_understory"), mixed = fuel_per_ha("mixed_broadleaf");
  // Configured: 2200 + 3000 + 60 vs 350 + 1200 + 25 shrubs, tufts and logs per ha (3.3x).
  EXPECT_GT(dense, 3 * mixed) << dense << " vs " << mixed;
}

}  // namespace
}  // namespace sylva::scenes
