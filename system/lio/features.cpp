#include "system/lio/features.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace sylva::lio {

std::string FeatureConfig::Validate() const {
  if (!(edge_threshold > 0 && std::isfinite(edge_threshold)))
    return "edge_threshold: must be a positive number";
  if (!(plane_threshold > 0 && std::isfinite(plane_threshold)))
    return "plane_threshold: must be a positive number";
  if (max_edges_per_subregion < 0 || max_edges_per_subregion > 1000)
    return "max_edges_per_subregion: must be in [0, 1000]";
  if (max_planes_per_subregion < 1 || max_planes_per_subregion > 1000)
    return "max_planes_per_subregion: must be in [1, 1000]";
  return {};
}
namespace {

struct RingPoint {
  Eigen::Vector3f p;
  float range = 0, azimuth_deg = 0;
  double c = -1;          // smoothness; < 0: not computable
  bool excluded = false;  // unreliable, or suppressed by a neighbouring feature
};

}  // namespace

namespace {

// The azimuth step between two points of a ring, wrapped.
float AzimuthGap(const std::vector<RingPoint>& pts, int a, int b) {
  float d = std::abs(pts[b].azimuth_deg - pts[a].azimuth_deg);
  return std::min(d, 360.0f - d);
}

// Smoothness (T-Eq. 4.21) where all neighbours are present without a gap.
void Smoothness(const FeatureConfig& cfg, std::vector<RingPoint>* ring) {
  std::vector<RingPoint>& pts = *ring;
  const int n = static_cast<int>(pts.size()), h = cfg.half_window;
  for (int i = h; i + h < n; ++i) {
    bool contiguous = true;
    for (int k = i - h; k < i + h && contiguous; ++k)
      contiguous = AzimuthGap(pts, k, k + 1) <= cfg.max_gap_deg;
    if (!contiguous) continue;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (int j = i - h; j <= i + h; ++j) sum += pts[i].p - pts[j].p;
    pts[i].c = sum.norm() / (2.0 * h * pts[i].range);
  }
}

// Unreliable points: those near an occluding range step, and those parallel to the beam.
void MarkUnreliable(const FeatureConfig& cfg, std::vector<RingPoint>* ring, ScanFeatures* out) {
  std::vector<RingPoint>& pts = *ring;
  const int n = static_cast<int>(pts.size()), h = cfg.half_window;
  for (int i = 1; i + 1 < n; ++i) {
    if (AzimuthGap(pts, i - 1, i) > cfg.max_gap_deg || AzimuthGap(pts, i, i + 1) > cfg.max_gap_deg)
      continue;
    const float r0 = pts[i - 1].range, r = pts[i].range, r1 = pts[i + 1].range;
    // Occlusion: at a range step the far side's points near the step are hidden from other views.
    if (r - r1 > cfg.occlusion_jump_m) {
      for (int k = std::max(0, i - h); k <= i; ++k) pts[k].excluded = true;
      ++out->occluded;
    } else if (r1 - r > cfg.occlusion_jump_m) {
      for (int k = i + 1; k <= std::min(n - 1, i + 1 + h); ++k) pts[k].excluded = true;
      ++out->occluded;
    }
    // Parallel to the beam: both neighbours far off in range.
    if (std::abs(r0 - r) > cfg.parallel_ratio * r && std::abs(r1 - r) > cfg.parallel_ratio * r) {
      pts[i].excluded = true;
      ++out->parallel;
    }
  }
}

// Per subregion of a ring: sharpest first as edges, then the planes.
void SelectFeatures(const FeatureConfig& cfg, const std::vector<RingPoint>& pts,
                    ScanFeatures* out) {
  const int n = static_cast<int>(pts.size()), h = cfg.half_window;
  for (int s = 0; s < cfg.subregions; ++s) {
    const int lo = n * s / cfg.subregions, hi = n * (s + 1) / cfg.subregions;
    std::vector<int> order;
    for (int i = lo; i < hi; ++i) {
      if (pts[i].c >= 0) order.push_back(i);
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) { return pts[a].c > pts[b].c; });
    std::vector<bool> used(n, false);
    const auto suppress = [&](int i) {
      for (int k = std::max(0, i - h); k <= std::min(n - 1, i + h); ++k) used[k] = true;
    };
    int edges = 0;
    for (int i : order) {
      if (edges >= cfg.max_edges_per_subregion || pts[i].c <= cfg.edge_threshold) break;
      if (pts[i].excluded || used[i]) continue;
      out->edges.push_back(pts[i].p);
      ++edges;
      suppress(i);
    }
    if (cfg.all_plane_points) {
      for (int i = lo; i < hi; ++i) {  // edges are sharper than edge_threshold
        if (!pts[i].excluded && pts[i].c <= cfg.edge_threshold) out->planes.push_back(pts[i].p);
      }
    } else {
      int planes = 0;
      for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const int i = *it;
        if (planes >= cfg.max_planes_per_subregion || pts[i].c >= cfg.plane_threshold) break;
        if (pts[i].excluded || used[i]) continue;
        out->planes.push_back(pts[i].p);
        ++planes;
        suppress(i);
      }
    }
  }
}

}  // namespace

ScanFeatures ExtractFeatures(const msgs::LidarScan& scan, const FeatureConfig& cfg) {
  ScanFeatures out;
  std::map<int, std::vector<RingPoint>> rings;
  for (const msgs::LidarPoint& q : scan.points) {
    const Eigen::Vector3f p(q.x, q.y, q.z);
    const float r = p.norm();
    if (!std::isfinite(r) || r < cfg.min_range_m) continue;
    rings[q.ring].push_back(
        {p, r, static_cast<float>(std::atan2(q.y, q.x) * 180.0 / M_PI), -1, false});
  }
  for (auto& [ring, pts] : rings) {
    Smoothness(cfg, &pts);
    MarkUnreliable(cfg, &pts, &out);
    SelectFeatures(cfg, pts, &out);
  }
  return out;
}

}  // namespace sylva::lio
