#include "sim/world/agents.hpp"

#include <gtest/gtest.h>

#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

TEST(DynamicAgents, ARayMeetsAWalkerWhereItStands) {
  scenes::Forest f = testing::FlatForest(60);
  const AgentSet still(f, 1, 0.0, 0, 10, 5);
  const Eigen::Vector3d foot = still.Position(0, 0);
  const Eigen::Vector3d from = foot + Eigen::Vector3d(-10, 0, 1.0);
  const auto hit = still.Intersect(from, Eigen::Vector3d::UnitX(), 100, 1'000'000'000);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 10 - 0.25, 1e-9);  // the capsule's radius
  EXPECT_NEAR(hit->normal.x(), -1, 1e-9);
  EXPECT_EQ(hit->id, kAgentIdBase);
  EXPECT_FALSE(still.Intersect(from + Eigen::Vector3d(0, 0, 2), Eigen::Vector3d::UnitX(), 100,
                               1'000'000'000));  // over its head
  EXPECT_FALSE(
      still.Intersect(from, Eigen::Vector3d::UnitX(), 100, 20'000'000'000));  // after the window
}

TEST(DynamicAgents, WalkersTurnBackAtTheForestEdge) {
  const scenes::Forest f = testing::FlatForest(40);
  const AgentSet walkers(f, 10, 3.0, 0, 1000, 9);
  for (int k = 0; k < walkers.size(); ++k) {
    for (int s = 0; s < 600; s += 7) {
      const Eigen::Vector3d p = walkers.Position(k, s * 1'000'000'000LL);
      EXPECT_LE(std::abs(p.x()), 19.0 + 1e-9);
      EXPECT_LE(std::abs(p.y()), 19.0 + 1e-9);
    }
  }
}

}  // namespace
}  // namespace sylva::sim
