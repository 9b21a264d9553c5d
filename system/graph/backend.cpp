#include "system/graph/backend.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <initializer_list>
#include <optional>

#include "system/graph/factors.hpp"
#include "system/lio/scan_matcher.hpp"
#include "system/lio/so3.hpp"
#include "system/msgs/time.hpp"

namespace sylva::graph {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Node {
  msgs::TimeNs stamp = 0;
  double q[4] = {0, 0, 0, 1};  // x y z w
  double p[3] = {0, 0, 0}, v[3] = {0, 0, 0}, bg[3] = {0, 0, 0}, ba[3] = {0, 0, 0};
  Eigen::Isometry3d T_frontend = Eigen::Isometry3d::Identity();
  std::shared_ptr<const lio::KeyframeFeatures> features;

  Eigen::Isometry3d Pose() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    return T;
  }
  void SetPose(const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond Q =
        Eigen::Quaterniond(T.linear()).normalized();  // unit, as the manifold assumes
    q[0] = Q.x(), q[1] = Q.y(), q[2] = Q.z(), q[3] = Q.w();
    for (int k = 0; k < 3; ++k) p[k] = T.translation()[k];
  }
  double* Block(int k) { return k == 0 ? q : k == 1 ? p : k == 2 ? v : k == 3 ? bg : ba; }
};

enum class FactorKind { kPrior, kImu, kOdometry, kGps, kLoop };

struct Factor {
  FactorKind kind;
  std::unique_ptr<ceres::CostFunction> cost;
  std::unique_ptr<ceres::LossFunction> loss;
  std::vector<int> nodes;  // keyframe indices it touches
  std::vector<std::pair<int, int>>
      blocks;  // (node, block) per parameter; node -1: the GPS alignment
};

ceres::LossFunction* MakeLoss(Kernel kernel, double scale) {
  switch (kernel) {
    case Kernel::kHuber:
      return new ceres::HuberLoss(scale);
    case Kernel::kCauchy:
      return new ceres::CauchyLoss(scale);
    case Kernel::kNone:
      break;
  }
  return nullptr;
}

struct GnssPoint {
  msgs::TimeNs stamp = 0;
  Eigen::Vector3d enu, sigma;
};

}  // namespace

struct Backend::Impl {
  Impl(const Eigen::Isometry3d& T, const BackendConfig& c) : T_body_lidar(T), cfg(c) {}

  Eigen::Isometry3d T_body_lidar;
  BackendConfig cfg;
  BackendStats stats;
  std::deque<std::unique_ptr<Node>> nodes;  // stable addresses for Ceres
  std::vector<std::unique_ptr<Factor>> factors;
  std::vector<std::vector<int>> factors_of_node;
  ceres::EigenQuaternionManifold quaternion_manifold;
  std::deque<msgs::ImuSample> imu;
  std::optional<GeographicLib::LocalCartesian> enu_origin;
  std::deque<GnssPoint> gnss;
  std::vector<std::pair<int, GnssPoint>> gps_pairs;  // keyframe and its interpolated fix
  double align[4] = {0, 0, 0, 0};                    // yaw, tx, ty, tz
  double position_variance = 0;                      // along the chain since the last GPS factor
  double heading_variance = 0;
  int gps_since_global = 0;
  int next_gps_node = 0;  // the first keyframe not yet paired with the fixes
  msgs::TimeNs last_loop_attempt = 0;
  bool attempted_loop = false;

  void AddFactor(FactorKind kind, ceres::CostFunction* cost, ceres::LossFunction* loss,
                 std::vector<std::pair<int, int>> blocks) {
    auto f = std::make_unique<Factor>();
    f->kind = kind;
    f->cost.reset(cost);
    f->loss.reset(loss);
    f->blocks = std::move(blocks);
    for (const auto& [n, b] : f->blocks) {
      if (n >= 0 && std::find(f->nodes.begin(), f->nodes.end(), n) == f->nodes.end())
        f->nodes.push_back(n);
    }
    const int id = static_cast<int>(factors.size());
    for (int n : f->nodes) factors_of_node[n].push_back(id);
    factors.push_back(std::move(f));
  }

  double* BlockPtr(const std::pair<int, int>& nb) {
    return nb.first < 0 ? align : nodes[nb.first]->Block(nb.second);
  }

  // Optimises nodes [first, end) with every factor that touches one of them (others held fixed).
  bool Solve(int first, int iterations, bool align_free) {
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    const int n = static_cast<int>(nodes.size());
    std::vector<char> used(factors.size(), 0);
    std::vector<double*> constant;
    for (int k = first; k < n; ++k) {
      for (int id : factors_of_node[k]) {
        if (used[id]) continue;
        used[id] = 1;
        const Factor& f = *factors[id];
        std::vector<double*> blocks;
        for (const auto& nb : f.blocks) blocks.push_back(BlockPtr(nb));
        problem.AddResidualBlock(f.cost.get(), f.loss.get(), blocks);
        for (const auto& nb : f.blocks) {
          if (nb.first >= 0 && nb.second == 0)
            problem.SetManifold(BlockPtr(nb), &quaternion_manifold);
          // Older states are held fixed, except the velocity of the state just before the window:
          // fixed, a velocity estimated from too little data would hold the window to it through
          // the IMU factor (the smoother has no marginal prior to say how uncertain it is).
          const bool boundary_velocity =
              f.kind == FactorKind::kImu && nb.first == first - 1 && nb.second == 2;
          if ((nb.first >= 0 && nb.first < first && !boundary_velocity) ||
              (nb.first < 0 && !align_free))
            constant.push_back(BlockPtr(nb));
        }
      }
    }
    if (problem.NumResidualBlocks() == 0) return true;
    for (double* b : constant) problem.SetParameterBlockConstant(b);
    // Keep the previous estimates: restored if the solve fails or leaves a non-finite value.
    const int saved_from = std::max(0, first - 1);  // the boundary velocity may move too
    std::vector<Node> saved;
    for (int k = saved_from; k < n; ++k) saved.push_back(*nodes[k]);
    double saved_align[4];
    std::copy(align, align + 4, saved_align);

    ceres::Solver::Options so;
    so.max_num_iterations = iterations;
    so.num_threads = 1;
    so.linear_solver_type = n - first > 40 ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    bool finite = std::isfinite(summary.final_cost) && summary.termination_type != ceres::FAILURE;
    for (int k = saved_from; k < n && finite; ++k) {
      for (int b = 0; b < 5 && finite; ++b) {
        const int len = b == 0 ? 4 : 3;
        for (int i = 0; i < len; ++i) finite = finite && std::isfinite(nodes[k]->Block(b)[i]);
      }
    }
    for (double a : align) finite = finite && std::isfinite(a);
    if (!finite) {
      for (int k = saved_from; k < n; ++k) *nodes[k] = saved[k - saved_from];
      std::copy(saved_align, saved_align + 4, align);
      ++stats.failed_solves;
      return false;
    }
    return true;
  }

  // GNSS: interpolated fixes for keyframes whose stamp the fixes now bracket.
  void MatchGnss() {
    for (; next_gps_node < static_cast<int>(nodes.size()); ++next_gps_node) {
      const int k = next_gps_node;
      const Node& nd = *nodes[k];
      if (gnss.empty() || gnss.back().stamp < nd.stamp) break;  // wait for a later fix
      for (std::size_t i = 1; i < gnss.size(); ++i) {
        const GnssPoint& a = gnss[i - 1];
        const GnssPoint& b = gnss[i];
        if (!(a.stamp <= nd.stamp && nd.stamp <= b.stamp)) continue;
        if (msgs::NsToSeconds(b.stamp - a.stamp) > cfg.gps.max_gap_s) break;
        const double w =
            b.stamp > a.stamp ? static_cast<double>(nd.stamp - a.stamp) / (b.stamp - a.stamp) : 0;
        GnssPoint g;
        g.stamp = nd.stamp;
        g.enu = (1 - w) * a.enu + w * b.enu;
        g.sigma = a.sigma.cwiseMax(b.sigma);
        gps_pairs.emplace_back(k, g);
        break;
      }
    }
  }

  Eigen::Vector3d Antenna(int k) const { return nodes[k]->Pose() * cfg.gps.antenna_in_body; }

  // Closed-form yaw + translation from world to ENU (2-D Kabsch on the horizontal positions).
  bool TryAlign() {
    if (gps_pairs.size() < 5) return false;
    // Spread: the diagonal of the fixes' horizontal bounding box.
    Eigen::Vector2d lo = gps_pairs.front().second.enu.head<2>(), hi = lo;
    for (const auto& [k, g] : gps_pairs)
      lo = lo.cwiseMin(g.enu.head<2>()), hi = hi.cwiseMax(g.enu.head<2>());
    if ((hi - lo).norm() < cfg.gps.align_spread_m) return false;
    Eigen::Vector3d mw = Eigen::Vector3d::Zero(), me = Eigen::Vector3d::Zero();
    for (const auto& [k, g] : gps_pairs) mw += Antenna(k), me += g.enu;
    mw /= gps_pairs.size(), me /= gps_pairs.size();
    double sxx = 0, sxy = 0;
    for (const auto& [k, g] : gps_pairs) {
      const Eigen::Vector2d a = (Antenna(k) - mw).head<2>(), b = (g.enu - me).head<2>();
      sxx += a.dot(b);
      sxy += a.x() * b.y() - a.y() * b.x();
    }
    const double yaw = std::atan2(sxy, sxx);
    const Eigen::Vector2d t = me.head<2>() - Eigen::Rotation2Dd(yaw) * mw.head<2>();
    align[0] = yaw, align[1] = t.x(), align[2] = t.y(), align[3] = me.z() - mw.z();
    stats.gps_aligned = true;
    return true;
  }

  // Adds GPS factors for matched keyframes whose propagated variance exceeds the fix's (for all
  // of them with `all`: when the alignment is first known, every keyframe's position in the
  // ENU frame was unknown).
  int AddGpsFactors(std::size_t from_pair, bool all) {
    int added = 0;
    for (std::size_t i = from_pair; i < gps_pairs.size(); ++i) {
      const auto& [k, g] = gps_pairs[i];
      const double fix_variance = g.sigma.head<2>().squaredNorm() / 2;
      if (!cfg.gps.always && !all && position_variance < fix_variance) continue;
      AddFactor(FactorKind::kGps, GpsFactor::Create(g.enu, g.sigma, cfg.gps.antenna_in_body),
                MakeLoss(cfg.gps.kernel, cfg.gps.kernel_scale), {{k, 0}, {k, 1}, {-1, 0}});
      const double shrink = fix_variance / (position_variance + fix_variance);
      position_variance *= shrink;
      heading_variance *= shrink;
      ++added;
      ++stats.gps_factors;
    }
    return added;
  }

  // The first keyframe: its pose and velocity as the front end gives them, anchored by a prior.
  void AddFirst(std::unique_ptr<Node> node, const KeyframeInput& in) {
    node->SetPose(in.T_world_body);
    for (int i = 0; i < 3; ++i) node->v[i] = in.v_world[i];
    nodes.push_back(std::move(node));
    factors_of_node.emplace_back();
    PriorFactor prior;
    prior.q0 = Eigen::Quaterniond(in.T_world_body.linear());
    prior.p0 = in.T_world_body.translation();
    prior.v0 = in.v_world;
    prior.sigma_v = cfg.imu_factors.prior_sigma_v;
    prior.sigma_bg = cfg.imu_factors.prior_sigma_bg;
    prior.sigma_ba = cfg.imu_factors.prior_sigma_ba;
    AddFactor(FactorKind::kPrior, PriorFactor::Create(prior), nullptr,
              {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}});
  }

  // A later keyframe: initialised from the previous state and the front end's step, tied to it by
  // an odometry factor and an IMU factor (or a weak tie where no IMU came between them).
  void AddNext(std::unique_ptr<Node> node, const KeyframeInput& in) {
    const int k = static_cast<int>(nodes.size());
    Node& prev = *nodes.back();
    const Eigen::Isometry3d& T_i =
        in.has_previous && in.T_previous.matrix().allFinite() ? in.T_previous : prev.T_frontend;
    const Eigen::Isometry3d T_i_j = T_i.inverse() * in.T_world_body;  // T-Eq. 4.28
    node->SetPose(prev.Pose() * T_i_j);
    const Eigen::Vector3d bg(prev.bg), ba(prev.ba);
    const lio::ImuPreintegration pre =
        lio::PreintegrateHeld(imu, prev.stamp, in.stamp_ns, bg, ba, cfg.imu_factors.noise);
    // Velocity: the IMU's prediction from the previous state where there is IMU, else the front
    // end's.
    Eigen::Vector3d v = in.v_world;
    if (cfg.imu_factors.enabled && pre.samples() > 0) {
      lio::NavState si;
      si.R = prev.Pose().linear(), si.p = prev.Pose().translation(), si.v = Eigen::Vector3d(prev.v);
      const lio::NavState sj = pre.Predict(si, bg, ba, lio::GravityVector());
      if (sj.v.allFinite()) v = sj.v;
    }
    for (int i = 0; i < 3; ++i) node->v[i] = v[i], node->bg[i] = bg[i], node->ba[i] = ba[i];
    nodes.push_back(std::move(node));
    factors_of_node.emplace_back();
    AddOdometry(k, T_i_j, in);
    if (cfg.imu_factors.enabled && pre.samples() > 0 && pre.dt() > 1e-3) {
      AddFactor(FactorKind::kImu,
                ImuFactor::Create(pre, cfg.imu_factors.min_sigma_rad, cfg.imu_factors.min_sigma_v,
                                  cfg.imu_factors.min_sigma_m),
                nullptr,
                {{k - 1, 0},
                 {k - 1, 1},
                 {k - 1, 2},
                 {k - 1, 3},
                 {k - 1, 4},
                 {k, 0},
                 {k, 1},
                 {k, 2},
                 {k, 3},
                 {k, 4}});
      ++stats.imu_factors;
    } else {
      // No IMU between them: the biases and velocity would float; tie them weakly.
      PriorFactor tie;
      tie.q0 = Eigen::Quaterniond(nodes[k]->Pose().linear());
      tie.p0 = nodes[k]->Pose().translation();
      tie.v0 = v, tie.bg0 = bg, tie.ba0 = ba;
      tie.sigma_rad = 1e3, tie.sigma_m = 1e3, tie.sigma_v = 1.0, tie.sigma_bg = 1e-3,
      tie.sigma_ba = 1e-2;
      AddFactor(FactorKind::kPrior, PriorFactor::Create(tie), nullptr,
                {{k, 0}, {k, 1}, {k, 2}, {k, 3}, {k, 4}});
    }
  }

  // The odometry factor between keyframes k - 1 and k (the front end's step T_i_j), and the
  // position variance it adds along the chain.
  void AddOdometry(int k, const Eigen::Isometry3d& T_i_j, const KeyframeInput& in) {
    const OdometryFactorConfig& c = cfg.odometry_factors;
    const double s = in.degenerate ? c.degenerate_scale : 1.0;
    Vector6d sigma;
    sigma << Eigen::Vector3d::Constant(c.sigma_rad * s), Eigen::Vector3d::Constant(c.sigma_m * s);
    ceres::CostFunction* odometry = nullptr;
    if (c.from_registration && in.registration_hessian.allFinite() &&
        !in.registration_hessian.isZero()) {
      Vector6d floor;
      floor << Eigen::Vector3d::Constant(c.sigma_rad), Eigen::Vector3d::Constant(c.sigma_m);
      odometry = BetweenFactor::Create(
          T_i_j, RegistrationSqrtInformation(in.registration_hessian, c.residual_sigma_m,
                                             in.T_world_body.linear(), floor));
    } else {
      odometry = BetweenFactor::Create(T_i_j, sigma);
    }
    AddFactor(FactorKind::kOdometry, odometry, MakeLoss(c.kernel, c.kernel_scale),
              {{k - 1, 0}, {k - 1, 1}, {k, 0}, {k, 1}});
    ++stats.odometry_factors;
    // Chain propagation: heading error accumulates, and moves later steps sideways.
    heading_variance += std::pow(c.sigma_rad * s, 2);
    position_variance +=
        std::pow(c.sigma_m * s, 2) + heading_variance * T_i_j.translation().squaredNorm();
  }

  // GPS: pair keyframes with fixes, align once they spread, then add gated factors. True when the
  // global graph is due.
  bool GpsStep() {
    bool global = false;
    const std::size_t before = gps_pairs.size();
    MatchGnss();
    if (!stats.gps_aligned) {
      if (TryAlign()) {
        gps_since_global += AddGpsFactors(0, true);
        global = true;
      }
    } else {
      gps_since_global += AddGpsFactors(before, false);
    }
    return global || gps_since_global >= cfg.gps.global_every;
  }

  bool TryLoop(int k, KeyframeUpdate* up) {
    const Node& cur = *nodes[k];
    if (!cur.features) return false;
    if (attempted_loop &&
        msgs::NsToSeconds(cur.stamp - last_loop_attempt) < cfg.loop_closure.interval_s)
      return false;
    const Eigen::Vector3d pk = cur.Pose().translation();
    int best = -1;
    double best_d = cfg.loop_closure.search_radius_m;
    for (int c = 0; c < k; ++c) {
      if (msgs::NsToSeconds(cur.stamp - nodes[c]->stamp) < cfg.loop_closure.min_age_s)
        break;  // in time order
      const double d = (nodes[c]->Pose().translation() - pk).norm();
      if (d < best_d) best_d = d, best = c;
    }
    if (best < 0) return false;
    attempted_loop = true;
    last_loop_attempt = cur.stamp;
    ++stats.loop_attempts;
    const auto t0 = std::chrono::steady_clock::now();
    // The candidate's neighbourhood as a submap, in the world frame of the current estimates.
    std::vector<Eigen::Vector3f> edges, planes;
    const int lo = std::max(0, best - cfg.loop_closure.neighbours),
              hi = std::min(k - 1, best + cfg.loop_closure.neighbours);
    for (int c = lo; c <= hi; ++c) {
      if (!nodes[c]->features ||
          msgs::NsToSeconds(cur.stamp - nodes[c]->stamp) < cfg.loop_closure.min_age_s)
        continue;
      const Eigen::Isometry3f T = (nodes[c]->Pose() * T_body_lidar).cast<float>();
      for (const auto& p : nodes[c]->features->edges) edges.push_back(T * p);
      for (const auto& p : nodes[c]->features->planes) planes.push_back(T * p);
    }
    lio::PointMap edge_map(1.0), plane_map(1.0);
    for (const auto& p : lio::VoxelDownsample(edges, 0.2)) edge_map.Add(p);
    for (const auto& p : lio::VoxelDownsample(planes, 0.4)) plane_map.Add(p);
    lio::MatcherConfig mc;
    mc.max_iterations = 40;
    const Eigen::Isometry3d initial = cur.Pose() * T_body_lidar;
    const lio::MatchResult m = lio::MatchScanToMap(cur.features->edges, cur.features->planes,
                                                   edge_map, plane_map, initial, mc);
    // Fitness: mean squared distance of the registered planar points to their nearest submap point.
    double sum2 = 0;
    int hits = 0;
    for (const auto& q : cur.features->planes) {
      const Eigen::Vector3f p = (m.T_map_sensor * q.cast<double>()).cast<float>();
      const auto nn = plane_map.Nearest(p, 1, 1.0);
      if (nn.empty()) continue;
      sum2 += (nn[0] - p).squaredNorm();
      ++hits;
    }
    up->loop_ms = MsSince(t0);
    const double fitness = hits > 0 ? sum2 / hits : 1e9;
    const double coverage =
        cur.features->planes.empty() ? 0 : static_cast<double>(hits) / cur.features->planes.size();
    const Eigen::Isometry3d T_body = m.T_map_sensor * T_body_lidar.inverse();
    const double correction = (T_body.translation() - pk).norm();
    if (!m.T_map_sensor.matrix().allFinite() || m.degenerate ||
        m.edge_matches + m.plane_matches < 50 || coverage < 0.3 ||
        fitness > cfg.loop_closure.fitness_m2 || correction > cfg.loop_closure.max_correction_m) {
      ++stats.loop_rejected;
      return false;
    }
    // The factor: candidate -> current as registered.
    const Eigen::Isometry3d T_c_k = nodes[best]->Pose().inverse() * T_body;
    Vector6d sigma;
    sigma << Eigen::Vector3d::Constant(cfg.loop_closure.sigma_rad),
        Eigen::Vector3d::Constant(cfg.loop_closure.sigma_m);
    AddFactor(FactorKind::kLoop, BetweenFactor::Create(T_c_k, sigma),
              MakeLoss(cfg.loop_closure.kernel, cfg.loop_closure.kernel_scale),
              {{best, 0}, {best, 1}, {k, 0}, {k, 1}});
    ++stats.loop_closures;
    up->loop_closed = true;
    return true;
  }
};

Backend::Backend(const Eigen::Isometry3d& T_body_lidar, const BackendConfig& config)
    : impl_(std::make_unique<Impl>(T_body_lidar, config)) {}
Backend::~Backend() = default;

void Backend::AddImu(const msgs::ImuSample& s) {
  auto& imu = impl_->imu;
  if (!s.accel_mps2.allFinite() || !s.gyro_radps.allFinite() ||
      (!imu.empty() && s.stamp_ns <= imu.back().stamp_ns)) {
    ++impl_->stats.imu_rejected;
    return;
  }
  imu.push_back(s);
}

void Backend::AddGnss(const msgs::GnssFix& f) {
  Impl& m = *impl_;
  ++m.stats.gnss_fixes;
  const bool valid = f.quality > 0 && f.satellites >= 4 && std::isfinite(f.latitude_deg) &&
                     std::isfinite(f.longitude_deg) && std::isfinite(f.altitude_m) &&
                     f.sigma_enu_m.allFinite() && std::abs(f.latitude_deg) <= 90 &&
                     std::abs(f.longitude_deg) <= 180 &&
                     f.sigma_enu_m.head<2>().maxCoeff() <= m.cfg.gps.max_sigma_m &&
                     (m.gnss.empty() || f.stamp_ns > m.gnss.back().stamp);
  if (!m.cfg.gps.enabled || !valid) {
    ++m.stats.gnss_rejected;
    return;
  }
  if (!m.enu_origin) m.enu_origin.emplace(f.latitude_deg, f.longitude_deg, f.altitude_m);
  GnssPoint g;
  g.stamp = f.stamp_ns;
  m.enu_origin->Forward(f.latitude_deg, f.longitude_deg, f.altitude_m, g.enu.x(), g.enu.y(),
                        g.enu.z());
  g.sigma = f.sigma_enu_m.cwiseMax(m.cfg.gps.min_sigma_m);
  m.gnss.push_back(g);
  while (m.gnss.size() > 2 && msgs::NsToSeconds(m.gnss.back().stamp - m.gnss.front().stamp) > 60)
    m.gnss.pop_front();
}

KeyframeUpdate Backend::AddKeyframe(const KeyframeInput& in) {
  Impl& m = *impl_;
  KeyframeUpdate up;
  if (!in.T_world_body.matrix().allFinite() || !in.v_world.allFinite() ||
      (!m.nodes.empty() && in.stamp_ns <= m.nodes.back()->stamp)) {
    return up;  // the front end never sends these; refused rather than poisoning the graph
  }
  auto node = std::make_unique<Node>();
  node->stamp = in.stamp_ns;
  node->T_frontend = in.T_world_body;
  node->features = in.features;
  const int k = static_cast<int>(m.nodes.size());
  if (k == 0) {
    m.AddFirst(std::move(node), in);
  } else {
    m.AddNext(std::move(node), in);
  }
  ++m.stats.keyframes;
  // IMU before the new keyframe is spent (keep the sample in force at its stamp).
  while (m.imu.size() > 1 && m.imu[1].stamp_ns <= in.stamp_ns) m.imu.pop_front();
  bool global = m.cfg.gps.enabled && m.GpsStep();

  // The sliding window, then a loop closure if one is found, then the global graph if needed.
  const int first = std::max(0, static_cast<int>(m.nodes.size()) - m.cfg.window_keyframes);
  m.Solve(first, m.cfg.window_iterations, false);
  ++m.stats.window_solves;
  if (m.cfg.loop_closure.enabled && m.TryLoop(k, &up)) global = true;
  if (global) {
    m.Solve(0, m.cfg.global_iterations, m.stats.gps_aligned);
    ++m.stats.global_solves;
    m.gps_since_global = 0;
    up.global = true;
  }
  up.changed = true;
  return up;
}

std::vector<Eigen::Isometry3d> Backend::Poses() const {
  std::vector<Eigen::Isometry3d> out;
  out.reserve(impl_->nodes.size());
  for (const auto& n : impl_->nodes) out.push_back(n->Pose());
  return out;
}

std::vector<msgs::TimeNs> Backend::Stamps() const {
  std::vector<msgs::TimeNs> out;
  for (const auto& n : impl_->nodes) out.push_back(n->stamp);
  return out;
}

Eigen::Vector3d Backend::LastVelocity() const {
  return impl_->nodes.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(impl_->nodes.back()->v);
}
Eigen::Vector3d Backend::LastBiasGyro() const {
  return impl_->nodes.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(impl_->nodes.back()->bg);
}
Eigen::Vector3d Backend::LastBiasAccel() const {
  return impl_->nodes.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(impl_->nodes.back()->ba);
}

bool Backend::GpsAlignment(double* yaw, Eigen::Vector3d* t) const {
  if (!impl_->stats.gps_aligned) return false;
  *yaw = impl_->align[0];
  *t = Eigen::Vector3d(impl_->align[1], impl_->align[2], impl_->align[3]);
  return true;
}

const BackendStats& Backend::stats() const { return impl_->stats; }

}  // namespace sylva::graph
