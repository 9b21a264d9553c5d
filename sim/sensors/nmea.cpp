#include "sim/sensors/nmea.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

namespace sylva::sim {
namespace {

bool Leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }
int DaysIn(int y, int m) {
  static const int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && Leap(y) ? 29 : kDays[m - 1];
}

// ddmm.mmmm / dddmm.mmmm with hemisphere letter.
std::string Angle(double deg, int degree_digits, char pos, char neg) {
  const char hemi = deg >= 0 ? pos : neg;
  deg = std::abs(deg);
  int d = static_cast<int>(deg);
  double minutes = (deg - d) * 60.0;
  if (std::round(minutes * 1e5) >= 60e5) ++d, minutes = 0;  // 59.999995 rounds up
  return fmt::format("{:0{}d}{:08.5f},{}", d, degree_digits, minutes, hemi);
}

std::string Time(const UtcTime& t) {
  return fmt::format("{:02d}{:02d}{:05.2f}", t.hour, t.minute, std::floor(t.second * 100) / 100);
}

}  // namespace

UtcTime AddSeconds(const UtcTime& start, double seconds) {
  UtcTime t = start;
  double total = t.hour * 3600.0 + t.minute * 60.0 + t.second + seconds;
  long days = static_cast<long>(std::floor(total / 86400.0));
  total -= days * 86400.0;
  t.hour = static_cast<int>(total / 3600);
  t.minute = static_cast<int>((total - t.hour * 3600) / 60);
  t.second = total - t.hour * 3600 - t.minute * 60;
  for (; days > 0; --days) {
    if (++t.day > DaysIn(t.year, t.month)) {
      t.day = 1;
      if (++t.month > 12) t.month = 1, ++t.year;
    }
  }
  return t;
}

std::string NmeaChecksum(const std::string& body) {
  unsigned char x = 0;
  for (unsigned char c : body) x ^= c;
  return fmt::format("{:02X}", x);
}

std::string NmeaSentence(const std::string& body) {
  return "$" + body + "*" + NmeaChecksum(body) + "\r\n";
}

std::string Gga(const NmeaFix& f, const std::string& talker) {
  const bool valid = f.quality > 0;
  return NmeaSentence(fmt::format("{}GGA,{},{},{},{},{:02d},{:.1f},{:.1f},M,{:.1f},M,,", talker,
                                  Time(f.utc), valid ? Angle(f.latitude_deg, 2, 'N', 'S') : ",",
                                  valid ? Angle(f.longitude_deg, 3, 'E', 'W') : ",", f.quality,
                                  f.satellites, f.hdop, f.altitude_msl_m, f.geoid_separation_m));
}

std::string Rmc(const NmeaFix& f, const std::string& talker) {
  const bool valid = f.quality > 0;
  return NmeaSentence(
      fmt::format("{}RMC,{},{},{},{},{:.2f},{:.1f},{:02d}{:02d}{:02d},,,{}", talker, Time(f.utc),
                  valid ? 'A' : 'V', valid ? Angle(f.latitude_deg, 2, 'N', 'S') : ",",
                  valid ? Angle(f.longitude_deg, 3, 'E', 'W') : ",", f.speed_mps / 0.514444,
                  f.course_deg, f.utc.day, f.utc.month, f.utc.year % 100, valid ? 'A' : 'N'));
}

std::string Gsa(const NmeaFix& f, const std::string& talker) {
  std::string prns;
  for (int i = 0; i < 12; ++i)
    prns += i < static_cast<int>(f.prns.size()) ? fmt::format("{:02d},", f.prns[i]) : ",";
  const int mode = f.quality == 0 ? 1 : (f.satellites >= 4 ? 3 : 2);
  return NmeaSentence(
      fmt::format("{}GSA,A,{},{}{:.1f},{:.1f},{:.1f}", talker, mode, prns, f.pdop, f.hdop, f.vdop));
}

std::string Gst(const NmeaFix& f, const std::string& talker) {
  return NmeaSentence(fmt::format(
      "{}GST,{},{:.1f},{:.1f},{:.1f},0.0,{:.1f},{:.1f},{:.1f}", talker, Time(f.utc),
      f.sigma_range_rms_m, std::max(f.sigma_lat_m, f.sigma_lon_m),
      std::min(f.sigma_lat_m, f.sigma_lon_m), f.sigma_lat_m, f.sigma_lon_m, f.sigma_alt_m));
}

std::string Zda(const NmeaFix& f, const std::string& talker) {
  return NmeaSentence(fmt::format("{}ZDA,{},{:02d},{:02d},{:04d},00,00", talker, Time(f.utc),
                                  f.utc.day, f.utc.month, f.utc.year));
}

bool NmeaValid(const std::string& line) {
  if (line.size() < 6 || line[0] != '$') return false;
  const auto star = line.find('*');
  if (star == std::string::npos || star + 3 > line.size()) return false;
  if (line.compare(line.size() - 2, 2, "\r\n") != 0 || star + 5 != line.size()) return false;
  return line.substr(star + 1, 2) == NmeaChecksum(line.substr(1, star - 1));
}

}  // namespace sylva::sim
