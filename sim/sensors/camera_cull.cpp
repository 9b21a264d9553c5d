#include "sim/sensors/camera_cull.hpp"

namespace sylva::sim {

CullView MakeCullView(const Eigen::Isometry3d& T_world_cam, const CameraConfig& c,
                      const msgs::CameraIntrinsics& k, int row0, int row1) {
  CullView v;
  v.eye = T_world_cam.translation();
  v.axis = T_world_cam.linear().col(2);
  v.R_cam_world = T_world_cam.linear().transpose();
  v.half_diag = std::atan(
      std::hypot(std::max(k.cx, c.width - k.cx), std::max(k.cy - row0, row1 - k.cy)) / k.fx);
  const auto side_planes = [&](int top_row, int bottom_row) {
    return std::array<Eigen::Vector3d, 4>{
        Eigen::Vector3d(k.fx, 0, k.cx).normalized(),                 // left edge
        Eigen::Vector3d(-k.fx, 0, c.width - k.cx).normalized(),      // right
        Eigen::Vector3d(0, k.fy, k.cy - top_row).normalized(),       // top
        Eigen::Vector3d(0, -k.fy, bottom_row - k.cy).normalized()};  // bottom
  };
  // Culled by the rows' view; levels chosen in the whole image's, so that every band of a rolling
  // shutter draws a tile at the same level.
  v.planes = side_planes(row0, row1);
  v.image_planes = side_planes(0, c.height);
  return v;
}

std::int8_t GroupLevel(const LodGroup& group, const CullView& v,
                       const std::vector<TessellationConfig>& levels, double fx,
                       double pixel_error) {
  const double near = group.NearestDepthInView(v.eye, v.R_cam_world, v.image_planes);
  std::int8_t level = std::isinf(near) ? kOutOfView : 0;
  for (int l = static_cast<int>(levels.size()) - 1; l > 0 && level == 0; --l) {
    if (levels[l].max_error_m * fx <= pixel_error * near) level = static_cast<std::int8_t>(l);
  }
  return level;
}

}  // namespace sylva::sim
