#pragma once
// GNSS receiver (the VN-200's) at 5 Hz: a GPS constellation on circular orbits, lines of sight
// cast from the antenna through the forest with Embree, so satellite count, DOP, fix quality and
// error follow the sky actually visible (wood and ground block a signal, foliage attenuates it);
// multipath as a slowly varying bias that grows with the
// share of signals coming through foliage; no fix below four satellites. Fixes are WGS84 around
// a configurable origin (default: the thesis's Porto site) through GeographicLib, and NMEA text
// (GGA, RMC, GSA, GST, ZDA). PPS edges at 1 Hz with jitter.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "sim/flight/ground_truth.hpp"
#include "sim/sensors/nmea.hpp"
#include "sim/world/world.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::sim {

struct GnssConfig {
  double rate_hz = 5;
  double origin_lat_deg = 41.216917;  // Porto site (thesis: 41 13' 00.9" N, 8 31' 38.6" W)
  double origin_lon_deg = -8.527389;
  double origin_alt_m = 120;       // ellipsoidal height of the world origin
  double geoid_separation_m = 55;  // geoid above ellipsoid there (EGM96 ~55 m)
  UtcTime start_utc;               // UTC at t = 0
  int satellites = 31;             // GPS constellation size (6 planes, 55 deg inclination)
  double elevation_mask_deg = 10;
  double uere_m = 0.8;                // user equivalent range error, open sky (1 sigma)
  double foliage_uere_factor = 3.0;   // signals through foliage: noisier
  double error_time_constant_s = 30;  // Gauss-Markov correlation of the position error
  double multipath_bias_m = 2.0;      // bias scale when every signal comes through foliage
  double multipath_time_constant_s = 60;
  double pps_jitter_s = 20e-9;                                    // PPS edge jitter (1 sigma)
  Eigen::Vector3d antenna_in_body = Eigen::Vector3d(0, 0, 0.25);  // antenna on top
  std::string Validate() const;
};

struct SatelliteView {
  int prn = 0;
  double azimuth_deg = 0, elevation_deg = 0;
  enum class Sky { kClear, kFoliage, kBlocked } sky = Sky::kClear;
};

struct GnssTruth {
  msgs::TimeNs t_ns = 0;
  Eigen::Vector3d antenna_world = Eigen::Vector3d::Zero();  // true antenna position (ENU, m)
  Eigen::Vector3d error_enu = Eigen::Vector3d::Zero();      // fix minus truth (m)
  std::vector<SatelliteView> sky;                           // every satellite above the mask
  int clear = 0, foliage = 0, blocked = 0;
};

struct GnssRecord {
  std::vector<msgs::GnssFix> fixes;
  std::vector<GnssTruth> truth;
  std::vector<msgs::PpsEdge> pps;
  long no_fix = 0;  // epochs without a fix (fewer than four satellites, denial)
  long silent = 0;  // epochs dropped by a dropout perturbation
};

// Satellite directions (east, north, up unit vectors) above the horizon at time t for the origin.
std::vector<std::pair<int, Eigen::Vector3d>> SatelliteDirections(const GnssConfig& config,
                                                                 double t_s);

// Dilution of precision from unit line-of-sight vectors (ENU): (HDOP, VDOP, PDOP); infinite
// when fewer than four satellites or a degenerate geometry.
Eigen::Vector3d Dop(const std::vector<Eigen::Vector3d>& lines_of_sight);

// What the receiver suffers at an epoch (true time): sim/perturb says it from the scenario's
// perturbations (dropout, gnss_denial, noise), each inside its window.
struct GnssConditions {
  bool silent = false;       // no epoch at all: the receiver sends nothing
  bool denied = false;       // no fix (RMC status V, GGA quality 0)
  double noise_scale = 1.0;  // multiplies the UERE
};
using GnssConditionsAt = std::function<GnssConditions(msgs::TimeNs t_ns)>;

// `conditions` (optional): the receiver's conditions at each epoch; none, nominal throughout.
GnssRecord SimulateGnss(const World& world, const Trajectory& truth, const GnssConfig& config,
                        std::uint64_t seed, const GnssConditionsAt& conditions = {});

}  // namespace sylva::sim
