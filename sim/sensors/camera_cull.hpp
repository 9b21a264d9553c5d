#pragma once
// What a camera pass culls by (camera.hpp): the view of its band of image rows, bounding spheres
// tested against it, and the level of detail each level-of-detail group is drawn at.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/sensors/camera_model.hpp"
#include "sim/world/render_model.hpp"
#include "sim/world/tessellation.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::sim {

// A pass's view, for culling and the levels of detail: the camera at `eye` looking along `axis`,
// the half angle of the cone round the corners of rows [row0, row1), and the four side planes
// (normals pointing in, in the camera frame) of those rows (`planes`) and of the whole image.
struct CullView {
  Eigen::Vector3d eye, axis;
  Eigen::Matrix3d R_cam_world;
  double half_diag;
  std::array<Eigen::Vector3d, 4> planes, image_planes;
};

// The view of a pass drawing image rows [row0, row1) from T_world_cam, with intrinsics k.
CullView MakeCullView(const Eigen::Isometry3d& T_world_cam, const CameraConfig& c,
                      const msgs::CameraIntrinsics& k, int row0, int row1);

constexpr std::int8_t kOutOfView = -2;  // GroupLevel: no point of the group's box in view

// The level a group is drawn at: the coarsest level whose chord error, at the least depth of the
// group's box in view, stays in budget; none (kOutOfView) when no point of the box is in view (its
// bounding sphere, tested by InView, can reach into the view when the box does not).
std::int8_t GroupLevel(const LodGroup& group, const CullView& v,
                       const std::vector<TessellationConfig>& levels, double fx,
                       double pixel_error);

// Whether a bounding sphere (`centre`, radius r) is within max_distance_m and inside the view:
// inside the cone round the rows' corners, and not wholly outside one of their four side planes.
// Inline: for every geom of every pass.
inline bool InView(const CullView& v, const Eigen::Vector3d& centre, double r,
                   double max_distance_m) {
  const Eigen::Vector3d to = centre - v.eye;
  const double d = to.norm();
  bool keep = d - r <= max_distance_m;
  if (keep && d > r) {
    // The planes pass spheres off the frustum's corners, the cone round the image's corners
    // those off its edges: both must keep it.
    const double angle = std::acos(std::clamp(to.dot(v.axis) / d, -1.0, 1.0));
    keep = angle - std::asin(std::min(1.0, r / d)) <= v.half_diag;
    const Eigen::Vector3d in_cam = v.R_cam_world * to;
    for (const Eigen::Vector3d& n : v.planes) keep = keep && n.dot(in_cam) >= -r;
  }
  return keep;
}

}  // namespace sylva::sim
