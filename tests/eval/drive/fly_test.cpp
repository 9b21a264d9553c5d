#include "eval/drive/fly.hpp"

#include <gtest/gtest.h>

namespace sylva::eval {
namespace {

TEST(Fly, TruthPosesDecimateKeepingTheLastState) {
  sim::Trajectory t(11);
  for (int i = 0; i < 11; ++i) t[i].t_ns = i * 1'000'000;
  const auto d = TruthPoses(t, 4);  // 0, 4, 8 and the last, 10
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d[1].t_s, 0.004);
  EXPECT_DOUBLE_EQ(d.back().t_s, 0.010);
  EXPECT_EQ(TruthPoses(t, 5).size(), 3u);  // 0, 5, 10: the last is already there
}

TEST(Fly, GtStrideDividesThePhysicsRate) {
  Scenario s;
  s.output.gt_rate_hz = 100;
  EXPECT_EQ(GtStride(s), 10);  // 1 kHz truth
  s.output.gt_rate_hz = 1000;
  EXPECT_EQ(GtStride(s), 1);
  s.output.gt_rate_hz = 5000;  // faster than the truth: every state
  EXPECT_EQ(GtStride(s), 1);
}

}  // namespace
}  // namespace sylva::eval
