#include "sim/sensors/vlp32c.hpp"

#include <gtest/gtest.h>

#include <set>

namespace sylva::sim {
namespace {

TEST(Vlp32c, BeamTableMatchesTheManual) {
  const auto& b = Vlp32cBeams();
  // Spot checks against the manual's table (docs/sensors.md) (laser id: elevation / azimuth
  // offset).
  EXPECT_DOUBLE_EQ(b[0].elevation_deg, -25.0);
  EXPECT_DOUBLE_EQ(b[0].azimuth_offset_deg, 1.4);
  EXPECT_DOUBLE_EQ(b[3].elevation_deg, -15.639);
  EXPECT_DOUBLE_EQ(b[9].azimuth_offset_deg, -4.2);
  EXPECT_DOUBLE_EQ(b[29].elevation_deg, 15.0);
  EXPECT_DOUBLE_EQ(b[31].elevation_deg, -1.333);
  std::set<double> elevations;
  double lo = 1e9, hi = -1e9;
  for (const auto& beam : b) {
    elevations.insert(beam.elevation_deg);
    lo = std::min(lo, beam.elevation_deg), hi = std::max(hi, beam.elevation_deg);
    EXPECT_TRUE(std::abs(std::abs(beam.azimuth_offset_deg) - 1.4) < 1e-12 ||
                std::abs(std::abs(beam.azimuth_offset_deg) - 4.2) < 1e-12);
  }
  EXPECT_EQ(elevations.size(), 32u);  // 32 distinct channels
  EXPECT_DOUBLE_EQ(lo, -25.0);        // 40 degree vertical field of view, -25..+15
  EXPECT_DOUBLE_EQ(hi, 15.0);
}

TEST(Vlp32c, FiringScheduleMatchesTheManual) {
  EXPECT_DOUBLE_EQ(FiringTimeUs(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(FiringTimeUs(0, 1), 0.0);  // lasers fire in pairs
  EXPECT_DOUBLE_EQ(FiringTimeUs(0, 2), 2.304);
  EXPECT_DOUBLE_EQ(FiringTimeUs(0, 31), 15 * 2.304);
  EXPECT_DOUBLE_EQ(FiringTimeUs(1, 0), 55.296);  // 16 firings + 18.432 us recharge
  EXPECT_DOUBLE_EQ(16 * kFiringPairUs + 18.432, kFiringSequenceUs);
  // 1507 packets/s of 12 blocks: 578,704 points/s in single return mode (docs/sensors.md).
  EXPECT_NEAR(32 / (kFiringSequenceUs * 1e-6), 578'704, 1);
}

}  // namespace
}  // namespace sylva::sim
