#include "sim/world/ray_caster.hpp"

#include <gtest/gtest.h>

#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

class RayCasterTest : public ::testing::Test {
 protected:
  RayCasterTest() : forest_(testing::FlatForest()) {
    trunk_ = testing::AddTrunk(&forest_, 5, 0, 0.5, 10);
    crown_ = testing::AddEllipsoid(&forest_, {-5, 0, 8}, {2, 2, 1});
    caster_ = std::make_unique<RayCaster>(forest_);
  }
  scenes::Forest forest_;
  std::uint32_t trunk_ = 0, crown_ = 0;
  std::unique_ptr<RayCaster> caster_;
};

TEST_F(RayCasterTest, HitsATrunkAtItsDistanceWithAnOutwardNormal) {
  const RayHit h = caster_->Cast({0, 0, 2}, {1, 0, 0});
  ASSERT_TRUE(h.hit);
  // The true cylinder: exact up to the float ray.
  EXPECT_NEAR(h.distance, 4.5, 1e-5);
  EXPECT_EQ(h.object_id, trunk_);
  EXPECT_EQ(h.part, 0);
  EXPECT_NEAR(h.normal.x(), -1.0, 1e-6);
}

TEST_F(RayCasterTest, HitsTheTerrainWithObjectZero) {
  const RayHit h = caster_->Cast({0, 0, 2}, {0, 0, -1});
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 2.0, 1e-5);
  EXPECT_EQ(h.object_id, 0u);
  EXPECT_EQ(h.part, -1);
  EXPECT_NEAR(h.normal.z(), 1.0, 1e-6);
}

TEST_F(RayCasterTest, RespectsTheRangeLimitAndMisses) {
  EXPECT_FALSE(caster_->Cast({0, 0, 2}, {1, 0, 0}, 0.0, 4.0).hit);
  EXPECT_FALSE(caster_->Cast({0, 0, 2}, {0, 0, 1}).hit);
  EXPECT_TRUE(caster_->Occluded({0, 0, 2}, {1, 0, 0}, 10.0));
  EXPECT_FALSE(caster_->Occluded({0, 0, 2}, {1, 0, 0}, 4.0));
}

// The crown is the exact ellipsoid (-5, 0, 8) with semi-axes (2, 2, 1), from outside and in.
TEST_F(RayCasterTest, SeesTheCrownAsItsExactEllipsoid) {
  const RayHit h = caster_->Cast({-5, 0, 2}, {0, 0, 1});
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 5.0, 1e-5);
  EXPECT_EQ(h.object_id, crown_);
  EXPECT_EQ(h.part, 1);
  EXPECT_NEAR(h.normal.z(), -1.0, 1e-6);
  const RayHit out = caster_->Cast({-5, 0, 8}, {1, 0, 0});  // from its centre
  ASSERT_TRUE(out.hit);
  EXPECT_NEAR(out.distance, 2.0, 1e-5);
  EXPECT_NEAR(out.normal.x(), -1.0, 1e-6);  // faces the origin
  // From 3 m before the centre along (1, 0, 1) / sqrt(2): it enters at (-5 - s, 0, 8 - s) with
  // (s / 2)^2 + s^2 = 1, s = 2 / sqrt(5), which is sqrt(2) s before the centre.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0, 1).normalized();
  EXPECT_NEAR(caster_->Cast(Eigen::Vector3d(-5, 0, 8) - 3 * d, d).distance,
              3 - 2 / std::sqrt(5.0) * std::sqrt(2.0), 1e-5);
  EXPECT_TRUE(caster_->Occluded({-5, 0, 2}, {0, 0, 1}, 5.1));
  EXPECT_FALSE(caster_->Occluded({-5, 0, 2}, {0, 0, 1}, 4.9));
  EXPECT_FALSE(caster_->Occluded({-2.9, 0, 2}, {0, 0, 1}, 100));  // beside it
}

TEST_F(RayCasterTest, BatchAgreesWithSingleRays) {
  std::vector<Eigen::Vector3d> o, d;
  for (int i = 0; i < 37; ++i) {  // not a multiple of the packet width
    const double a = 2 * M_PI * i / 37;
    o.push_back({0, 0, 2});
    d.push_back(
        Eigen::Vector3d(std::cos(a), std::sin(a), -0.1 + 0.4 * std::sin(3 * a)).normalized());
  }
  std::vector<RayHit> hits;
  caster_->CastBatch(o, d, 100.0, &hits);
  ASSERT_EQ(hits.size(), o.size());
  for (std::size_t i = 0; i < o.size(); ++i) {
    const RayHit one = caster_->Cast(o[i], d[i], 0.0, 100.0);
    EXPECT_EQ(hits[i].hit, one.hit) << i;
    if (one.hit) {
      EXPECT_NEAR(hits[i].distance, one.distance, 1e-4) << i;
      EXPECT_EQ(hits[i].object_id, one.object_id) << i;
    }
  }
}

TEST_F(RayCasterTest, NearestFindsTheClosestSurfaceWithinTheRadius) {
  const NearestSurface n = caster_->Nearest({5, 2, 5}, 3.0);
  ASSERT_TRUE(n.found);
  EXPECT_NEAR(n.distance, 1.5, 1e-9);  // 2 m from the axis, radius 0.5
  EXPECT_EQ(n.object_id, trunk_);
  const NearestSurface ground = caster_->Nearest({0, 10, 1}, 3.0);
  ASSERT_TRUE(ground.found);
  EXPECT_NEAR(ground.distance, 1.0, 1e-5);
  EXPECT_EQ(ground.object_id, 0u);
  EXPECT_FALSE(caster_->Nearest({0, 10, 5}, 3.0).found);
  // Inside the crown, the surface 1 m above its centre is the nearest.
  const NearestSurface inside = caster_->Nearest({-5, 0, 8}, 3.0);
  ASSERT_TRUE(inside.found);
  EXPECT_NEAR(inside.distance, 1.0, 1e-6);
  EXPECT_EQ(inside.object_id, crown_);
}

TEST_F(RayCasterTest, ReportsItsSize) {
  EXPECT_EQ(caster_->stats().primitives, 2u);
  EXPECT_EQ(caster_->stats().terrain_triangles, 2u * 40 * 40);
  EXPECT_EQ(caster_->ObjectOfPart(1), crown_);
}

}  // namespace
}  // namespace sylva::sim
