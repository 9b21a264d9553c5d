#include "sim/sensors/sync_board.hpp"

#include <gtest/gtest.h>

#include "sim/sensors/nmea.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

TEST(SyncBoard, SendsEachSecondsRmcAfterItsEdgeAtTheSerialRate) {
  const World w(testing::FlatForest(), testing::NoRender());
  const GnssRecord gnss = SimulateGnss(w, testing::Hover({0, 0, 10}, 5.0), GnssConfig{}, 1);
  SyncBoardConfig c;
  c.baud = 9600;
  const std::vector<SyncMessage> m = SyncBoardNmea(gnss, c);
  ASSERT_EQ(m.size(), gnss.pps.size());  // 0 .. 5 s: six edges, six sentences
  ASSERT_EQ(m.size(), 6u);
  for (std::size_t k = 0; k < m.size(); ++k) {
    EXPECT_EQ(m[k].pps_true_ns, gnss.pps[k].stamp_ns);
    EXPECT_TRUE(NmeaValid(m[k].sentence)) << m[k].sentence;
    EXPECT_EQ(m[k].sentence.compare(0, 6, "$GPRMC"), 0);
    // The time field names the second the edge marked: 10:00:0k (the default start).
    EXPECT_EQ(m[k].sentence.substr(7, 6), "10000" + std::to_string(k)) << m[k].sentence;
    // Received after the delay plus 10 bits a byte at 9600 baud.
    const double wire = 10.0 * m[k].sentence.size() / 9600;
    EXPECT_NEAR(msgs::NsToSeconds(m[k].received_ns - m[k].pps_true_ns), 0.1 + wire, 1e-9);
  }
  EXPECT_EQ(c.Validate(), "");
  c.baud = 10;
  EXPECT_EQ(c.Validate().rfind("baud:", 0), 0u);
}

TEST(SyncBoard, SaysNothingForSecondsTheReceiverWasSilent) {
  const World w(testing::FlatForest(), testing::NoRender());
  // The epochs at 2 and 3 s are gone.
  const GnssConditionsAt silent = [](msgs::TimeNs t) {
    GnssConditions c;
    c.silent = t >= 1'900'000'000 && t < 3'100'000'000;
    return c;
  };
  const GnssRecord gnss = SimulateGnss(w, testing::Hover({0, 0, 10}, 5.0), GnssConfig{}, 1, silent);
  const std::vector<SyncMessage> m = SyncBoardNmea(gnss, SyncBoardConfig{});
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[2].sentence.substr(7, 6), "100004");
}

}  // namespace
}  // namespace sylva::sim
