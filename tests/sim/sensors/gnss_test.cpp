#include "sim/sensors/gnss.hpp"

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

using testing::Hover;

struct Summary {
  double sats = 0, hdop = 0, error = 0;
  long no_fix = 0;
};

Summary Survey(const World& w, const Eigen::Vector3d& p, std::uint64_t seed = 1) {
  const GnssRecord r = SimulateGnss(w, Hover(p, 120), GnssConfig{}, seed);
  Summary s;
  int n = 0;
  for (std::size_t i = 0; i < r.fixes.size(); ++i) {
    if (r.fixes[i].quality == 0) continue;
    s.sats += r.fixes[i].satellites, s.hdop += r.fixes[i].hdop,
        s.error += r.truth[i].error_enu.head<2>().norm();
    ++n;
  }
  if (n) s.sats /= n, s.hdop /= n, s.error /= n;
  s.no_fix = r.no_fix;
  return s;
}

TEST(Gnss, TheConstellationShowsAPlausibleSky) {
  const GnssConfig c;
  for (double t : {0.0, 3600.0, 7200.0}) {
    const auto sky = SatelliteDirections(c, t);
    EXPECT_GE(sky.size(), 6u) << t;  // a 31-satellite GPS constellation: 6-12 above 10 deg
    EXPECT_LE(sky.size(), 14u) << t;
    std::vector<Eigen::Vector3d> los;
    for (const auto& [prn, d] : sky) {
      EXPECT_NEAR(d.norm(), 1.0, 1e-9);
      los.push_back(d);
    }
    const Eigen::Vector3d dop = Dop(los);
    EXPECT_GT(dop.x(), 0.5);
    EXPECT_LT(dop.x(), 2.5);
  }
}

TEST(Gnss, DopOfAKnownGeometry) {
  // Four satellites: zenith and three at 0 deg elevation 120 deg apart: HDOP = 2/sqrt(3) * ...
  std::vector<Eigen::Vector3d> los = {{0, 0, 1}};
  for (int k = 0; k < 3; ++k)
    los.push_back({std::cos(2 * M_PI * k / 3), std::sin(2 * M_PI * k / 3), 0});
  const Eigen::Vector3d dop = Dop(los);
  // G^T G is diag(1.5, 1.5, 1, ...) coupled in z and clock: HDOP = sqrt(2 / 1.5).
  EXPECT_NEAR(dop.x(), std::sqrt(2.0 / 1.5), 1e-9);
  EXPECT_TRUE(std::isinf(Dop({los[0], los[1], los[2]}).x()));  // three satellites: no fix
}

TEST(Gnss, DenseCanopyMeansFewerSatellitesWorseDopAndLargerErrors) {
  scenes::Forest open = testing::FlatForest(200);
  scenes::Forest canopy = testing::FlatForest(200);
  // A crown layer over the antenna with gaps: clumps on a 6 m grid at 15-20 m.
  for (int i = -8; i <= 8; ++i) {
    for (int j = -8; j <= 8; ++j) {
      if ((i + j) % 3 == 0) continue;  // gaps
      testing::AddEllipsoid(&canopy, {i * 6.0, j * 6.0, 17}, {3.5, 3.5, 2.5});
    }
  }
  const World w_open(open, testing::NoRender()), w_canopy(canopy, testing::NoRender());
  const Summary a = Survey(w_open, {0, 0, 2});
  const Summary b = Survey(w_canopy, {0, 0, 2});
  EXPECT_GT(a.sats, b.sats);
  EXPECT_LT(a.hdop, b.hdop);
  EXPECT_LT(a.error, b.error);
  EXPECT_EQ(a.no_fix, 0);
}

TEST(Gnss, NoFixWhenTheSkyIsClosed) {
  scenes::Forest f = testing::FlatForest(200);
  testing::AddObject(&f, scenes::SemanticClass::kRock, "roof",
                     scenes::SegmentPart(scenes::Shape::kCylinder, {0, 0, 10}, {0, 0, 11}, 90, 0));
  const World w(f, testing::NoRender());
  const GnssRecord r = SimulateGnss(w, Hover({0, 0, 2}, 5), GnssConfig{}, 1);
  EXPECT_EQ(r.no_fix, static_cast<long>(r.fixes.size()));
  EXPECT_EQ(r.fixes.front().quality, 0);
  EXPECT_NE(r.fixes.front().nmea.find("$GPRMC"), std::string::npos);
  EXPECT_NE(r.fixes.front().nmea.find(",V,"), std::string::npos);  // RMC status void
}

TEST(Gnss, FixesAreWgs84AroundTheOriginAtFiveHertzWithPps) {
  const World w(testing::FlatForest(200), testing::NoRender());
  const GnssConfig c;
  const GnssRecord r = SimulateGnss(w, Hover({30, -20, 40}, 10), c, 3);
  ASSERT_EQ(r.fixes.size(), 51u);  // 10 s at 5 Hz, both ends
  EXPECT_EQ(r.fixes[1].stamp_ns - r.fixes[0].stamp_ns, 200'000'000);
  const GeographicLib::LocalCartesian enu(c.origin_lat_deg, c.origin_lon_deg, c.origin_alt_m);
  double x, y, z;
  enu.Forward(r.fixes[10].latitude_deg, r.fixes[10].longitude_deg, r.fixes[10].altitude_m, x, y, z);
  const Eigen::Vector3d truth = r.truth[10].antenna_world;
  EXPECT_NEAR((Eigen::Vector3d(x, y, z) - truth - r.truth[10].error_enu).norm(), 0, 1e-6);
  EXPECT_LT(r.truth[10].error_enu.head<2>().norm(), 5.0);  // open sky: metre-level
  for (const auto& line : {r.fixes[10].nmea.substr(0, r.fixes[10].nmea.find('\n') + 1)})
    EXPECT_TRUE(NmeaValid(line));
  ASSERT_EQ(r.pps.size(), 11u);
  for (std::size_t i = 0; i < r.pps.size(); ++i) {
    EXPECT_NEAR(msgs::NsToSeconds(r.pps[i].stamp_ns), static_cast<double>(i),
                1e-6);  // 20 ns jitter
  }
  EXPECT_NE(r.pps[3].stamp_ns % msgs::kNsPerSecond, 0);  // jittered, not exact
}

}  // namespace
}  // namespace sylva::sim
