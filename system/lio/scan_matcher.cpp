#include "system/lio/scan_matcher.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "system/lio/so3.hpp"

namespace sylva::lio {

std::string MatcherConfig::Validate() const {
  if (!(degenerate_eigenvalue > 0 && std::isfinite(degenerate_eigenvalue)))
    return "degenerate_eigenvalue: must be a positive number";
  if (max_iterations < 1) return "max_iterations: must be at least 1";
  return {};
}

std::int64_t PointMap::Key(int x, int y, int z) const {
  return (static_cast<std::int64_t>(x) & 0x1FFFFF) |
         ((static_cast<std::int64_t>(y) & 0x1FFFFF) << 21) |
         ((static_cast<std::int64_t>(z) & 0x1FFFFF) << 42);
}

void PointMap::Add(const Eigen::Vector3f& p) {
  if (!p.allFinite()) return;
  const auto c = (p.cast<double>() / cell_).array().floor().cast<int>();
  cells_[Key(c.x(), c.y(), c.z())].push_back(p);
  ++size_;
}

void PointMap::Add(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (const auto& p : points) Add(Tf * p);
}

namespace {

// The cells within `reach` of a cell on every axis, nearest first (own cell, faces, edges,
// corners): visited in this order, cells farther than the k-th best so far are skipped.
std::vector<Eigen::Vector3i> CellOffsets(int reach) {
  std::vector<Eigen::Vector3i> out;
  for (int ring = 0; ring <= 3 * reach; ++ring) {
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dz = -reach; dz <= reach; ++dz) {
          if (std::abs(dx) + std::abs(dy) + std::abs(dz) == ring) out.emplace_back(dx, dy, dz);
        }
      }
    }
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector3f> PointMap::Nearest(const Eigen::Vector3f& q, int k,
                                               double max_m) const {
  Eigen::Vector3f found[kMaxNearest];
  const int n = Nearest(q, k, max_m, found);
  return std::vector<Eigen::Vector3f>(found, found + n);
}

int PointMap::Nearest(const Eigen::Vector3f& q, int k, double max_m, Eigen::Vector3f* out) const {
  // The best k kept sorted by insertion (k is small: 5 for line and plane fits). Cells are
  // visited nearest first (own cell, faces, edges, corners) and skipped when their box is
  // farther than the k-th best so far.
  k = std::max(0, std::min(k, kMaxNearest));
  std::pair<float, const Eigen::Vector3f*> best[kMaxNearest];
  int n = 0;
  const Eigen::Vector3d qd = q.cast<double>() / cell_;
  const Eigen::Vector3i c = qd.array().floor().cast<int>();
  const Eigen::Vector3d f = qd - c.cast<double>();  // position inside the own cell, 0..1
  const int reach = static_cast<int>(std::ceil(max_m / cell_));
  static const std::vector<Eigen::Vector3i> kReach1 = CellOffsets(1);  // the usual case
  const std::vector<Eigen::Vector3i> other =
      reach == 1 ? std::vector<Eigen::Vector3i>() : CellOffsets(reach);
  float worst = static_cast<float>(max_m * max_m);
  // Distance from q to a neighbouring cell's box along one axis, in cells.
  const auto gap = [](int d, double t) { return d == 0 ? 0.0 : d > 0 ? d - t : -d - 1 + t; };
  for (const Eigen::Vector3i& o : reach == 1 ? kReach1 : other) {
    const double gx = gap(o.x(), f.x()), gy = gap(o.y(), f.y()), gz = gap(o.z(), f.z());
    if ((gx * gx + gy * gy + gz * gz) * cell_ * cell_ > worst) continue;
    const auto it = cells_.find(Key(c.x() + o.x(), c.y() + o.y(), c.z() + o.z()));
    if (it == cells_.end()) continue;
    for (const Eigen::Vector3f& p : it->second) {
      const float d2 = (p - q).squaredNorm();
      if (d2 > worst || (n == k && d2 >= best[n - 1].first)) continue;
      int j = n < k ? n++ : k - 1;
      while (j > 0 && best[j - 1].first > d2) best[j] = best[j - 1], --j;
      best[j] = {d2, &p};
      if (n == k) worst = best[k - 1].first;
    }
  }
  for (int i = 0; i < n; ++i) out[i] = *best[i].second;
  return n;
}

std::vector<Eigen::Vector3f> VoxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             double leaf_m) {
  if (!(leaf_m > 0)) return points;
  std::unordered_map<std::int64_t, std::size_t> slot;  // voxel -> index in sums
  std::vector<Eigen::Vector3d> sums;
  std::vector<int> counts;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const auto c = (p.cast<double>() / leaf_m).array().floor().cast<std::int64_t>();
    const std::int64_t key =
        (c.x() & 0x1FFFFF) | ((c.y() & 0x1FFFFF) << 21) | ((c.z() & 0x1FFFFF) << 42);
    const auto [it, fresh] = slot.emplace(key, sums.size());
    if (fresh) {
      sums.emplace_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    sums[it->second] += p.cast<double>();
    ++counts[it->second];
  }
  std::vector<Eigen::Vector3f> out(sums.size());
  for (std::size_t i = 0; i < sums.size(); ++i) out[i] = (sums[i] / counts[i]).cast<float>();
  return out;
}

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct Neighbourhood {
  Eigen::Vector3d mean;
  Eigen::Matrix3d vectors;  // eigenvectors, ascending eigenvalues
  Eigen::Vector3d values;
};

Neighbourhood Fit(const Eigen::Vector3f* pts, int count) {
  Neighbourhood n;
  n.mean.setZero();
  for (int i = 0; i < count; ++i) n.mean += pts[i].cast<double>();
  n.mean /= static_cast<double>(count);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d d = pts[i].cast<double>() - n.mean;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C / static_cast<double>(count));  // closed form for 3 x 3
  n.vectors = es.eigenvectors();
  n.values = es.eigenvalues();
  return n;
}

}  // namespace

namespace {

// The Gauss-Newton normal equations of the point-to-line and point-to-plane distances at a pose.
struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  double sum2 = 0;            // of the residuals
  int edges = 0, planes = 0;  // matched
};

NormalEquations Linearise(const std::vector<Eigen::Vector3f>& edges,
                          const std::vector<Eigen::Vector3f>& planes, const PointMap& edge_map,
                          const PointMap& plane_map, const Eigen::Isometry3d& T_map_sensor,
                          const MatcherConfig& cfg) {
  NormalEquations ne;
  Matrix6d& H = ne.H;
  Vector6d& g = ne.g;
  double& sum2 = ne.sum2;
  int& n_edge = ne.edges;
  int& n_plane = ne.planes;
  const Eigen::Matrix3d R = T_map_sensor.linear();
  const Eigen::Vector3d t = T_map_sensor.translation();
  // Residual rows: dr/d(delta) for a rotation about the sensor's position, R <- Exp(dphi) R,
  // t <- t + dt: dp = -[p - t]x dphi + dt. (About the world origin, far from it, the rotation
  // columns would grow with that distance and the eigenvalues mix radians with metres.)
  const auto add = [&](const Eigen::RowVector3d& direction, const Eigen::Vector3d& p,
                       double residual) {
    Eigen::Matrix<double, 1, 6> J;
    J.head<3>() = -direction * Skew(p - t);
    J.tail<3>() = direction;
    // Down-weight large residuals (LOAM's 1 - 0.9 |d|), zero beyond 1.1 m.
    const double w = std::max(0.0, 1.0 - 0.9 * std::abs(residual));
    H += w * J.transpose() * J;
    g += w * J.transpose() * residual;
    sum2 += residual * residual;
  };
  Eigen::Vector3f nn[5];  // a feature's neighbours in the map, nearest first
  const auto anchor = [&](const Neighbourhood& f) -> Eigen::Vector3d {
    return cfg.residual_anchor == ResidualAnchor::kNearest ? nn[0].cast<double>() : f.mean;
  };
  for (const auto& e : edges) {
    const Eigen::Vector3d p = R * e.cast<double>() + t;
    if (edge_map.Nearest(p.cast<float>(), 5, cfg.max_neighbour_m, nn) < 5) continue;
    const Neighbourhood f = Fit(nn, 5);
    if (!(f.values[2] > 3 * f.values[1])) continue;  // not a line
    const Eigen::Vector3d u = f.vectors.col(2);
    // T-Eq. 4.25: distance to the line; its gradient direction is the perpendicular foot.
    const Eigen::Vector3d off = (Eigen::Matrix3d::Identity() - u * u.transpose()) * (p - anchor(f));
    const double d = off.norm();
    if (d < 1e-9) continue;
    add((off / d).transpose(), p, d);
    ++n_edge;
  }
  for (const auto& q : planes) {
    const Eigen::Vector3d p = R * q.cast<double>() + t;
    if (plane_map.Nearest(p.cast<float>(), 5, cfg.max_neighbour_m, nn) < 5) continue;
    const Neighbourhood f = Fit(nn, 5);
    const Eigen::Vector3d n = f.vectors.col(0);
    bool flat = true;
    for (const auto& m : nn)
      flat = flat && std::abs(n.dot(m.cast<double>() - f.mean)) < cfg.plane_fit_m;
    if (!flat) continue;
    // T-Eq. 4.26: signed distance to the plane.
    add(n.transpose(), p, n.dot(p - anchor(f)));
    ++n_plane;
  }
  return ne;
}

}  // namespace

MatchResult MatchScanToMap(const std::vector<Eigen::Vector3f>& edges,
                           const std::vector<Eigen::Vector3f>& planes, const PointMap& edge_map,
                           const PointMap& plane_map, const Eigen::Isometry3d& initial,
                           const MatcherConfig& cfg) {
  MatchResult r;
  r.T_map_sensor = initial;
  Matrix6d projection = Matrix6d::Identity();  // keeps updates out of degenerate directions
  double previous_rms = 0;
  for (int it = 0; it < cfg.max_iterations; ++it) {
    const Eigen::Matrix3d R = r.T_map_sensor.linear();
    const Eigen::Vector3d t = r.T_map_sensor.translation();
    const NormalEquations ne = Linearise(edges, planes, edge_map, plane_map, r.T_map_sensor, cfg);
    const Matrix6d& H = ne.H;
    const Vector6d& g = ne.g;
    const int n_edge = ne.edges, n_plane = ne.planes;
    r.edge_matches = n_edge;
    r.plane_matches = n_plane;
    r.iterations = it + 1;
    if (n_edge + n_plane < 10) break;  // nothing to register against: keep the pose
    r.rms_m = std::sqrt(ne.sum2 / (n_edge + n_plane));
    r.hessian = H;
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(H);
    r.min_eigenvalue = es.eigenvalues()[0];
    // Directions with too little information are left to the prior (the IMU's prediction):
    // decided afresh each iteration, so that a poor first guess with few matches does not
    // freeze directions that the converged match constrains well.
    Matrix6d V = es.eigenvectors().transpose(), V2 = V;
    r.degenerate = false;
    for (int k = 0; k < 6; ++k) {
      if (es.eigenvalues()[k] < cfg.degenerate_eigenvalue) {
        V2.row(k).setZero();
        r.degenerate = true;
      }
    }
    projection = V.inverse() * V2;
    // T-Eq. 4.27: the Gauss-Newton step on the summed distances.
    Vector6d delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) break;
    if (r.degenerate) delta = projection * delta;
    Eigen::Isometry3d next = r.T_map_sensor;
    next.linear() = Exp(delta.head<3>()) * R;
    next.translation() = t + delta.tail<3>();
    if (!next.matrix().allFinite()) break;
    r.T_map_sensor = next;
    if (delta.head<3>().norm() < cfg.converged_rad && delta.tail<3>().norm() < cfg.converged_m) {
      r.converged = true;
      break;
    }
    // Correspondences switching back and forth make the steps cycle at the mm level without
    // shrinking; the residual then no longer changes: that is convergence too.
    if (it >= 3 && std::abs(r.rms_m - previous_rms) < cfg.converged_rms_change * previous_rms) {
      r.converged = true;
      break;
    }
    previous_rms = r.rms_m;
  }
  return r;
}

}  // namespace sylva::lio
