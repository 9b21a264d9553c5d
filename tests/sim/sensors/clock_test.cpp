#include "sim/sensors/clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sylva::sim {
namespace {

TEST(Clock, OffsetDriftAndStepsAddUp) {
  ClockConfig c;
  c.offset_s = 0.25;
  c.drift_ppm = 40;
  c.steps = {{100.0, -0.1}};
  const DeviceClock clock(c, 1, "jetson");
  EXPECT_EQ(clock.Read(0), 250'000'000);
  // After 50 s: 0.25 s + 40 ppm x 50 s = 0.252 s ahead.
  EXPECT_EQ(clock.Read(50 * msgs::kNsPerSecond) - 50 * msgs::kNsPerSecond, 252'000'000);
  // After the step at 100 s: 0.25 + 0.004 - 0.1.
  EXPECT_EQ(clock.Read(100 * msgs::kNsPerSecond) - 100 * msgs::kNsPerSecond, 154'000'000);
  EXPECT_EQ(clock.Read(99 * msgs::kNsPerSecond) - 99 * msgs::kNsPerSecond, 253'960'000);
}

TEST(Clock, JitterHasItsSigmaAndIsReproducible) {
  ClockConfig c;
  c.jitter_s = 1e-4;
  DeviceClock a(c, 7, "lidar"), b(c, 7, "lidar"), other(c, 7, "imu");
  double sum2 = 0;
  bool differs = false;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const msgs::TimeNs t = i * 1'000'000LL;
    const msgs::TimeNs s = a.Stamp(t);
    EXPECT_EQ(s, b.Stamp(t));
    differs |= other.Stamp(t) != s;
    sum2 += std::pow(msgs::NsToSeconds(s - t), 2);
  }
  EXPECT_TRUE(differs);  // each device its own stream
  // 20000 draws: the sample sd is within 4 / sqrt(2 n) = 2 % of sigma.
  EXPECT_NEAR(std::sqrt(sum2 / n), 1e-4, 2e-6);
}

TEST(Clock, ValidationNamesTheField) {
  ClockConfig c;
  c.drift_ppm = 5000;
  EXPECT_EQ(c.Validate().rfind("drift_ppm:", 0), 0u);
  c = ClockConfig{};
  c.steps = {{-1, 0.1}};
  EXPECT_EQ(c.Validate().rfind("steps:", 0), 0u);
}

}  // namespace
}  // namespace sylva::sim
