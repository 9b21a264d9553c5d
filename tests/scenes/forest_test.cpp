// Tests of scenes/forest.cpp: class and shape names, the terrain heightfield, object lookup,
// materials by name, QuatFromZAxis and PartBounds.

#include "scenes/forest.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "random/rng.hpp"

namespace sylva::scenes {
namespace {

// 4 x 3 vertices, dx = 2, dy = 1, origin (-3, -1); heights chosen so no two are equal.
Terrain SmallTerrain() {
  Terrain t;
  t.nx = 4, t.ny = 3, t.x0 = -3, t.y0 = -1, t.dx = 2, t.dy = 1;
  t.heights = {0.0,  1.0,  4.0, 2.0,    // iy = 0
               -1.0, 3.0,  0.5, 2.5,    // iy = 1
               5.0,  -2.0, 1.5, 0.25};  // iy = 2
  return t;
}

// Terrain sampling the plane h = 1 + 0.2 x - 0.1 y.
Terrain PlaneTerrain() {
  Terrain t;
  t.nx = 11, t.ny = 9, t.x0 = -5, t.y0 = -4, t.dx = 1, t.dy = 1;
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      t.heights.push_back(1 + 0.2 * (t.x0 + ix) - 0.1 * (t.y0 + iy));
    }
  }
  return t;
}

TEST(ClassNameTest, NamesRoundTripAndUnknownNamesAreRejected) {
  EXPECT_EQ(ClassName(SemanticClass::kGround), "ground");
  EXPECT_EQ(ClassName(SemanticClass::kCanopy), "canopy");
  EXPECT_EQ(ClassName(SemanticClass::kOther), "other");
  for (int i = 0; i < kNumSemanticClasses; ++i) {
    const auto c = static_cast<SemanticClass>(i);
    ASSERT_EQ(ParseClass(ClassName(c)), c) << i;
  }
  EXPECT_FALSE(ParseClass("tree").has_value());
  EXPECT_FALSE(ParseClass("Trunk").has_value());  // case matters: the scene file is exact
  EXPECT_FALSE(ParseClass("").has_value());
}

TEST(ShapeNameTest, NamesRoundTripAndUnknownNamesAreRejected) {
  for (Shape s : {Shape::kCylinder, Shape::kCapsule, Shape::kEllipsoid}) {
    ASSERT_EQ(ParseShape(ShapeName(s)), s);
  }
  EXPECT_EQ(ShapeName(Shape::kCapsule), "capsule");  // MuJoCo's geom type names
  EXPECT_FALSE(ParseShape("box").has_value());
}

TEST(TerrainTest, HeightEqualsVertexValuesAtVertices) {
  const Terrain t = SmallTerrain();
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      EXPECT_DOUBLE_EQ(t.Height(t.x0 + ix * t.dx, t.y0 + iy * t.dy), t.heights[iy * t.nx + ix])
          << "vertex (" << ix << ", " << iy << ")";
    }
  }
}

TEST(TerrainTest, HeightIsBilinearInsideCellsAndClampedOutside) {
  const Terrain t = SmallTerrain();
  // Centre of cell (1, 0): mean of its four corners (1, 4, 3, 0.5).
  EXPECT_DOUBLE_EQ(t.Height(0.0, -0.5), (1.0 + 4.0 + 3.0 + 0.5) / 4);
  // A quarter along x on the edge iy = 1 between -1 and 3: linear.
  EXPECT_DOUBLE_EQ(t.Height(-2.5, 0.0), -1.0 + 0.25 * (3.0 - (-1.0)));
  // Bilinear at (tx, ty) = (0.25, 0.75) in cell (2, 1): corners 0.5, 2.5, 1.5, 0.25.
  const double expected = 0.25 * (0.75 * 0.5 + 0.25 * 2.5) + 0.75 * (0.75 * 1.5 + 0.25 * 0.25);
  EXPECT_DOUBLE_EQ(t.Height(1.5, 0.75), expected);
  // Outside the grid the edge value holds (clamped, not extrapolated).
  EXPECT_DOUBLE_EQ(t.Height(-100, -100), 0.0);
  EXPECT_DOUBLE_EQ(t.Height(100, 100), 0.25);
  EXPECT_DOUBLE_EQ(t.Height(100, 0.0), 2.5);
}

TEST(TerrainTest, ReproducesAPlaneAndItsNormal) {
  const Terrain t = PlaneTerrain();
  // Bilinear interpolation is exact on planes; 1e-12 covers rounding of the grid coordinates.
  for (double x : {-4.3, -1.0, 0.0, 2.71, 4.9}) {
    for (double y : {-3.9, -0.5, 0.0, 1.25, 3.5}) {
      EXPECT_NEAR(t.Height(x, y), 1 + 0.2 * x - 0.1 * y, 1e-12) << x << ", " << y;
    }
  }
  // Interior normal (central differences stay inside the grid): (-0.2, 0.1, 1) normalised.
  const Eigen::Vector3d n_expected = Eigen::Vector3d(-0.2, 0.1, 1).normalized();
  EXPECT_LT((t.Normal(0.3, -0.7) - n_expected).norm(), 1e-12);
  EXPECT_NEAR(t.Normal(0.3, -0.7).norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(t.MinHeight(), 1 + 0.2 * -5 - 0.1 * 4);
  EXPECT_DOUBLE_EQ(t.MaxHeight(), 1 + 0.2 * 5 - 0.1 * -4);
  EXPECT_DOUBLE_EQ(t.size_x(), 10.0);
  EXPECT_DOUBLE_EQ(t.size_y(), 8.0);
}

Object MakeObject(std::uint32_t id, int parts) {
  Object o;
  o.id = id;
  o.cls = SemanticClass::kRock;
  o.parts.resize(parts);
  return o;
}

TEST(ForestTest, PartCountAndFindObject) {
  Forest f;
  EXPECT_EQ(f.FindObject(1), nullptr);
  f.objects = {MakeObject(2, 3), MakeObject(5, 1), MakeObject(9, 4)};
  EXPECT_EQ(f.PartCount(), 8u);
  ASSERT_NE(f.FindObject(5), nullptr);
  EXPECT_EQ(f.FindObject(5)->id, 5u);
  EXPECT_EQ(f.FindObject(9), &f.objects[2]);
  EXPECT_EQ(f.FindObject(2), &f.objects[0]);
  EXPECT_EQ(f.FindObject(0), nullptr);   // the terrain's id is not an object
  EXPECT_EQ(f.FindObject(4), nullptr);   // between ids
  EXPECT_EQ(f.FindObject(10), nullptr);  // past the last
}

TEST(ForestTest, MaterialIndexFindsByNameAndNamesTheMissingOne) {
  Forest f;
  f.materials = {{"soil", {}, 0, 0}, {"bark_pine", {}, 0, 0}, {"ash", {}, 0, 0}};
  EXPECT_EQ(f.MaterialIndex("soil"), 0);
  EXPECT_EQ(f.MaterialIndex("ash"), 2);
  try {
    f.MaterialIndex("lava");
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("lava"), std::string::npos) << e.what();
  }
}

TEST(QuatFromZAxisTest, TakesZOntoTheAxis) {
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(0, 0, -2),
        Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0.3, -0.2, -0.9)}) {
    const Eigen::Quaterniond q = QuatFromZAxis(axis);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12) << axis.transpose();
    // Double rounding in a rotation: 1e-12 is ~10^4 ulps of 1.
    EXPECT_LT((q * Eigen::Vector3d::UnitZ() - axis.normalized()).norm(), 1e-12) << axis.transpose();
  }
}

Part MakePart(Shape shape, const Eigen::Vector3d& size, const Eigen::Quaterniond& q,
              const Eigen::Vector3d& pos = Eigen::Vector3d(1, -2, 3)) {
  Part p;
  p.shape = shape;
  p.pos = pos;
  p.quat = q;
  p.size = size;
  return p;
}

TEST(PartBoundsTest, AxisAlignedShapesHaveKnownBounds) {
  const Eigen::Vector3d o(1, -2, 3);
  const auto id = Eigen::Quaterniond::Identity();
  const auto [c_lo, c_hi] = PartBounds(MakePart(Shape::kCylinder, {0.5, 2, 0}, id));
  EXPECT_LT((c_hi - o - Eigen::Vector3d(0.5, 0.5, 2)).norm(), 1e-12);
  EXPECT_LT((c_lo - o + Eigen::Vector3d(0.5, 0.5, 2)).norm(), 1e-12);
  // A capsule adds its caps along the axis.
  const auto [k_lo, k_hi] = PartBounds(MakePart(Shape::kCapsule, {0.5, 2, 0}, id));
  EXPECT_LT((k_hi - o - Eigen::Vector3d(0.5, 0.5, 2.5)).norm(), 1e-12);
  // A cylinder lying along x.
  const auto [x_lo, x_hi] =
      PartBounds(MakePart(Shape::kCylinder, {0.5, 2, 0}, QuatFromZAxis({1, 0, 0})));
  EXPECT_LT((x_hi - o - Eigen::Vector3d(2, 0.5, 0.5)).norm(), 1e-12);
  // An ellipsoid turned 90 degrees about z swaps its x and y radii.
  const Eigen::Quaterniond yaw90(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const auto [e_lo, e_hi] = PartBounds(MakePart(Shape::kEllipsoid, {3, 2, 1}, yaw90));
  EXPECT_LT((e_hi - o - Eigen::Vector3d(2, 3, 1)).norm(), 1e-12);
  EXPECT_LT((e_lo - o + Eigen::Vector3d(2, 3, 1)).norm(), 1e-12);
}

// Surface points of a part in its local frame, on a dense (theta, phi) grid.
std::vector<Eigen::Vector3d> LocalSurface(const Part& p) {
  std::vector<Eigen::Vector3d> pts;
  const int n = 120;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    for (int j = 0; j < 2 * n; ++j) {
      const double phi = M_PI * j / n;
      const double c = std::cos(phi), s = std::sin(phi);
      if (p.shape == Shape::kEllipsoid) {
        const double th = M_PI * t;
        pts.emplace_back(p.size.x() * std::sin(th) * c, p.size.y() * std::sin(th) * s,
                         p.size.z() * std::cos(th));
        continue;
      }
      const double r = p.size.x(), h = p.size.y();
      pts.emplace_back(r * c, r * s, -h + 2 * h * t);  // side wall, rims included
      if (p.shape == Shape::kCylinder) {
        pts.emplace_back(t * r * c, t * r * s, h);  // caps (discs)
        pts.emplace_back(t * r * c, t * r * s, -h);
      } else {
        const double th = 0.5 * M_PI * t;  // hemispherical caps
        pts.emplace_back(r * std::sin(th) * c, r * std::sin(th) * s, h + r * std::cos(th));
        pts.emplace_back(r * std::sin(th) * c, r * std::sin(th) * s, -h - r * std::cos(th));
      }
    }
  }
  return pts;
}

TEST(PartBoundsTest, ContainsAndTightlyFitsSurfacePointsOfRotatedParts) {
  random::Rng rng(9, "part_bounds_test");
  for (int trial = 0; trial < 24; ++trial) {
    const Shape shape = static_cast<Shape>(trial % 3);
    const Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Quaterniond q = Eigen::AngleAxisd(rng.Uniform(0, 2 * M_PI), axis.normalized()) *
                                 Eigen::Quaterniond::Identity();
    const Eigen::Vector3d size =
        shape == Shape::kEllipsoid
            ? Eigen::Vector3d(rng.Uniform(0.2, 3), rng.Uniform(0.2, 3), rng.Uniform(0.2, 3))
            : Eigen::Vector3d(rng.Uniform(0.05, 1), rng.Uniform(0.1, 5), 0);
    const Part p =
        MakePart(shape, size, q, {rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(0, 30)});
    const auto [lo, hi] = PartBounds(p);
    Eigen::Vector3d seen_lo = Eigen::Vector3d::Constant(1e9), seen_hi = -seen_lo;
    for (const Eigen::Vector3d& local : LocalSurface(p)) {
      const Eigen::Vector3d w = p.pos + q * local;
      seen_lo = seen_lo.cwiseMin(w), seen_hi = seen_hi.cwiseMax(w);
    }
    const double extent = size.maxCoeff();
    // Containment, up to rounding (1e-9 m on coordinates of ~50 m).
    EXPECT_TRUE((seen_lo.array() >= lo.array() - 1e-9).all())
        << ShapeName(shape) << " trial " << trial;
    EXPECT_TRUE((seen_hi.array() <= hi.array() + 1e-9).all())
        << ShapeName(shape) << " trial " << trial;
    // Tightness: a grid of pi/120 steps comes within half a step of the extreme point, i.e.
    // within extent * (1 - cos(pi/240)) per angle, ~2e-4 * extent; 1e-3 * extent allows for
    // that and catches a bound that is loose by more.
    EXPECT_LT((lo - seen_lo).cwiseAbs().maxCoeff(), 1e-3 * extent)
        << ShapeName(shape) << " trial " << trial;
    EXPECT_LT((hi - seen_hi).cwiseAbs().maxCoeff(), 1e-3 * extent)
        << ShapeName(shape) << " trial " << trial;
  }
}

}  // namespace
}  // namespace sylva::scenes
