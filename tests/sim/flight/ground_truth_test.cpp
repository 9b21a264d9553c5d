#include "sim/flight/ground_truth.hpp"

#include <gtest/gtest.h>

namespace sylva::sim {
namespace {

TEST(GroundTruth, InterpolatesBetweenSamplesAndClampsAtTheEnds) {
  Trajectory t(3);
  for (int i = 0; i < 3; ++i) {
    t[i].t_ns = 5'000'000 + i * 1'000'000;
    t[i].p_world_body = {static_cast<double>(i), 0, 0};
    t[i].q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * i, Eigen::Vector3d::UnitZ()));
  }
  const BodyState mid = Interpolate(t, 5'250'000);
  EXPECT_NEAR(mid.p_world_body.x(), 0.25, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid.q_world_body).angle(), 0.05, 1e-9);  // slerp
  EXPECT_EQ(Interpolate(t, 0).p_world_body.x(), 0.0);
  EXPECT_EQ(Interpolate(t, 99'000'000).p_world_body.x(), 2.0);
  EXPECT_EQ(Interpolate(t, 6'000'000).p_world_body.x(), 1.0);  // on a sample: the sample
}

}  // namespace
}  // namespace sylva::sim
