#pragma once
// NMEA 0183 sentences as a GNSS receiver (and gpsd) speaks them: GGA, RMC, GSA, GST and ZDA,
// with the checksum (XOR of the bytes between '$' and '*', two upper-case hex digits) and CR LF.

#include <cstdint>
#include <string>
#include <vector>

namespace sylva::sim {

struct UtcTime {
  int year = 2024, month = 6, day = 1;
  int hour = 10, minute = 0;
  double second = 0;  // [0, 60)
};

// UTC of `seconds` after `start` (whole days roll over; no leap seconds).
UtcTime AddSeconds(const UtcTime& start, double seconds);

struct NmeaFix {
  UtcTime utc;
  double latitude_deg = 0, longitude_deg = 0;
  double altitude_msl_m = 0;      // above mean sea level
  double geoid_separation_m = 0;  // geoid above the ellipsoid
  int quality = 1;                // GGA: 0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float
  int satellites = 0;
  std::vector<int> prns;  // satellites used (GSA lists up to 12)
  double hdop = 0, vdop = 0, pdop = 0;
  double speed_mps = 0, course_deg = 0;
  double sigma_lat_m = 0, sigma_lon_m = 0, sigma_alt_m = 0, sigma_range_rms_m = 0;  // GST
};

std::string NmeaChecksum(const std::string& body);  // "47" for the classic GGA example
std::string NmeaSentence(const std::string& body);  // "$" body "*" checksum "\r\n"

std::string Gga(const NmeaFix& fix, const std::string& talker = "GP");
std::string Rmc(const NmeaFix& fix, const std::string& talker = "GP");
std::string Gsa(const NmeaFix& fix, const std::string& talker = "GP");
std::string Gst(const NmeaFix& fix, const std::string& talker = "GP");
std::string Zda(const NmeaFix& fix, const std::string& talker = "GP");

// True when `line` is a well-formed sentence with a correct checksum.
bool NmeaValid(const std::string& line);

}  // namespace sylva::sim
