#include "sim/sensors/camera_image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "scenes/mjcf.hpp"

namespace sylva::sim {

void PrepareRemap(const CameraConfig& c, CameraRemap* map) {
  const msgs::CameraIntrinsics k = Intrinsics(c);
  if (map->width == c.width && map->height == c.height && map->fx == k.fx &&
      map->distortion == c.distortion)
    return;
  map->width = c.width;
  map->height = c.height;
  map->fx = k.fx;
  map->distortion = c.distortion;
  // Normalised undistorted coordinates of every output pixel; the widest along the border sets
  // the pinhole's focal length (with two pixels to spare for the bilinear footprint).
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  std::vector<Eigen::Vector2d> rays(n);
  double scale = 1;
  for (int y = 0; y < c.height; ++y) {
    for (int x = 0; x < c.width; ++x) {
      const Eigen::Vector2d u =
          Undistort(c.distortion, {(x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy});
      rays[static_cast<std::size_t>(y) * c.width + x] = u;
      scale = std::max(
          {scale, std::abs(u.x()) * k.fx / (k.cx - 2), std::abs(u.y()) * k.fy / (k.cy - 2)});
    }
  }
  map->render_fx = k.fx / scale;
  map->src.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    map->src[2 * i] = static_cast<float>(k.cx + map->render_fx * rays[i].x());
    map->src[2 * i + 1] = static_cast<float>(k.cy + map->render_fx * rays[i].y());
  }
}

void PaintSky(const std::vector<unsigned char>& rgba,
              const std::vector<Eigen::Isometry3d>& row_pose, const msgs::CameraIntrinsics& k,
              Bands bands, std::vector<unsigned char>* rgb) {
  // A gradient from the horizon to the zenith by the sine of the ray's elevation (the horizon
  // colour below it); the multispectral camera's NIR of the sky is the mean of its R and G.
  const int width = k.width, height = k.height;
  double horizon[3], rise[3];  // in DN, the horizon's with 0.5 added for the rounding
  for (int ch = 0; ch < 3; ++ch) {
    horizon[ch] = 255.0 * scenes::kSkyHorizonRgb[ch] + 0.5;
    rise[ch] = 255.0 * (scenes::kSkyZenithRgb[ch] - scenes::kSkyHorizonRgb[ch]);
  }
  for (int y_gl = 0; y_gl < height; ++y_gl) {
    const int y = height - 1 - y_gl;  // OpenGL rows run bottom-up
    const std::size_t row = static_cast<std::size_t>(y_gl) * width;
    const Eigen::Matrix3d& R = row_pose[y].linear();
    const Eigen::Vector3d base = R * Eigen::Vector3d(-k.cx / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0),
                          step = R.col(0) / k.fx;
    for (int x = 0; x < width; ++x) {
      const unsigned char* drawn = &rgba[4 * (row + x)];
      unsigned char* px = &(*rgb)[3 * (row + x)];
      if (drawn[3] != 0) {
        std::copy_n(drawn, 3, px);
        continue;
      }
      const Eigen::Vector3d ray = base + (x + 0.5) * step;
      const double t = std::max(0.0, ray.z() / ray.norm());
      for (int ch = 0; ch < 3; ++ch)
        px[ch] =
            static_cast<unsigned char>(horizon[ch] + t * rise[ch]);  // positive: truncation rounds
      if (bands == Bands::kRgn) px[2] = static_cast<unsigned char>((px[0] + px[1] + 1) / 2);
    }
  }
}

CameraFrame Resample(const CameraFrame& p, const CameraRemap& map) {
  CameraFrame f;
  f.width = p.width;
  f.height = p.height;
  f.geoms_drawn = p.geoms_drawn;
  f.geoms_culled = p.geoms_culled;
  f.geoms_coarse = p.geoms_coarse;
  f.triangles_drawn = p.triangles_drawn;
  const std::size_t n = static_cast<std::size_t>(f.width) * f.height;
  const bool truth = !p.depth_m.empty();
  f.rgb.assign(3 * n, 0);
  if (truth) {
    f.depth_m.assign(n, 0.0f);
    f.instance.assign(n, kSkyId);
    f.material.assign(n, -1);
  }
  for (std::size_t i = 0; i < n; ++i) {
    // Bilinear for the picture; nearest for Truth (ids and depths must not blend).
    const double x = map.src[2 * i] - 0.5, y = map.src[2 * i + 1] - 0.5;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= p.width || y0 + 1 >= p.height) continue;
    const double ax = x - x0, ay = y - y0;
    const std::size_t a = static_cast<std::size_t>(y0) * p.width + x0, b = a + 1, c = a + p.width,
                      d = c + 1;
    for (int ch = 0; ch < 3; ++ch) {
      const double v = (1 - ay) * ((1 - ax) * p.rgb[3 * a + ch] + ax * p.rgb[3 * b + ch]) +
                       ay * ((1 - ax) * p.rgb[3 * c + ch] + ax * p.rgb[3 * d + ch]);
      f.rgb[3 * i + ch] = static_cast<std::uint8_t>(std::lround(v));
    }
    if (truth) {
      const std::size_t near = (ay < 0.5 ? (ax < 0.5 ? a : b) : (ax < 0.5 ? c : d));
      f.depth_m[i] = p.depth_m[near];
      f.instance[i] = p.instance[near];
      f.material[i] = p.material[near];
    }
  }
  return f;
}

}  // namespace sylva::sim
