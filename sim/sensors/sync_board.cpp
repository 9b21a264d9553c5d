#include "sim/sensors/sync_board.hpp"

#include <algorithm>
#include <sstream>

namespace sylva::sim {

std::string SyncBoardConfig::Validate() const {
  if (!(nmea_delay_s >= 0 && nmea_delay_s < 0.9))
    return "nmea_delay_s: must be in [0, 0.9) s (before the next edge)";
  if (!(baud >= 1200 && baud <= 921600)) return "baud: must be in [1200, 921600]";
  return {};
}

std::vector<SyncMessage> SyncBoardNmea(const GnssRecord& gnss, const SyncBoardConfig& c) {
  std::vector<SyncMessage> out;
  if (gnss.fixes.empty()) return out;
  const msgs::TimeNs t0 = gnss.fixes.front().stamp_ns;
  for (const msgs::PpsEdge& e : gnss.pps) {
    // The epoch at the edge's nominal second (the receiver's epochs are on a grid from t0).
    const msgs::TimeNs second =
        t0 + (e.stamp_ns - t0 + msgs::kNsPerSecond / 2) / msgs::kNsPerSecond * msgs::kNsPerSecond;
    const auto it =
        std::lower_bound(gnss.fixes.begin(), gnss.fixes.end(), second,
                         [](const msgs::GnssFix& f, msgs::TimeNs t) { return f.stamp_ns < t; });
    if (it == gnss.fixes.end() || it->stamp_ns != second) continue;  // the receiver was silent
    std::istringstream lines(it->nmea);
    for (std::string line; std::getline(lines, line);) {
      if (line.size() < 7 || line.compare(3, 3, "RMC") != 0) continue;
      line += '\n';  // getline dropped the LF; the CR is still there
      const double seconds_on_wire = 10.0 * static_cast<double>(line.size()) / c.baud;
      out.push_back(
          {e.stamp_ns, e.stamp_ns + msgs::SecondsToNs(c.nmea_delay_s + seconds_on_wire), line});
    }
  }
  return out;
}

}  // namespace sylva::sim
