// Tests of scenes/terrain_generator.cpp: grid layout, the centre at height 0, the slope plane and
// the relief, and determinism.

#include "scenes/terrain_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sylva::scenes {
namespace {

StandConfig Config(double slope_pct, double relief_m) {
  StandConfig c;
  c.slope_pct = slope_pct;
  c.relief_m = relief_m;
  return c;
}

double Range(const Terrain& t) { return t.MaxHeight() - t.MinHeight(); }

// Mean slope magnitude |grad h| over interior cell centres (central differences stay inside).
double MeanSlope(const Terrain& t) {
  double sum = 0;
  int n = 0;
  for (int iy = 2; iy + 2 < t.ny; ++iy) {
    for (int ix = 2; ix + 2 < t.nx; ++ix) {
      const Eigen::Vector3d nrm = t.Normal(t.x0 + ix * t.dx, t.y0 + iy * t.dy);
      sum += std::hypot(nrm.x(), nrm.y()) / nrm.z();
      ++n;
    }
  }
  return sum / n;
}

TEST(GenerateTerrainTest, GridCoversTheForestAtTheRequestedResolution) {
  const Terrain t = GenerateTerrain(StandConfig{}, 40, 60, random::Rng(1, "terrain"));
  EXPECT_EQ(t.nx, 41);
  EXPECT_EQ(t.ny, 61);
  EXPECT_DOUBLE_EQ(t.dx, 1.0);
  EXPECT_DOUBLE_EQ(t.x0, -20.0);
  EXPECT_DOUBLE_EQ(t.y0, -30.0);
  EXPECT_EQ(t.heights.size(), 41u * 61u);

  // 45 m at 2 m: ceil(22.5) = 23 cells, stretched to 45/23 m so the grid ends on the edge.
  StandConfig coarse;
  coarse.terrain_resolution_m = 2.0;
  const Terrain c = GenerateTerrain(coarse, 45, 30, random::Rng(1, "terrain"));
  EXPECT_EQ(c.nx, 24);
  EXPECT_EQ(c.ny, 16);
  EXPECT_NEAR(c.size_x(), 45.0, 1e-12);  // rounding of 23 * (45/23)
  EXPECT_NEAR(c.size_y(), 30.0, 1e-12);
  EXPECT_LE(c.dx, 2.0);
}

TEST(GenerateTerrainTest, CentreIsAtHeightZero) {
  for (std::uint64_t seed : {1, 2, 3}) {
    // 40 x 60 m at 1 m: the centre is a vertex, so its height is the reference itself
    // (1e-12 allows rounding in the subtraction of ~5 m values).
    const Terrain t = GenerateTerrain(Config(8, 3), 40, 60, random::Rng(seed, "terrain"));
    EXPECT_NEAR(t.heights[30 * t.nx + 20], 0.0, 1e-12) << "seed " << seed;
    EXPECT_NEAR(t.Height(0, 0), 0.0, 1e-12) << "seed " << seed;
    // 41 m: the centre falls mid-cell; bilinear interpolation differs from the surface by at
    // most (dx^2 + dy^2)/8 * max|h''| = 0.25 * sum(A k^2) ~ 0.25 * 0.77 m (relief 3 m, 60 m
    // wavelength, 4 octaves), so 0.2 m bounds it.
    const Terrain odd = GenerateTerrain(Config(8, 3), 41, 41, random::Rng(seed, "terrain"));
    EXPECT_LT(std::abs(odd.Height(0, 0)), 0.2) << "seed " << seed;
  }
}

TEST(GenerateTerrainTest, NoSlopeAndNoReliefIsFlat) {
  const Terrain t = GenerateTerrain(Config(0, 0), 40, 40, random::Rng(1, "terrain"));
  EXPECT_EQ(t.MinHeight(), 0.0);
  EXPECT_EQ(t.MaxHeight(), 0.0);
}

TEST(GenerateTerrainTest, SlopeTiltsThePlaneByTheRequestedPercent) {
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    const Terrain flat = GenerateTerrain(Config(0, 0), 60, 60, random::Rng(seed, "terrain"));
    const Terrain tilted = GenerateTerrain(Config(10, 0), 60, 60, random::Rng(seed, "terrain"));
    EXPECT_GT(Range(tilted), Range(flat)) << "seed " << seed;
    // A 10 % plane over 60 m: the range is 0.1 * 60 * (|cos a| + |sin a|), in [6, 8.49] m
    // whatever its direction a (1e-9 for rounding).
    EXPECT_GE(Range(tilted), 6.0 - 1e-9) << "seed " << seed;
    EXPECT_LE(Range(tilted), 6.0 * std::sqrt(2.0) + 1e-9) << "seed " << seed;
    // Central differences are exact on a plane: every interior gradient is 0.10.
    EXPECT_NEAR(MeanSlope(tilted), 0.10, 1e-9) << "seed " << seed;
  }
}

TEST(GenerateTerrainTest, SlopeAndReliefScaleLinearly) {
  // The random draws do not depend on slope or relief values, so doubling either doubles the
  // heights exactly (up to rounding: 1e-12 m).
  const Terrain s1 = GenerateTerrain(Config(5, 0), 40, 40, random::Rng(2, "terrain"));
  const Terrain s2 = GenerateTerrain(Config(10, 0), 40, 40, random::Rng(2, "terrain"));
  const Terrain r1 = GenerateTerrain(Config(0, 1.5), 40, 40, random::Rng(2, "terrain"));
  const Terrain r2 = GenerateTerrain(Config(0, 3.0), 40, 40, random::Rng(2, "terrain"));
  const Terrain both = GenerateTerrain(Config(5, 1.5), 40, 40, random::Rng(2, "terrain"));
  for (std::size_t i = 0; i < s1.heights.size(); ++i) {
    ASSERT_NEAR(s2.heights[i], 2 * s1.heights[i], 1e-12) << i;
    ASSERT_NEAR(r2.heights[i], 2 * r1.heights[i], 1e-12) << i;
    ASSERT_NEAR(both.heights[i], s1.heights[i] + r1.heights[i], 1e-12) << i;  // plane + relief
  }
}

TEST(GenerateTerrainTest, ReliefIsBoundedByItsAmplitudes) {
  // Relief: 4 octaves x 3 sinusoids with amplitudes relief/3 * (1, 1/2, 1/4, 1/8), so
  // |h| <= 1.875 * relief around the plane and the range is at most 3.75 * relief.
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const Terrain t = GenerateTerrain(Config(0, 2.5), 60, 60, random::Rng(seed, "terrain"));
    EXPECT_GT(Range(t), 0.1) << "seed " << seed;  // not flat
    EXPECT_LE(Range(t), 3.75 * 2.5) << "seed " << seed;
    EXPECT_GT(MeanSlope(t), 0.0) << "seed " << seed;
  }
}

TEST(GenerateTerrainTest, FinerResolutionSamplesTheSameSurface) {
  // Vertices of the 1 m grid are every other vertex of the 0.5 m grid: same heights.
  StandConfig fine;
  fine.terrain_resolution_m = 0.5;
  const Terrain a = GenerateTerrain(StandConfig{}, 30, 20, random::Rng(3, "terrain"));
  const Terrain b = GenerateTerrain(fine, 30, 20, random::Rng(3, "terrain"));
  ASSERT_EQ(b.nx, 2 * a.nx - 1);
  for (int iy = 0; iy < a.ny; ++iy) {
    for (int ix = 0; ix < a.nx; ++ix) {
      ASSERT_NEAR(a.heights[iy * a.nx + ix], b.heights[2 * iy * b.nx + 2 * ix], 1e-12)
          << ix << "," << iy;
    }
  }
}

TEST(GenerateTerrainTest, SameStreamGivesTheSameTerrainAndOthersDiffer) {
  const Terrain a = GenerateTerrain(StandConfig{}, 40, 40, random::Rng(5, "terrain"));
  const Terrain b = GenerateTerrain(StandConfig{}, 40, 40, random::Rng(5, "terrain"));
  const Terrain c = GenerateTerrain(StandConfig{}, 40, 40, random::Rng(6, "terrain"));
  EXPECT_EQ(a.heights, b.heights);
  int same = 0;
  for (std::size_t i = 0; i < a.heights.size(); ++i) {
    same += a.heights[i] == c.heights[i];
  }
  EXPECT_LE(same, 1);  // only the centre vertex (0 in both) may coincide
}

}  // namespace
}  // namespace sylva::scenes
