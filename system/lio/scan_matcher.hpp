#pragma once
// Scan-to-map registration (LIO-SAM's mapping step, thesis T-Eq. 4.25-4.27): the scan's edge
// features matched to lines and its planar features to planes fitted to their five nearest map
// features, and the pose found by Gauss-Newton on the sum of point-to-line and point-to-plane
// distances, each measured from the nearest map feature (see ResidualAnchor). Degeneracy (a
// direction the geometry does not constrain, such as along a featureless clearing or a corridor
// of trunks) is detected from the eigenvalues of the Gauss-Newton Hessian; the update is then
// kept out of the degenerate directions.

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace sylva::lio {

// Points in a hashed voxel grid, for k-nearest-neighbour queries within a radius.
class PointMap {
 public:
  explicit PointMap(double cell_m = 1.0) : cell_(cell_m) {}
  void Add(const Eigen::Vector3f& p);
  void Add(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T);
  static constexpr int kMaxNearest = 16;
  // Up to k (at most kMaxNearest) nearest points within max_m of q, nearest first.
  std::vector<Eigen::Vector3f> Nearest(const Eigen::Vector3f& q, int k, double max_m) const;
  // The same into out[0 .. returned count), without allocating.
  int Nearest(const Eigen::Vector3f& q, int k, double max_m, Eigen::Vector3f* out) const;
  std::size_t size() const { return size_; }

 private:
  std::int64_t Key(int x, int y, int z) const;
  double cell_;
  std::size_t size_ = 0;
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector3f>>
      cells_;  // points by cell, stored in place
};

// One point per occupied voxel of `leaf_m` (the centroid of the points in it), in order of each
// voxel's first point: a deterministic voxel-grid filter.
std::vector<Eigen::Vector3f> VoxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             double leaf_m);

// Where a point's distance to its fitted line or plane is measured from.
// - kNearest (default): the line or plane through the nearest of the five neighbours, with the
//   fitted direction or normal: point-to-plane ICP's residual. On a curved surface the nearest
//   neighbour lies on the surface, a tenth of the neighbourhood's width from the point, so the
//   residual's curvature bias is small.
// - kCentroid: through the five neighbours' centroid, as LOAM and LIO-SAM measure it. On a convex
//   surface the centroid lies inside it by about the neighbourhood's sag, so every point seems
//   to lie outside by as much. Seen from one side, as tree crowns are from above, those biases
//   all push the same way: over the canopy a scan registered 1-4 cm low and pitched 0.02-0.06 deg,
//   even re-registered from its own pose, and the odometry sank by about 1 cm per keyframe.
enum class ResidualAnchor { kNearest, kCentroid };

struct MatcherConfig {
  int max_iterations = 30;
  ResidualAnchor residual_anchor = ResidualAnchor::kNearest;
  double max_neighbour_m = 1.0;  // the 5 neighbours must be this close
  double plane_fit_m = 0.2;      // and within this of their fitted plane
  // Steps this small end the iterations (correspondences switching keep steps at the mm level).
  double converged_rad = 0.05 * M_PI / 180, converged_m = 5e-3;
  double converged_rms_change =
      2e-3;  // or, from the fourth iteration, when the RMS residual changes less than this share
  // On the Hessian (J^T J, rotation about the sensor), LIO-SAM's 100. Over the canopy every scan
  // is then degenerate (eigenvalues 3-12 along the spin axis, 40-90 next) and 10 halves the ATE
  // there; but on a flat clearing 10 lets ground-ring artefacts hold the sensor in place, so the
  // over-canopy scenario sets 10 and the default stays 100.
  double degenerate_eigenvalue = 100;
  std::string Validate() const;  // "key: rule" for the first bad setting; empty when valid
};

struct MatchResult {
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  int iterations = 0;
  bool converged = false;
  bool degenerate = false;    // at the last iteration
  double min_eigenvalue = 0;  // of the last Hessian
  int edge_matches = 0, plane_matches = 0;
  double rms_m = 0;  // of the last residuals
  Eigen::Matrix<double, 6, 6> hessian =
      Eigen::Matrix<double, 6, 6>::Zero();  // rotation, translation
};

// Registers sensor-frame features to the maps, starting from `initial`. Never returns a
// non-finite pose: a failed step keeps the last good one.
MatchResult MatchScanToMap(const std::vector<Eigen::Vector3f>& edges,
                           const std::vector<Eigen::Vector3f>& planes, const PointMap& edge_map,
                           const PointMap& plane_map, const Eigen::Isometry3d& initial,
                           const MatcherConfig& config = {});

}  // namespace sylva::lio
