#include "sim/flight/reference_trajectory.hpp"

#include <gtest/gtest.h>

namespace sylva::sim {
namespace {

Path Square(double side, bool closed) {
  return Path{{{0, 0, 5}, {side, 0, 5}, {side, side, 5}, {0, side, 5}}, closed};
}

TEST(ReferenceTrajectory, StartsAndEndsInAHoverAtThePathEnds) {
  ProfileConfig c;
  c.speed_mps = 3;
  c.hover_s = 2;
  const ReferenceTrajectory r(Square(30, false), c);
  const ReferenceSample a = r.Sample(0), b = r.Sample(r.duration_s());
  EXPECT_NEAR((a.p - Eigen::Vector3d(0, 0, 5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((b.p - Eigen::Vector3d(0, 30, 5)).norm(), 0.0, 1e-6);
  EXPECT_LT(a.v.norm(), 1e-6);
  EXPECT_LT(b.v.norm(), 1e-6);
  EXPECT_LT(r.Sample(1.0).v.norm(), 1e-3);  // still hovering after 1 s
}

TEST(ReferenceTrajectory, RespectsSpeedAndAccelerationLimits) {
  ProfileConfig c;
  c.speed_mps = 3;
  c.max_accel_mps2 = 1.0;
  c.max_lateral_accel_mps2 = 1.0;
  const ReferenceTrajectory r(Square(30, false), c);
  double v_max = 0, a_max = 0;
  for (const auto& s : r.samples()) {
    v_max = std::max(v_max, s.v.norm());
    a_max = std::max(a_max, s.a.norm());
  }
  EXPECT_LE(v_max, 3.0 * 1.01);  // finite differences of a smoothed series: 1 % slack
  EXPECT_GT(v_max, 2.9);         // and it does reach cruise speed on 30 m legs
  // Along-track and lateral limits are 1 m/s^2 each; their combination stays below sqrt(2) +
  // smoothing overshoot.
  EXPECT_LT(a_max, 1.6);
}

TEST(ReferenceTrajectory, DurationFollowsLengthOverSpeed) {
  ProfileConfig c;
  c.speed_mps = 2;
  c.hover_s = 0;
  const ReferenceTrajectory r(Path{{{0, 0, 0}, {100, 0, 0}}, false}, c);
  EXPECT_NEAR(r.length_m(), 100.0, 1e-6);
  // 100 m at 2 m/s plus the accelerate/decelerate ramps (v/a = 2 s each, costing 1 s each).
  EXPECT_NEAR(r.duration_s(), 50.0 + 2.0, 0.5);
}

TEST(ReferenceTrajectory, ALoopReturnsToItsStart) {
  ProfileConfig c;
  c.speed_mps = 1;
  const ReferenceTrajectory r(Square(10, true), c);
  EXPECT_LT((r.Sample(r.duration_s()).p - r.Sample(0).p).norm(), 1e-6);
  EXPECT_GT(r.length_m(), 30.0);  // ~40 m with rounded corners
}

TEST(ReferenceTrajectory, YawFollowsTheDirectionOfTravel) {
  ProfileConfig c;
  c.hover_s = 0;
  const ReferenceTrajectory r(Path{{{0, 0, 0}, {0, 50, 0}}, false}, c);
  EXPECT_NEAR(r.Sample(r.duration_s() / 2).yaw, M_PI / 2, 1e-3);
}

TEST(ReferenceTrajectory, RejectsADegeneratePath) {
  EXPECT_THROW(ReferenceTrajectory(Path{{{1, 1, 1}}, false}, ProfileConfig{}),
               std::invalid_argument);
  EXPECT_THROW(ReferenceTrajectory(Path{{{1, 1, 1}, {1, 1, 1}}, false}, ProfileConfig{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace sylva::sim
