#include "system/lio/features.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

namespace sylva::lio {
namespace {

// A scene around a LiDAR at the origin: walls x = 10 and y = 8 meeting in a vertical corner, a
// pole of radius 0.15 m at (5, 3), and a wall y = -2 that the beams graze towards +x.
struct Hit {
  double range;
  int surface;  // 0 wall x, 1 wall y, 2 pole, 3 grazing wall
};

std::optional<Hit> Cast(const Eigen::Vector3d& d) {
  std::optional<Hit> best;
  const auto consider = [&](double t, int s) {
    if (t > 0 && (!best || t < best->range)) best = Hit{t, s};
  };
  if (d.x() > 0) consider(10 / d.x(), 0);
  if (d.y() > 0) consider(8 / d.y(), 1);
  if (d.y() < 0) {
    const double t = -2 / d.y();
    if (t * d.x() > 1 && t * d.x() < 40) consider(t, 3);
  }
  // Vertical cylinder: |(o + t d - c)_xy| = r.
  const Eigen::Vector2d c(5, 3), dxy = d.head<2>();
  const double a = dxy.squaredNorm(), b = -2 * dxy.dot(c), k = c.squaredNorm() - 0.15 * 0.15,
               disc = b * b - 4 * a * k;
  if (disc >= 0) consider((-b - std::sqrt(disc)) / (2 * a), 2);
  return best;
}

struct Scene {
  msgs::LidarScan scan;
  std::vector<int> surface;  // per point
};

Scene MakeScan() {
  Scene s;
  for (int ring = 0; ring < 8; ++ring) {
    const double el = (-6 + 1.5 * ring) * M_PI / 180;
    for (int k = 0; k < 1800; ++k) {
      const double az = -M_PI + 2 * M_PI * k / 1800;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      const auto h = Cast(d);
      if (!h) continue;
      const Eigen::Vector3d p = h->range * d;
      s.scan.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z()), 50, static_cast<std::uint16_t>(ring), 0});
      s.surface.push_back(h->surface);
    }
  }
  return s;
}

double DistanceToSurface(const Eigen::Vector3f& p) {
  const double wall_x = std::abs(p.x() - 10), wall_y = std::abs(p.y() - 8),
               graze = std::abs(p.y() + 2);
  const double pole = std::abs(std::hypot(p.x() - 5, p.y() - 3) - 0.15);
  return std::min({wall_x, wall_y, graze, pole});
}

TEST(Features, PlanesLieOnSurfacesAndTheCornerIsAnEdge) {
  const Scene s = MakeScan();
  const ScanFeatures f = ExtractFeatures(s.scan);
  ASSERT_GT(f.planes.size(), 200u);
  for (const auto& p : f.planes) ASSERT_LT(DistanceToSurface(p), 1e-3) << p.transpose();
  // The corner at (10, 8): some edge within 0.3 m of its vertical line, on most rings.
  int corner = 0;
  for (const auto& p : f.edges) corner += std::hypot(p.x() - 10, p.y() - 8) < 0.3;
  EXPECT_GE(corner, 6);
  // Planar points are not edges: no plane feature near the corner.
  for (const auto& p : f.planes) EXPECT_GT(std::hypot(p.x() - 10, p.y() - 8), 0.1);
  // Capped per subregion: at most 8 rings x 6 subregions x 20 edges.
  EXPECT_LE(f.edges.size(), 8u * 6 * 20);
}

TEST(Features, OcclusionBoundariesAndGrazingSurfacesGiveNoFeatures) {
  const Scene s = MakeScan();
  const ScanFeatures f = ExtractFeatures(s.scan);
  EXPECT_GT(f.occluded, 0);
  EXPECT_GT(f.parallel, 0);
  // The wall y = 8 just beside the pole's shadow (within 0.4 deg of its silhouette) is the far
  // side of an occlusion boundary: never a feature.
  const double pole_az = std::atan2(3.0, 5.0) * 180 / M_PI,
               half = std::asin(0.15 / std::hypot(5.0, 3.0)) * 180 / M_PI;
  const auto beside_shadow = [&](const Eigen::Vector3f& p) {
    if (std::abs(p.y() - 8) > 1e-3) return false;
    const double az = std::atan2(p.y(), p.x()) * 180 / M_PI, off = std::abs(az - pole_az);
    return off > half && off < half + 0.4;
  };
  for (const auto& p : f.planes) EXPECT_FALSE(beside_shadow(p)) << p.transpose();
  for (const auto& p : f.edges) EXPECT_FALSE(beside_shadow(p)) << p.transpose();
  // The grazed wall beyond 15 m (a beam step moves the hit by over 2 % of the range): no features.
  for (const auto& p : f.planes)
    EXPECT_FALSE(std::abs(p.y() + 2) < 1e-3 && p.norm() > 15) << p.transpose();
}

TEST(Features, AllPlanePointsKeepsEveryReliableSmoothPoint) {
  const Scene s = MakeScan();
  FeatureConfig all;
  all.all_plane_points = true;
  const ScanFeatures capped = ExtractFeatures(s.scan), f = ExtractFeatures(s.scan, all);
  EXPECT_EQ(f.edges.size(), capped.edges.size());  // edges as before
  // Far more planes than the cap allows (8 rings x 6 subregions x 40), yet every one on a
  // surface, none at the corner, none beyond 15 m on the grazed wall.
  EXPECT_GT(f.planes.size(), 8u * 6 * 40);
  EXPECT_LT(f.planes.size(), s.scan.points.size() - f.edges.size());  // the unreliable are left out
  for (const auto& p : f.planes) {
    ASSERT_LT(DistanceToSurface(p), 1e-3) << p.transpose();
    EXPECT_GT(std::hypot(p.x() - 10, p.y() - 8), 0.1);
    EXPECT_FALSE(std::abs(p.y() + 2) < 1e-3 && p.norm() > 15) << p.transpose();
  }
  for (const auto& e : f.edges) {
    for (const auto& p : f.planes) ASSERT_NE(e, p);
  }
}

TEST(Features, GapsAndNonFinitePointsBreakTheNeighbourhood) {
  Scene s = MakeScan();
  // Remove 3 degrees of ring 4 on the wall x = 10 and spoil a point: nothing crosses the hole.
  msgs::LidarScan holed;
  for (const auto& p : s.scan.points) {
    const double az = std::atan2(p.y, p.x) * 180 / M_PI;
    if (p.ring == 4 && az > 10 && az < 13) continue;
    holed.points.push_back(p);
  }
  holed.points[100].x = NAN;
  const ScanFeatures f = ExtractFeatures(holed);
  for (const auto& p : f.edges) {
    const double az = std::atan2(p.y(), p.x()) * 180 / M_PI;
    EXPECT_FALSE(az > 9 && az < 14 && std::abs(p.x() - 10) < 1e-3)
        << "an edge made by the hole at " << p.transpose();
  }
  EXPECT_GT(f.planes.size(), 200u);
}

}  // namespace
}  // namespace sylva::lio
