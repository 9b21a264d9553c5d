#include "sim/sensors/nmea.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace sylva::sim {
namespace {

std::vector<std::string> Fields(const std::string& sentence) {
  std::vector<std::string> out;
  std::stringstream ss(sentence.substr(1, sentence.find('*') - 1));
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!sentence.empty() && sentence[sentence.find('*') - 1] == ',') out.push_back("");
  return out;
}

NmeaFix Porto() {
  NmeaFix f;
  f.utc = {2024, 6, 1, 10, 5, 7.25};
  f.latitude_deg = 41.216917;
  f.longitude_deg = -8.527389;
  f.altitude_msl_m = 65.4;
  f.geoid_separation_m = 55;
  f.quality = 1;
  f.satellites = 9;
  f.prns = {1, 4, 7, 9, 12, 15, 17, 21, 30};
  f.hdop = 0.9, f.vdop = 1.4, f.pdop = 1.7;
  f.speed_mps = 3, f.course_deg = 90;
  f.sigma_lat_m = 0.7, f.sigma_lon_m = 0.6, f.sigma_alt_m = 1.2, f.sigma_range_rms_m = 0.8;
  return f;
}

TEST(Nmea, ChecksumIsTheXorBetweenDollarAndStar) {
  // The classic example sentence from the NMEA documentation: *47.
  EXPECT_EQ(NmeaChecksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), "47");
  const std::string s = NmeaSentence("GPZDA,000000.00,01,01,2024,00,00");
  EXPECT_EQ(s.substr(s.size() - 2), "\r\n");
  EXPECT_TRUE(NmeaValid(s));
  std::string corrupted = s;
  corrupted[5] = 'X';
  EXPECT_FALSE(NmeaValid(corrupted));
}

TEST(Nmea, GgaCarriesPositionQualityAndAltitude) {
  const std::string s = Gga(Porto());
  ASSERT_TRUE(NmeaValid(s)) << s;
  const auto f = Fields(s);
  ASSERT_EQ(f.size(), 15u) << s;
  EXPECT_EQ(f[0], "GPGGA");
  EXPECT_EQ(f[1], "100507.25");
  EXPECT_EQ(f[2], "4113.01502");  // 41 deg 13.01502 min
  EXPECT_EQ(f[3], "N");
  EXPECT_EQ(f[4], "00831.64334");  // 8 deg 31.64334 min, west
  EXPECT_EQ(f[5], "W");
  EXPECT_EQ(f[6], "1");
  EXPECT_EQ(f[7], "09");
  EXPECT_EQ(f[8], "0.9");
  EXPECT_EQ(f[9], "65.4");
  EXPECT_EQ(f[11], "55.0");
}

TEST(Nmea, RmcAndGgaShareTheTimeAndRmcSaysVoidWithoutAFix) {
  NmeaFix f = Porto();
  auto rmc = Fields(Rmc(f));
  EXPECT_EQ(rmc[1], Fields(Gga(f))[1]);
  EXPECT_EQ(rmc[2], "A");
  EXPECT_EQ(rmc[7], "5.83");  // 3 m/s in knots
  EXPECT_EQ(rmc[9], "010624");
  f.quality = 0;
  rmc = Fields(Rmc(f));
  EXPECT_EQ(rmc[2], "V");
  EXPECT_EQ(rmc[3], "");  // no position without a fix
  EXPECT_EQ(Fields(Gga(f))[6], "0");
}

TEST(Nmea, GsaGstAndZdaFields) {
  const NmeaFix f = Porto();
  const auto gsa = Fields(Gsa(f));
  ASSERT_EQ(gsa.size(), 18u);
  EXPECT_EQ(gsa[2], "3");  // 3D fix
  EXPECT_EQ(gsa[3], "01");
  EXPECT_EQ(gsa[14], "");     // 9 of 12 slots used
  EXPECT_EQ(gsa[15], "1.7");  // PDOP HDOP VDOP
  const auto gst = Fields(Gst(f));
  EXPECT_EQ(gst[6], "0.7");  // lat sigma
  EXPECT_EQ(gst[8], "1.2");  // alt sigma
  const auto zda = Fields(Zda(f));
  EXPECT_EQ(zda[2], "01");
  EXPECT_EQ(zda[4], "2024");
  for (const std::string& s : {Gsa(f), Gst(f), Zda(f), Rmc(f)}) EXPECT_TRUE(NmeaValid(s)) << s;
}

TEST(Nmea, UtcRollsOverDaysMonthsAndYears) {
  const UtcTime t = AddSeconds({2023, 12, 31, 23, 59, 59.5}, 1.0);
  EXPECT_EQ(t.year, 2024);
  EXPECT_EQ(t.month, 1);
  EXPECT_EQ(t.day, 1);
  EXPECT_EQ(t.hour, 0);
  EXPECT_NEAR(t.second, 0.5, 1e-9);
  EXPECT_EQ(AddSeconds({2024, 2, 28, 12, 0, 0}, 86400).day, 29);  // leap year
}

}  // namespace
}  // namespace sylva::sim
