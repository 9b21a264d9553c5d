#pragma once
// The payload's sync board: it takes the GNSS receiver's PPS and, after each edge, sends the
// receiver's RMC sentence for that second over serial to every listener (both computers and the
// LiDAR), which is how a chrony/gpsd setup or a Velodyne learns which second the edge marked.
// The listeners stamp the end of each line in their own clocks.

#include <string>
#include <vector>

#include "sim/sensors/gnss.hpp"
#include "system/msgs/time.hpp"

namespace sylva::sim {

struct SyncBoardConfig {
  double nmea_delay_s = 0.1;  // from the PPS edge to the first byte of the sentence
  int baud = 9600;            // 8N1: 10 bits a byte
  std::string Validate() const;
};

struct SyncMessage {
  msgs::TimeNs pps_true_ns = 0;  // the edge it labels (true time)
  msgs::TimeNs received_ns = 0;  // true time of the line's last byte at the listeners
  std::string sentence;          // the RMC line, CR LF included
};

// One message per PPS edge whose second has a receiver epoch (none while the receiver is silent).
std::vector<SyncMessage> SyncBoardNmea(const GnssRecord& gnss, const SyncBoardConfig& config);

}  // namespace sylva::sim
