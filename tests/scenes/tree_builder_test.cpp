// Tests of scenes/tree_builder.cpp: allometry, trunk taper, and the geometry of live trees
// (ellipsoidal and conical crowns) and dead snags.

#include "scenes/tree_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "scenes/materials.hpp"

namespace sylva::scenes {
namespace {

// Rounding tolerance for positions built from a few products of ~20 m values.
constexpr double kPosTol = 1e-9;

Forest EmptyForest() {
  Forest f;
  f.materials = MaterialLibrary();
  return f;
}

// Ends of a cylinder/capsule part along its local z axis (without caps).
std::pair<Eigen::Vector3d, Eigen::Vector3d> Ends(const Part& p) {
  const Eigen::Vector3d half = p.quat * Eigen::Vector3d(0, 0, p.size.y());
  return {p.pos - half, p.pos + half};
}

int CountShape(const Object& o, Shape s) {
  int n = 0;
  for (const Part& p : o.parts) {
    n += p.shape == s;
  }
  return n;
}

struct Built {
  Forest forest;
  Species species;
  TreeSpec spec;
  std::uint32_t next_id;
};

Built Build(const std::string& species, double dbh_m, double height_m, bool dead,
            std::uint64_t seed, bool charred = false) {
  Built b{EmptyForest(), SpeciesTemplate(species), {}, 7};
  b.spec.species = &b.species;
  b.spec.base = {3.0, -4.0, 1.25};
  b.spec.dbh_m = dbh_m;
  b.spec.height_m = height_m;
  b.spec.dead = dead;
  b.spec.charred = charred;
  random::Rng rng(seed, "tree_builder_test");
  BuildTree(b.spec, &rng, &b.next_id, &b.forest);
  b.spec.species = nullptr;  // `species` moves with the struct; the spec is only kept as data
  return b;
}

// Checks the trunk: stacked cylinders from 0.3 m below the base to `top_h`, tapering upward.
void ExpectTaperedTrunk(const Object& trunk, const Eigen::Vector3d& base, double top_h,
                        std::uint16_t bark) {
  ASSERT_GE(trunk.parts.size(), 3u);
  ASSERT_LE(trunk.parts.size(), 8u);
  EXPECT_EQ(static_cast<int>(trunk.parts.size()),
            std::clamp(static_cast<int>(std::lround(top_h / 2.5)), 3, 8));
  EXPECT_NEAR(Ends(trunk.parts.front()).first.z(), base.z() - 0.3, kPosTol);
  EXPECT_NEAR(Ends(trunk.parts.back()).second.z(), base.z() + top_h, kPosTol);
  for (std::size_t i = 0; i < trunk.parts.size(); ++i) {
    const Part& p = trunk.parts[i];
    EXPECT_EQ(p.shape, Shape::kCylinder) << i;
    EXPECT_EQ(p.material, bark) << i;
    // The stem leans by at most atan(0.04) from vertical.
    EXPECT_GE((p.quat * Eigen::Vector3d::UnitZ()).z(), 1 / std::hypot(1.0, 0.04) - 1e-12) << i;
    if (i + 1 < trunk.parts.size()) {
      EXPECT_LT((Ends(p).second - Ends(trunk.parts[i + 1]).first).norm(), kPosTol)
          << "gap above " << i;
      EXPECT_LE(trunk.parts[i + 1].size.x(), p.size.x()) << "radius grows above segment " << i;
    }
  }
  EXPECT_LT(trunk.parts.back().size.x(), 0.8 * trunk.parts.front().size.x());  // visible taper
}

TEST(AllometricHeightTest, FollowsChapmanRichards) {
  const Species oak = SpeciesTemplate("oak");
  EXPECT_DOUBLE_EQ(AllometricHeight(oak, 0), 1.3);  // breast height at zero diameter
  // 1.3 + 26 * (1 - exp(-0.04 * 28))^1.2, computed independently: 17.4863 m.
  EXPECT_NEAR(AllometricHeight(oak, 28), 17.486346564970127, 1e-9);
  EXPECT_NEAR(AllometricHeight(oak, 1e4), 1.3 + 26, 1e-9);  // asymptote 1.3 + a
  double last = 0;
  for (double d = 1; d < 120; d += 1) {
    const double h = AllometricHeight(oak, d);
    ASSERT_GT(h, last) << d;
    last = h;
  }
}

TEST(TrunkRadiusTest, ButtSwellThenTaperToTheTop) {
  const Species pine = SpeciesTemplate("maritime_pine");     // taper exponent 1: linear taper
  EXPECT_DOUBLE_EQ(TrunkRadius(pine, 0.30, 20, 1.3), 0.15);  // half the DBH at 1.3 m
  EXPECT_DOUBLE_EQ(TrunkRadius(pine, 0.30, 20, 0.0), 0.15 * 1.12);   // 12 % butt swell
  EXPECT_DOUBLE_EQ(TrunkRadius(pine, 0.30, 20, -0.3), 0.15 * 1.12);  // below ground: as at 0
  EXPECT_NEAR(TrunkRadius(pine, 0.30, 20, 10.65), 0.075, 1e-12);     // halfway up: half
  EXPECT_DOUBLE_EQ(TrunkRadius(pine, 0.30, 20, 20), 0.025);          // the 2.5 cm floor
  const Species oak = SpeciesTemplate("oak");  // exponent 0.9: 0.2 * 0.5^0.9 halfway
  EXPECT_NEAR(TrunkRadius(oak, 0.40, 22, 11.65), 0.10717734625362932, 1e-12);
  double last = 1e9;
  for (double h = 0; h <= 22; h += 0.05) {
    const double r = TrunkRadius(oak, 0.40, 22, h);
    ASSERT_LE(r, last) << h;  // never grows upward (continuous at 1.3 m)
    last = r;
  }
}

TEST(BuildTreeTest, BroadleafHasTaperedTrunkAndClumpedCrown) {
  const Built b = Build("oak", 0.40, 22, false, 1);
  const Species& s = b.species;
  const Forest& f = b.forest;
  ASSERT_EQ(f.trees.size(), 1u);
  ASSERT_EQ(f.objects.size(), 2u);
  EXPECT_EQ(b.next_id, 9u);  // ids 7 (trunk) and 8 (crown) used

  const Tree& t = f.trees[0];
  EXPECT_EQ(t.trunk_id, 7u);
  EXPECT_EQ(t.crown_id, 8u);
  EXPECT_EQ(t.species, "oak");
  EXPECT_FALSE(t.dead);
  EXPECT_EQ(t.base, b.spec.base);
  EXPECT_DOUBLE_EQ(t.height_m, 22);
  EXPECT_DOUBLE_EQ(t.dbh_m, 0.40);
  EXPECT_DOUBLE_EQ(t.crown_radius_m, 0.9 + 0.09 * 40);  // a + b * dbh_cm
  EXPECT_DOUBLE_EQ(t.crown_base_m, 22 * (1 - 0.5));     // H * (1 - crown ratio)

  const Object& trunk = f.objects[0];
  EXPECT_EQ(trunk.id, 7u);
  EXPECT_EQ(trunk.cls, SemanticClass::kTrunk);
  EXPECT_EQ(trunk.kind, "trunk");
  EXPECT_EQ(trunk.tree, 0);
  // Broadleaf trunks run halfway (0.55) into the crown.
  ExpectTaperedTrunk(trunk, t.base, t.crown_base_m + 0.55 * (22 - t.crown_base_m),
                     f.MaterialIndex("bark_broadleaf"));

  const Object& crown = f.objects[1];
  EXPECT_EQ(crown.id, 8u);
  EXPECT_EQ(crown.cls, SemanticClass::kCanopy);
  EXPECT_EQ(crown.kind, "crown");
  EXPECT_EQ(crown.tree, 0);
  const int clumps = CountShape(crown, Shape::kEllipsoid);
  EXPECT_GE(clumps, s.clumps_min);
  EXPECT_LE(clumps, s.clumps_max);
  EXPECT_EQ(CountShape(crown, Shape::kCapsule), clumps);  // one branch per clump
  ASSERT_EQ(crown.parts.size(), 2u * clumps);
  for (std::size_t i = 0; i < static_cast<std::size_t>(clumps); ++i) {
    const Part& clump = crown.parts[2 * i];
    const Part& branch = crown.parts[2 * i + 1];
    ASSERT_EQ(clump.shape, Shape::kEllipsoid) << i;
    EXPECT_EQ(clump.material, f.MaterialIndex("foliage_broadleaf")) << i;
    EXPECT_EQ(branch.material, f.MaterialIndex("bark_broadleaf")) << i;
    // The branch ends at its clump's centre, and the clump lies within the live crown's height.
    EXPECT_LT((Ends(branch).second - clump.pos).norm(), kPosTol) << i;
    EXPECT_GE(clump.pos.z() - clump.size.z(), t.base.z() + t.crown_base_m - kPosTol) << i;
    EXPECT_LE(clump.pos.z() + clump.size.z(), t.base.z() + t.height_m + kPosTol) << i;
  }
}

TEST(BuildTreeTest, CrownWidthMatchesTheRecordedCrownRadius) {
  // Clump centres sit within 0.62 rc of the crown axis and clump radii are at most
  // 1.2 * clump_radius_rel * rc (0.456 rc for oak), so the crown reaches at most 1.076 rc; the
  // smallest draws still reach 0.16 rc + 0.304 rc = 0.46 rc. Checked over 200 oaks of random size.
  random::Rng sizes(3, "sizes");
  for (int k = 0; k < 200; ++k) {
    const double dbh = sizes.Uniform(0.1, 0.7);
    const Built b =
        Build("oak", dbh, AllometricHeight(SpeciesTemplate("oak"), 100 * dbh), false, 100 + k);
    const Tree& t = b.forest.trees[0];
    const Eigen::Vector3d axis = b.forest.objects[0].parts[0].quat * Eigen::Vector3d::UnitZ();
    const double h_centre = t.crown_base_m + 0.5 * (t.height_m - t.crown_base_m);
    const Eigen::Vector3d centre = t.base + axis * (h_centre / axis.z());
    double reach = 0;
    for (const Part& p : b.forest.objects[1].parts) {
      if (p.shape != Shape::kEllipsoid) {
        continue;
      }
      reach = std::max(reach, (p.pos - centre).head<2>().norm() + p.size.x());
    }
    ASSERT_LE(reach, 1.076 * t.crown_radius_m + kPosTol) << "tree " << k;
    ASSERT_GE(reach, 0.46 * t.crown_radius_m) << "tree " << k;
  }
}

// Highest point of a tree's geometry above its base (trunk and crown parts).
double GeometricTop(const Forest& f, const Tree& t) {
  double top = -1e9;
  for (const Object& o : f.objects) {
    for (const Part& p : o.parts) {
      top = std::max(top, PartBounds(p).second.z());
    }
  }
  return top - t.base.z();
}

TEST(BuildTreeTest, GeometryNeverRisesAboveTheRecordedHeight) {
  random::Rng sizes(4, "sizes");
  for (const std::string& species : SpeciesNames()) {
    for (int k = 0; k < 50; ++k) {
      const double dbh = sizes.Uniform(0.1, 0.7);
      const double h = AllometricHeight(SpeciesTemplate(species), 100 * dbh);
      const Built b = Build(species, dbh, h, false, 300 + k);
      // 1e-9: rounding of positions; capsule caps of branches stay inside the crown height.
      ASSERT_LE(GeometricTop(b.forest, b.forest.trees[0]), h + 1e-9) << species << " tree " << k;
    }
  }
}

// Every crown has a leader clump whose top is the recorded height (the LiDAR truth for tree
// height), conical and ellipsoidal alike.
TEST(BuildTreeTest, GeometryReachesTheRecordedHeight) {
  random::Rng sizes(4, "sizes");
  for (const std::string& species : SpeciesNames()) {
    for (int k = 0; k < 50; ++k) {
      const double dbh = sizes.Uniform(0.1, 0.7);
      const double h = AllometricHeight(SpeciesTemplate(species), 100 * dbh);
      const Built b = Build(species, dbh, h, false, 300 + k);
      // 0.5 m: about one foliage clump's vertical radius, what a LiDAR top hit may miss.
      EXPECT_GE(GeometricTop(b.forest, b.forest.trees[0]), h - 0.5) << species << " tree " << k;
    }
  }
}

TEST(BuildTreeTest, ConiferHasWhorlsOfBranchesAndAStackedCrown) {
  const Built b = Build("maritime_pine", 0.30, 20, false, 2);
  const Species& s = b.species;
  const Forest& f = b.forest;
  const Tree& t = f.trees[0];
  EXPECT_DOUBLE_EQ(t.crown_base_m, 20 * (1 - 0.38));  // 12.4 m
  ExpectTaperedTrunk(f.objects[0], t.base, 0.95 * 20, f.MaterialIndex("bark_pine"));

  const Object& crown = f.objects[1];
  EXPECT_EQ(crown.cls, SemanticClass::kCanopy);
  // Whorls every 1.4 m from 12.4 m while below H - 1 = 19 m: 12.4, 13.8, ..., 18.0 (5 whorls)
  // of 3 branches.
  EXPECT_EQ(CountShape(crown, Shape::kCapsule), 5 * 3);
  std::set<long> whorls;
  for (const Part& p : crown.parts) {
    if (p.shape != Shape::kCapsule) {
      continue;
    }
    const double h_root = Ends(p).first.z() - t.base.z();
    const double k = (h_root - t.crown_base_m) / s.whorl_spacing_m;
    EXPECT_NEAR(k, std::round(k), 1e-9) << "branch root at " << h_root << " m is not on a whorl";
    whorls.insert(std::lround(k));
    EXPECT_EQ(p.material, f.MaterialIndex("bark_pine"));
  }
  EXPECT_EQ(whorls.size(), 5u);
  const int clumps = CountShape(crown, Shape::kEllipsoid);
  EXPECT_GE(clumps, s.clumps_min);
  EXPECT_LE(clumps, s.clumps_max);
  double top = 0;
  for (const Part& p : crown.parts) {
    if (p.shape != Shape::kEllipsoid) {
      continue;
    }
    EXPECT_EQ(p.material, f.MaterialIndex("foliage_pine"));
    EXPECT_LE(p.pos.z() + p.size.z(), t.base.z() + t.height_m + kPosTol);
    top = std::max(top, p.pos.z() + p.size.z());
  }
  // The leader clump is centred (n - 0.5)/n up the crown, so its top is at least
  // H - 0.5 * crown length / n (it can fall short of the recorded height by that much).
  EXPECT_GE(top, t.base.z() + t.height_m - 0.5 * (t.height_m - t.crown_base_m) / clumps - kPosTol);
}

TEST(BuildTreeTest, DeadTreeIsASnagWithoutCrown) {
  int with_branches = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (bool charred : {false, true}) {
      const Built b = Build("maritime_pine", 0.35, 14, true, seed, charred);
      const Forest& f = b.forest;
      const Tree& t = f.trees[0];
      EXPECT_TRUE(t.dead);
      EXPECT_EQ(t.crown_id, 0u);
      EXPECT_EQ(t.crown_radius_m, 0.0);
      EXPECT_EQ(t.crown_base_m, t.height_m);
      const std::uint16_t wood = f.MaterialIndex(charred ? "charred_wood" : "dead_wood");
      const Object& snag = f.objects[0];
      EXPECT_EQ(snag.cls, SemanticClass::kTrunk);
      EXPECT_EQ(snag.kind, "snag");
      ExpectTaperedTrunk(snag, t.base, t.height_m, wood);  // a snag's stem runs to its top
      // Zero to four short bare branches, as a fuel object of the tree; none when there are none.
      EXPECT_EQ(b.next_id, 7u + f.objects.size());
      if (f.objects.size() == 2) {
        ++with_branches;
        const Object& bare = f.objects[1];
        EXPECT_EQ(bare.cls, SemanticClass::kFuel);
        EXPECT_EQ(bare.kind, "dead_branches");
        EXPECT_EQ(bare.tree, 0);
        EXPECT_LE(bare.parts.size(), 4u);
        for (const Part& p : bare.parts) {
          EXPECT_EQ(p.shape, Shape::kCapsule);
          EXPECT_EQ(p.material, wood);
          const double h_root = Ends(p).first.z() - t.base.z();
          EXPECT_GE(h_root, 0.45 * t.height_m - kPosTol);
          EXPECT_LE(h_root, 0.95 * t.height_m + kPosTol);
        }
      } else {
        EXPECT_EQ(f.objects.size(), 1u);
      }
    }
  }
  EXPECT_GT(with_branches, 10);  // P(no branches) = 1/5 per tree: about 32 of 40 have some
}

TEST(BuildTreeTest, SameStreamGivesTheSameTree) {
  const Built a = Build("birch", 0.25, 18, false, 5), b = Build("birch", 0.25, 18, false, 5);
  const Built c = Build("birch", 0.25, 18, false, 6);
  ASSERT_EQ(a.forest.PartCount(), b.forest.PartCount());
  for (std::size_t o = 0; o < a.forest.objects.size(); ++o) {
    for (std::size_t i = 0; i < a.forest.objects[o].parts.size(); ++i) {
      EXPECT_EQ(a.forest.objects[o].parts[i].pos, b.forest.objects[o].parts[i].pos);
      EXPECT_EQ(a.forest.objects[o].parts[i].size, b.forest.objects[o].parts[i].size);
    }
  }
  EXPECT_NE(a.forest.objects[1].parts[0].pos, c.forest.objects[1].parts[0].pos);
}

}  // namespace
}  // namespace sylva::scenes
