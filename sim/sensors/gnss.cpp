#include "sim/sensors/gnss.hpp"

#include <Eigen/Dense>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "random/rng.hpp"

namespace sylva::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kGpsOrbitRadius_m = 26'559'700;  // semi-major axis
constexpr double kGpsPeriod_s = 43'082;           // half a sidereal day
constexpr double kEarthRate_radps = 7.2921151467e-5;

// One first-order Gauss-Markov process per axis: x' = -x / tau + w.
struct GaussMarkov {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  void Step(const Eigen::Vector3d& sigma, double tau, double dt, random::Rng* rng) {
    const double phi = std::exp(-dt / tau);
    for (int i = 0; i < 3; ++i)
      x[i] = phi * x[i] + std::sqrt(1 - phi * phi) * rng->Normal(0, sigma[i]);
  }
};

}  // namespace

std::string GnssConfig::Validate() const {
  if (!(rate_hz > 0 && rate_hz <= 20)) return "rate_hz: must be in (0, 20]";
  if (!(std::abs(origin_lat_deg) < 85)) return "origin_lat_deg: must be in (-85, 85)";
  if (!(std::abs(origin_lon_deg) <= 180)) return "origin_lon_deg: must be in [-180, 180]";
  if (!(satellites >= 4 && satellites <= 32)) return "satellites: must be in [4, 32]";
  if (!(elevation_mask_deg >= 0 && elevation_mask_deg < 60))
    return "elevation_mask_deg: must be in [0, 60)";
  if (!(uere_m > 0 && foliage_uere_factor >= 1))
    return "uere_m: must be > 0 (and foliage_uere_factor >= 1)";
  if (!(error_time_constant_s > 0 && multipath_time_constant_s > 0))
    return "error_time_constant_s: time constants must be > 0";
  if (!(multipath_bias_m >= 0 && pps_jitter_s >= 0)) return "multipath_bias_m: must be >= 0";
  return {};
}

std::vector<std::pair<int, Eigen::Vector3d>> SatelliteDirections(const GnssConfig& c, double t_s) {
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  double ox, oy, oz;
  earth.Forward(c.origin_lat_deg, c.origin_lon_deg, c.origin_alt_m, ox, oy, oz);
  const Eigen::Vector3d origin(ox, oy, oz);
  const double lat = c.origin_lat_deg * kDeg, lon = c.origin_lon_deg * kDeg;
  const Eigen::Vector3d east(-std::sin(lon), std::cos(lon), 0);
  const Eigen::Vector3d north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon),
                              std::cos(lat));
  const Eigen::Vector3d up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                           std::sin(lat));
  // Start time shifts the constellation: seconds of the UTC day (fixed epoch otherwise).
  const double t = t_s + c.start_utc.hour * 3600.0 + c.start_utc.minute * 60.0 +
                   c.start_utc.second + 86400.0 * (c.start_utc.day + 31 * c.start_utc.month);
  std::vector<std::pair<int, Eigen::Vector3d>> out;
  const int planes = 6;
  for (int k = 0; k < c.satellites; ++k) {
    const int plane = k % planes, slot = k / planes;
    const double raan = plane * 2 * M_PI / planes;
    const double u = 2 * M_PI * (t / kGpsPeriod_s) +
                     slot * 2 * M_PI / std::ceil(c.satellites / double(planes)) + plane * 0.4;
    const double inc = 55 * kDeg;
    // Orbit in inertial axes, then into Earth-fixed axes by the Earth's rotation.
    const Eigen::Vector3d r_orbit(std::cos(u), std::sin(u), 0);
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(raan - kEarthRate_radps * t, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(inc, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector3d sat = kGpsOrbitRadius_m * (R * r_orbit);
    const Eigen::Vector3d los = (sat - origin).normalized();
    const Eigen::Vector3d enu(los.dot(east), los.dot(north), los.dot(up));
    if (enu.z() > std::sin(c.elevation_mask_deg * kDeg)) out.push_back({k + 1, enu});
  }
  return out;
}

Eigen::Vector3d Dop(const std::vector<Eigen::Vector3d>& los) {
  const double inf = std::numeric_limits<double>::infinity();
  if (los.size() < 4) return {inf, inf, inf};
  Eigen::MatrixXd G(los.size(), 4);
  for (std::size_t i = 0; i < los.size(); ++i) G.row(i) << -los[i].transpose(), 1.0;
  const Eigen::Matrix4d N = G.transpose() * G;
  Eigen::FullPivLU<Eigen::Matrix4d> lu(N);
  if (!lu.isInvertible() || lu.rcond() < 1e-9) return {inf, inf, inf};
  const Eigen::Matrix4d Q = lu.inverse();
  return {std::sqrt(Q(0, 0) + Q(1, 1)), std::sqrt(Q(2, 2)), std::sqrt(Q(0, 0) + Q(1, 1) + Q(2, 2))};
}

namespace {

// What the signal from `dir` passes through on its way down to `antenna` (the canopy is within
// 100 m): wood, rock or ground block it; foliage attenuates it, and more than two crowns block it
// too.
SatelliteView::Sky SkyTowards(const World& world, const Eigen::Vector3d& antenna,
                              const Eigen::Vector3d& dir) {
  int crowns = 0;
  bool blocked = false;
  double from = 0.0;
  for (int pass = 0; pass < 4 && !blocked; ++pass) {
    const RayHit h = world.rays().Cast(antenna, dir, from, 100.0);
    if (!h.hit) break;
    const scenes::Object* o = world.forest().FindObject(h.object_id);
    if (!o || o->cls != scenes::SemanticClass::kCanopy) blocked = true;
    if (++crowns > 2) blocked = true;
    from = h.distance + 1.0;  // past this clump (clumps are a metre or more across)
  }
  return blocked      ? SatelliteView::Sky::kBlocked
         : crowns > 0 ? SatelliteView::Sky::kFoliage
                      : SatelliteView::Sky::kClear;
}

// The satellites a fix uses: those not blocked.
struct UsedSatellites {
  std::vector<Eigen::Vector3d> dirs;  // line of sight, ENU
  std::vector<int> prns;
  double weight = 0;  // how many come through foliage
};

// Every satellite above the mask at t_s seen from tr->antenna_world: its view into tr->sky, its
// sky counted in tr; returns those used.
UsedSatellites TraceSky(const World& world, const GnssConfig& c, double t_s, GnssTruth* tr) {
  UsedSatellites used;
  for (const auto& [prn, dir] : SatelliteDirections(c, t_s)) {
    SatelliteView v;
    v.prn = prn;
    v.azimuth_deg = std::atan2(dir.x(), dir.y()) / kDeg;
    v.elevation_deg = std::asin(dir.z()) / kDeg;
    v.sky = SkyTowards(world, tr->antenna_world, dir);
    ++(v.sky == SatelliteView::Sky::kBlocked   ? tr->blocked
       : v.sky == SatelliteView::Sky::kFoliage ? tr->foliage
                                               : tr->clear);
    if (v.sky != SatelliteView::Sky::kBlocked) {
      used.dirs.push_back(dir);
      used.prns.push_back(prn);
      used.weight += v.sky == SatelliteView::Sky::kFoliage ? 1.0 : 0.0;
    }
    tr->sky.push_back(v);
  }
  return used;
}

// The receiver's message at t (t0: the first) for the antenna position `measured` (ENU around the
// origin) moving at `velocity`: its fix, or without one an invalid fix, and its NMEA sentences.
msgs::GnssFix FixMessage(const GnssConfig& c, const GeographicLib::LocalCartesian& enu,
                         msgs::TimeNs t, msgs::TimeNs t0, bool fix, const UsedSatellites& used,
                         const Eigen::Vector3d& dop, const Eigen::Vector3d& sigma, double uere,
                         const Eigen::Vector3d& measured, const Eigen::Vector3d& velocity) {
  msgs::GnssFix f;
  f.stamp_ns = t;
  double lat = 0, lon = 0, h = 0;
  enu.Reverse(measured.x(), measured.y(), measured.z(), lat, lon, h);
  NmeaFix n;
  n.utc = AddSeconds(c.start_utc, msgs::NsToSeconds(t - t0));
  n.quality = fix ? 1 : 0;
  n.satellites = static_cast<int>(used.dirs.size());
  n.prns = used.prns;
  n.hdop = fix ? dop.x() : 99.9;
  n.vdop = fix ? dop.y() : 99.9;
  n.pdop = fix ? dop.z() : 99.9;
  if (fix) {
    f.latitude_deg = n.latitude_deg = lat;
    f.longitude_deg = n.longitude_deg = lon;
    f.altitude_m = h;
    n.altitude_msl_m = h - c.geoid_separation_m;
    n.geoid_separation_m = c.geoid_separation_m;
    n.speed_mps = velocity.head<2>().norm();
    n.course_deg = std::fmod(std::atan2(velocity.x(), velocity.y()) / kDeg + 360.0, 360.0);
    n.sigma_lat_m = sigma.y(), n.sigma_lon_m = sigma.x(), n.sigma_alt_m = sigma.z(),
    n.sigma_range_rms_m = uere;
    f.sigma_enu_m = sigma;
  }
  f.quality = n.quality;
  f.satellites = n.satellites;
  f.hdop = n.hdop;
  f.nmea = Gga(n) + Rmc(n) + Gsa(n) + Gst(n) + Zda(n);
  return f;
}

}  // namespace

GnssRecord SimulateGnss(const World& world, const Trajectory& truth, const GnssConfig& c,
                        std::uint64_t seed, const GnssConditionsAt& conditions) {
  if (std::string e = c.Validate(); !e.empty()) throw std::invalid_argument("gnss." + e);
  GnssRecord rec;
  if (truth.empty()) return rec;
  const random::Rng root(seed, "sim.gnss");
  random::Rng noise = root.Fork("noise"), pps_rng = root.Fork("pps");
  const GeographicLib::LocalCartesian enu(c.origin_lat_deg, c.origin_lon_deg, c.origin_alt_m);
  GaussMarkov error, multipath;
  const double dt = 1.0 / c.rate_hz;
  const msgs::TimeNs t0 = truth.front().t_ns, t_end = truth.back().t_ns;
  Eigen::Vector3d last_pos = Eigen::Vector3d::Zero();
  for (long k = 0;; ++k) {
    const msgs::TimeNs t = t0 + msgs::SecondsToNs(k * dt);
    if (t > t_end) break;
    const GnssConditions now = conditions ? conditions(t) : GnssConditions{};
    if (now.silent) {
      ++rec.silent;
      continue;
    }
    const BodyState s = Interpolate(truth, t);
    GnssTruth tr;
    tr.t_ns = t;
    tr.antenna_world = s.p_world_body + s.q_world_body * c.antenna_in_body;
    const UsedSatellites used = TraceSky(world, c, msgs::NsToSeconds(t - t0), &tr);
    const Eigen::Vector3d dop = Dop(used.dirs);
    const bool fix = used.dirs.size() >= 4 && std::isfinite(dop.x()) && !now.denied;
    const double foliage_share = used.dirs.empty() ? 1.0 : used.weight / used.dirs.size();
    const double uere =
        c.uere_m * (1.0 + (c.foliage_uere_factor - 1.0) * foliage_share) * now.noise_scale;
    const Eigen::Vector3d sigma(uere * dop.x() / std::sqrt(2.0), uere * dop.x() / std::sqrt(2.0),
                                uere * dop.y());
    if (fix) {
      error.Step(sigma, c.error_time_constant_s, dt, &noise);
      multipath.Step(Eigen::Vector3d::Constant(c.multipath_bias_m * foliage_share),
                     c.multipath_time_constant_s, dt, &noise);
    }
    tr.error_enu = fix ? Eigen::Vector3d(error.x + multipath.x) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d measured = tr.antenna_world + tr.error_enu;
    const Eigen::Vector3d velocity =
        k > 0 ? Eigen::Vector3d((measured - last_pos) / dt) : Eigen::Vector3d::Zero();
    if (!fix) ++rec.no_fix;
    last_pos = measured;
    rec.fixes.push_back(FixMessage(c, enu, t, t0, fix, used, dop, sigma, uere, measured, velocity));
    rec.truth.push_back(tr);
  }
  // PPS: the rising edge at every whole second of true time, with jitter.
  for (long second = 0; t0 + second * msgs::kNsPerSecond <= t_end; ++second) {
    rec.pps.push_back(
        {t0 + second * msgs::kNsPerSecond + msgs::SecondsToNs(pps_rng.Normal(0, c.pps_jitter_s)),
         "gnss"});
  }
  return rec;
}

}  // namespace sylva::sim
