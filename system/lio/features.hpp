#pragma once
// Edge and planar features of a deskewed scan (LIO-SAM's feature extraction, thesis T-Eq. 4.21):
// along each ring, the smoothness c = ||sum_{j in S} (X_i - X_j)|| / (|S| ||X_i||) over the
// neighbours on either side; points with c above the edge threshold are edges (the sharpest of
// each subregion of a ring, capped so that edges spread over the scan, each suppressing its
// neighbours), and every other point planar (or, with all_plane_points off, the smoothest below
// the planar threshold, capped likewise). Unreliable points are
// never features: those on surfaces nearly parallel to the beam, and those on the far side of an
// occlusion boundary (they move when the viewpoint does).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "system/msgs/messages.hpp"

namespace sylva::lio {

struct FeatureConfig {
  int half_window = 5;  // |S| = 2 x half_window neighbours
  int subregions = 6;   // per ring
  int max_edges_per_subregion = 20;
  int max_planes_per_subregion = 40;  // the smoothest, where all_plane_points is off
  // On T-Eq. 4.21's normalised c, which does not depend on range: a right-angled corner seen at
  // the VLP-32C's 0.2 deg steps gives ~0.007, a flat wall ~1e-4. (LIO-SAM's 1.0 and 0.1 are on
  // squared sums of range differences: another scale.)
  double edge_threshold = 0.004;
  double plane_threshold = 0.001;
  double min_range_m = 1.0;
  double occlusion_jump_m = 0.3;  // a range step this large between neighbours is a boundary
  double parallel_ratio = 0.02;   // both neighbours' ranges differ by more than this x range
  double max_gap_deg = 1.0;       // an azimuth gap this wide breaks a ring (dropouts)
  // Planar features: every point not taken as an edge, not unreliable and not sharp (c at most
  // edge_threshold), as LIO-SAM keeps them (the scan and the map are then voxel-filtered);
  // false: the max_planes_per_subregion smoothest of each subregion. Picking the smoothest skews
  // which points are kept (on a curved crown, those whose noise flattens it) and leaves the
  // canopy a few hundred of them; over the canopy all of them halve the spread of the per-scan
  // registration error and make degenerate scans rare, so both issue scenarios (over and under
  // the canopy) turn this on. Off by default: on open ground the many more ground-ring points
  // (five neighbours along one ring's arc fit any plane through it) raise the Hessian past the
  // degeneracy threshold and pin the horizontal position (a bare clearing: 2.9 m of error in
  // 6 s against 0.6 m).
  bool all_plane_points = false;
  std::string Validate() const;  // "key: rule" for the first bad setting; empty when valid
};

struct ScanFeatures {
  std::vector<Eigen::Vector3f> edges, planes;  // sensor frame
  int occluded = 0, parallel = 0;              // points excluded as unreliable
};

// `scan`: deskewed, points in firing order (ring-wise azimuth order).
ScanFeatures ExtractFeatures(const msgs::LidarScan& scan, const FeatureConfig& config = {});

}  // namespace sylva::lio
