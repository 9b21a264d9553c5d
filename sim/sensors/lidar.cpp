#include "sim/sensors/lidar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "random/rng.hpp"
#include "sim/sensors/vlp32c.hpp"

namespace sylva::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kSequenceS = kFiringSequenceUs * 1e-6;
constexpr double kPairS = kFiringPairUs * 1e-6;

// One firing: where it starts, which way it goes (world and sensor frames), when.
struct Firing {
  Eigen::Vector3d origin_world, dir_world, dir_sensor;
  double t_s;
  int laser;
};

// Per-thread working buffers of Scan, kept between scans (allocating them afresh each scan costs
// page faults): one block's firings, rays and hits.
struct ScanScratch {
  std::vector<Firing> firings;
  std::vector<Eigen::Vector3d> origins, dirs;
  std::vector<RayHit> cast_hits;
};

// Sub-beams sampling a beam's footprint for dual returns: the axis and four rays at 0.7 of the
// half divergence, with the share of the pulse energy each carries.
constexpr int kSubBeams = 5;
constexpr double kSubWeight[kSubBeams] = {0.4, 0.15, 0.15, 0.15, 0.15};

// The firings of sequences [k0, k1), in firing order, each from the sensor pose at its own time.
void MakeFirings(const Trajectory& truth, const LidarConfig& config, long k0, long k1,
                 std::vector<Firing>* firings) {
  const msgs::TimeNs origin_ns = truth.empty() ? 0 : truth.front().t_ns;
  const auto& beams = Vlp32cBeams();
  firings->resize(static_cast<std::size_t>(k1 - k0) * kVlp32cLasers);
  // Laser c sits at head azimuth + offset_c + (turn during its pair's delay): a constant angle
  // per laser, so one sincos per sequence serves all 32 (angle sum).
  std::array<double, kVlp32cLasers> cos_el, sin_el, cos_off, sin_off;
  for (int c = 0; c < kVlp32cLasers; ++c) {
    const double off =
        (beams[c].azimuth_offset_deg + 360.0 * config.rotation_hz * (c / 2) * kPairS) * kDeg;
    cos_el[c] = std::cos(beams[c].elevation_deg * kDeg),
    sin_el[c] = std::sin(beams[c].elevation_deg * kDeg);
    cos_off[c] = std::cos(off), sin_off[c] = std::sin(off);
  }
  // The sensor's pose (rotation, origin) at a sequence's start.
  const auto sensor_pose = [&](long k) {
    const BodyState b = Interpolate(truth, origin_ns + msgs::SecondsToNs(k * kSequenceS));
    const Eigen::Matrix3d R = b.q_world_body.toRotationMatrix();
    return std::make_pair(Eigen::Matrix3d(R * config.T_body_lidar.linear()),
                          Eigen::Vector3d(b.p_world_body + R * config.T_body_lidar.translation()));
  };
  auto next = sensor_pose(k0);
  for (long k = k0; k < k1; ++k) {
    // Poses at this sequence's start and the next; each firing pair in between is interpolated
    // linearly (the sensor turns by ~1e-5 rad in a 55 us sequence: the rotation's lerp is off
    // orthonormal by ~1e-10).
    const auto a = next;
    next = sensor_pose(k + 1);
    const double head = 2 * M_PI * std::fmod(config.rotation_hz * k * kSequenceS, 1.0);
    const double ch = std::cos(head), sh = std::sin(head);
    for (int pair = 0; pair < kVlp32cLasers / 2; ++pair) {
      const double w = pair * kPairS / kSequenceS;
      const Eigen::Matrix3d R_world_lidar = a.first + w * (next.first - a.first);
      const Eigen::Vector3d o = a.second + w * (next.second - a.second);
      const double t = k * kSequenceS + pair * kPairS;
      for (int laser = 2 * pair; laser < 2 * pair + 2; ++laser) {
        const double ca = ch * cos_off[laser] - sh * sin_off[laser],
                     sa = sh * cos_off[laser] + ch * sin_off[laser];
        const Eigen::Vector3d d(cos_el[laser] * ca, -cos_el[laser] * sa, sin_el[laser]);
        (*firings)[(k - k0) * kVlp32cLasers + laser] = {o, R_world_lidar * d, d, t, laser};
      }
    }
  }
}

// Casts the rays of `seqs` consecutive sequences (their 32 x seqs firings from `firings`) laser by
// laser: 16 rays 0.2 deg apart from almost the same point make coherent packets. Sub-beam j of the
// firing of sequence s and laser c is ray j * n + c * seqs + s (n = 32 seqs).
void CastBlock(const RayCaster& rays, const LidarConfig& config, const Firing* firings,
               std::size_t seqs, int sub, ScanScratch* scratch) {
  const std::size_t n = seqs * kVlp32cLasers;
  const double spread = 0.7 * 0.5 * config.divergence_mrad * 1e-3;
  scratch->origins.resize(n * sub);
  scratch->dirs.resize(n * sub);
  for (int j = 0; j < sub; ++j) {
    for (int c = 0; c < kVlp32cLasers; ++c) {
      for (std::size_t k = 0; k < seqs; ++k) {
        const Firing& f = firings[k * kVlp32cLasers + c];
        Eigen::Vector3d d = f.dir_world;
        if (j > 0) {
          // Sub-beams across the beam: horizontal (about the spin axis) and its perpendicular.
          const Eigen::Vector3d u = f.dir_world.cross(Eigen::Vector3d::UnitZ()).normalized();
          const Eigen::Vector3d v = u.cross(f.dir_world).normalized();
          const Eigen::Vector3d off = j == 1   ? u
                                      : j == 2 ? Eigen::Vector3d(-u)
                                      : j == 3 ? v
                                               : Eigen::Vector3d(-v);
          d = (f.dir_world + spread * off).normalized();
        }
        const std::size_t ray = j * n + c * seqs + k;
        scratch->origins[ray] = f.origin_world;
        scratch->dirs[ray] = d;
      }
    }
  }
  rays.CastBatch(scratch->origins, scratch->dirs, config.max_range_m, &scratch->cast_hits,
                 /*coherent=*/true);
}

// A scan's frame stamped at the true time of its first firing, with room for the points of its
// `rays` firings.
LidarFrame StartFrame(msgs::TimeNs true_stamp_ns, std::size_t rays, bool dual_return) {
  LidarFrame frame;
  frame.true_stamp_ns = true_stamp_ns;
  frame.scan.stamp_ns = frame.true_stamp_ns;  // the LiDAR's own clock is applied by sim/clocks
  frame.scan.frame = "lidar";
  frame.stats.rays = static_cast<long>(rays);
  // At most one return per firing (two in dual mode): one allocation, not a chain of growths.
  frame.scan.points.reserve(rays * (dual_return ? 2 : 1));
  frame.truth.reserve(frame.scan.points.capacity());
  return frame;
}

}  // namespace

double RangeNoiseSigma(double sigma_m, double range_noise_pct, double range_m) {
  return std::hypot(sigma_m, 0.01 * range_noise_pct * range_m);
}

std::string LidarConfig::Validate() const {
  if (!(rotation_hz >= 5 && rotation_hz <= 20))
    return "rotation_hz: must be in [5, 20] (VLP-32C: 300-1200 rpm)";
  if (!(max_range_m > 1 && max_range_m <= 300)) return "max_range_m: must be in (1, 300]";
  if (!(min_range_m >= 0 && min_range_m < max_range_m))
    return "min_range_m: must be in [0, max_range_m)";
  if (!(range_sigma_m >= 0 && range_sigma_m <= 1)) return "range_sigma_m: must be in [0, 1]";
  if (!(intensity_half_range_m > 0)) return "intensity_half_range_m: must be > 0";
  if (!(dropout_strength_scale > 0)) return "dropout_strength_scale: must be > 0";
  if (!(divergence_mrad >= 0 && divergence_mrad <= 20))
    return "divergence_mrad: must be in [0, 20]";
  return {};
}

Eigen::Vector3d LidarSimulator::BeamDirection(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * kDeg, a = azimuth_deg * kDeg;
  return {std::cos(e) * std::cos(a), -std::cos(e) * std::sin(a), std::sin(e)};
}

LidarSimulator::LidarSimulator(const World& world, const LidarConfig& config, std::uint64_t seed)
    : world_(world), config_(config), seed_(seed) {
  if (std::string err = config_.Validate(); !err.empty())
    throw std::invalid_argument("lidar." + err);
  const auto& f = world_.forest();
  for (const auto& o : f.objects) {
    for (const auto& p : o.parts) {
      part_reflectivity_.push_back(f.materials.at(p.material).lidar_903);
      part_class_.push_back(o.cls);
    }
  }
  terrain_reflectivity_ = f.materials.at(f.terrain.material).lidar_903;
}

int LidarSimulator::ScanCount(const Trajectory& truth) const {
  if (truth.empty()) return 0;
  const double duration = msgs::NsToSeconds(truth.back().t_ns - truth.front().t_ns);
  return static_cast<int>(std::floor(duration * config_.rotation_hz + 1e-9));
}

void LidarSimulator::Emit(const Return& r, double measured, const Eigen::Vector3d& dir, int laser,
                          double t_off, std::uint8_t kind, LidarFrame* frame) const {
  const double falloff = 1.0 / (1.0 + std::pow(r.range / config_.intensity_half_range_m, 2));
  msgs::LidarPoint p;
  const Eigen::Vector3d xyz = measured * dir;
  p.x = static_cast<float>(xyz.x());
  p.y = static_cast<float>(xyz.y());
  p.z = static_cast<float>(xyz.z());
  p.intensity =
      static_cast<float>(std::clamp(std::round(255.0 * r.strength * falloff), 0.0, 255.0));
  p.ring = static_cast<std::uint16_t>(laser);
  p.time_offset_s = static_cast<float>(t_off);
  frame->scan.points.push_back(p);
  frame->truth.push_back({r.object, r.cls, static_cast<float>(r.range), kind});
  ++frame->stats.returns;
}

// Dual return: echoes within 0.5 m merge into one return (the pulse is ~3 ns long), which keeps
// the energy-weighted range and the object that reflected most. `returns` is sorted by range.
void LidarSimulator::MergeEchoes(std::vector<Return>* returns, std::vector<Return>* merged) {
  std::sort(returns->begin(), returns->end(),
            [](const Return& a, const Return& b) { return a.range < b.range; });
  merged->clear();
  for (const Return& r : *returns) {
    if (!merged->empty() && r.range - merged->back().range < 0.5) {
      Return& m = merged->back();
      const double e = m.strength + r.strength;
      if (r.strength > m.strength) m.object = r.object, m.cls = r.cls;
      m.range = (m.range * m.strength + r.range * r.strength) / std::max(e, 1e-12);
      m.strength = e;
    } else {
      merged->push_back(r);
    }
  }
  returns->swap(*merged);
}

void LidarSimulator::EmitFiring(const std::vector<Return>& returns,
                                const Eigen::Vector3d& dir_sensor, int laser, double t_off,
                                random::Rng* rng,
                                std::vector<std::pair<const Return*, std::uint8_t>>* emit,
                                LidarFrame* frame) const {
  // Strongest return; in dual mode also the last (or, when they coincide, the second
  // strongest).
  emit->clear();
  const Return* strongest =
      &*std::max_element(returns.begin(), returns.end(),
                         [](const Return& a, const Return& b) { return a.strength < b.strength; });
  emit->push_back({strongest, config_.dual_return ? 1 : 0});
  if (config_.dual_return && returns.size() > 1) {
    const Return* last = &returns.back();
    if (last == strongest) {
      const Return* second = nullptr;
      for (const Return& r : returns)
        if (&r != strongest && (!second || r.strength > second->strength)) second = &r;
      last = second;
    }
    emit->push_back({last, 2});
  }
  for (const auto& [r, kind] : *emit) {
    const double s = r->strength * std::pow(100.0 / std::max(r->range, 1e-3), 2);
    // Kept with probability 1 - exp(-s / scale). Beyond 40, exp is under half an ulp of 1, so
    // the keep probability is exactly 1.0 and no uniform draw reaches it: the same outcome
    // without exp's slow underflow path (the draw is still made, keeping the stream).
    const double x = s / config_.dropout_strength_scale;
    const double u = rng->Uniform();
    if (x < 40 && u >= 1.0 - std::exp(-x)) {
      ++frame->stats.dropped;
      continue;
    }
    const double sigma = config_.range_sigma_m;
    const double measured = std::max(0.0, r->range + rng->Normal(0.0, sigma));
    if (measured < config_.min_range_m) {
      ++frame->stats.out_of_range;
      continue;
    }
    Emit(*r, measured, dir_sensor, laser, t_off, kind, frame);
  }
}

LidarFrame LidarSimulator::Scan(const Trajectory& truth, int index,
                                const std::vector<AgentSet>* agents) const {
  const double period = 1.0 / config_.rotation_hz;
  const long k0 = static_cast<long>(std::ceil(index * period / kSequenceS - 1e-9));
  const long k1 = static_cast<long>(std::ceil((index + 1) * period / kSequenceS - 1e-9));
  const double t0 = k0 * kSequenceS;
  const msgs::TimeNs origin_ns = truth.empty() ? 0 : truth.front().t_ns;

  LidarFrame frame =
      StartFrame(origin_ns + msgs::SecondsToNs(t0),
                 static_cast<std::size_t>(k1 - k0) * kVlp32cLasers, config_.dual_return);
  thread_local ScanScratch scratch;
  std::vector<Firing>& firings = scratch.firings;  // of one block
  const int sub = config_.dual_return ? kSubBeams : 1;

  random::Rng rng(seed_, "sim.lidar.scan." + std::to_string(index));
  static const std::vector<AgentSet> kNoAgents;
  const std::vector<AgentSet>& walkers = agents ? *agents : kNoAgents;
  std::vector<Return> returns, merged;  // reused across firings (no allocation per firing)
  std::vector<std::pair<const Return*, std::uint8_t>> emit;
  // Blocks of 16 sequences are made, cast, then their firings processed in firing order (the
  // random stream's), while the block's firings, rays and hits are still in cache.
  constexpr long kBlockSequences = 16;
  for (long b0 = k0; b0 < k1; b0 += kBlockSequences) {
    const long b1 = std::min(k1, b0 + kBlockSequences);
    MakeFirings(truth, config_, b0, b1, &firings);
    const std::size_t n = firings.size(), seqs = n / kVlp32cLasers;
    CastBlock(world_.rays(), config_, firings.data(), seqs, sub, &scratch);
    for (std::size_t i = 0; i < n; ++i) {
      const Firing& f = firings[i];
      // Ray slot of the firing in its block: laser by laser, then sequence by sequence.
      const std::size_t slot = i % kVlp32cLasers * seqs + i / kVlp32cLasers;
      returns.clear();
      const msgs::TimeNs t_fire =
          walkers.empty() ? 0 : origin_ns + msgs::SecondsToNs(f.t_s);  // for agents only
      for (int j = 0; j < sub; ++j) {
        const RayHit& h = scratch.cast_hits[j * n + slot];
        const Eigen::Vector3d& ray_dir = scratch.dirs[j * n + slot];
        // Dynamic agents in front of the static scene take the return.
        std::optional<AgentHit> agent;
        double agent_rho = 0;
        for (const AgentSet& set : walkers) {
          const double reach = agent   ? agent->distance
                               : h.hit ? std::min(h.distance, config_.max_range_m)
                                       : config_.max_range_m;
          if (auto a = set.Intersect(f.origin_world, ray_dir, reach, t_fire))
            agent = a, agent_rho = set.reflectivity();
        }
        if (agent) {
          const double cos_inc = std::abs(agent->normal.dot(ray_dir));
          returns.push_back({agent->distance, (sub > 1 ? kSubWeight[j] : 1.0) * agent_rho * cos_inc,
                             agent->id, scenes::SemanticClass::kOther});
          continue;
        }
        if (!h.hit || h.distance > config_.max_range_m) continue;
        const double rho = h.part < 0 ? terrain_reflectivity_ : part_reflectivity_[h.part];
        const double cos_inc = std::abs(h.normal.dot(ray_dir));
        const scenes::SemanticClass cls =
            h.part < 0 ? scenes::SemanticClass::kGround : part_class_[h.part];
        returns.push_back(
            {h.distance, (sub > 1 ? kSubWeight[j] : 1.0) * rho * cos_inc, h.object_id, cls});
      }
      if (returns.empty()) {
        ++frame.stats.out_of_range;
        continue;
      }
      if (sub > 1) MergeEchoes(&returns, &merged);
      EmitFiring(returns, f.dir_sensor, f.laser, f.t_s - t0, &rng, &emit, &frame);
    }
  }
  return frame;
}

}  // namespace sylva::sim
