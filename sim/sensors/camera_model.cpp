#include "sim/sensors/camera_model.hpp"

#include <algorithm>
#include <cmath>

#include "random/rng.hpp"

namespace sylva::sim {

std::string CameraConfig::Validate() const {
  if (!(width >= 16 && width <= 1280 && height >= 16 && height <= 960))
    return "width: image must be 16..1280 x 16..960 (the offscreen buffer)";
  if (!(focal_mm > 0 && sensor_width_mm > 0))
    return "focal_mm: focal length and sensor width must be > 0";
  if (!(near_m > 0 && max_distance_m > near_m)) return "max_distance_m: must exceed near_m > 0";
  for (double d : distortion) {
    if (!(std::abs(d) <= 1)) return "distortion: coefficients must be in [-1, 1]";
  }
  if (!(rolling_shutter_s >= 0 && rolling_shutter_s <= 0.1))
    return "rolling_shutter_s: readout must be in [0, 0.1] s";
  if (!(rolling_shutter_bands >= 2 && rolling_shutter_bands <= height))
    return "rolling_shutter_bands: must be in [2, height]";
  if (!(exposure_time_s >= 0 && exposure_time_s <= 0.1))
    return "exposure_time_s: must be in [0, 0.1] s";
  if (!(motion_blur_samples >= 1 && motion_blur_samples <= 16))
    return "motion_blur_samples: must be in [1, 16]";
  if (!(lod_pixel_error >= 0)) return "lod_pixel_error: must be >= 0";
  if (!(exposure > 0 && exposure <= 10)) return "exposure: must be in (0, 10]";
  if (!(gain > 0 && gain <= 64)) return "gain: must be in (0, 64]";
  if (!(shot_noise >= 0 && shot_noise <= 10)) return "shot_noise: must be in [0, 10]";
  if (!(read_noise_dn >= 0 && read_noise_dn <= 50)) return "read_noise_dn: must be in [0, 50]";
  return {};
}

namespace {

// 65536 standard normal deviates, shifted and scaled to an exact zero mean and unit variance: the
// imaging noise draws from them by a 16-bit random index, four draws per 64-bit random number
// (an 8-bit image cannot tell the difference; a polar-method normal per value would cost more
// than the rendering).
const std::vector<float>& NormalTable() {
  static const std::vector<float> table = [] {
    random::Rng rng(0x5eed, "sim.camera.normal_table");
    std::vector<double> z(65536);
    double mean = 0, var = 0;
    for (double& v : z) mean += (v = rng.Normal());
    mean /= z.size();
    for (double v : z) var += (v - mean) * (v - mean);
    const double sd = std::sqrt(var / z.size());
    std::vector<float> t(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) t[i] = static_cast<float>((z[i] - mean) / sd);
    return t;
  }();
  return table;
}

}  // namespace

void ApplyImaging(const CameraConfig& c, std::uint64_t seed, const std::string& camera, int frame,
                  std::vector<std::uint8_t>* rgb) {
  random::Rng rng(seed, "sim.camera." + camera + "." + std::to_string(frame));
  // Per rendered value: the signal in DN and its noise sigma. Shot noise grows with the signal
  // (Poisson, as a Gaussian); read noise scales with the gain.
  const double scale = c.gain * c.exposure;
  float signal[256], sigma[256];
  for (int v = 0; v < 256; ++v) {
    signal[v] = static_cast<float>(scale * v);
    sigma[v] = static_cast<float>(
        std::hypot(c.shot_noise * std::sqrt(scale * v * c.gain), c.read_noise_dn * c.gain));
  }
  const float* normal = NormalTable().data();
  // Four values per 64 random bits, 16 bits each (the normal table's index), low bits first.
  // Rounded half up (clamped first, so the truncation is a floor): no libm call per value.
  const auto noisy = [&](std::uint8_t v, std::uint64_t bits) {
    return static_cast<std::uint8_t>(
        std::clamp(signal[v] + sigma[v] * normal[bits & 0xFFFF], 0.0f, 255.0f) + 0.5f);
  };
  std::uint8_t* p = rgb->data();
  const std::size_t n = rgb->size(), whole = n - n % 4;
  for (std::size_t i = 0; i < whole; i += 4) {
    const std::uint64_t bits = rng.NextU64();
    p[i] = noisy(p[i], bits);
    p[i + 1] = noisy(p[i + 1], bits >> 16);
    p[i + 2] = noisy(p[i + 2], bits >> 32);
    p[i + 3] = noisy(p[i + 3], bits >> 48);
  }
  if (whole < n) {
    const std::uint64_t bits = rng.NextU64();
    for (std::size_t i = whole; i < n; ++i) p[i] = noisy(p[i], bits >> (16 * (i - whole)));
  }
}

msgs::CameraIntrinsics Intrinsics(const CameraConfig& c) {
  msgs::CameraIntrinsics k;
  k.width = c.width;
  k.height = c.height;
  k.fx = k.fy = c.focal_mm / c.sensor_width_mm * c.width;
  k.cx = 0.5 * c.width;
  k.cy = 0.5 * c.height;
  k.distortion = c.distortion;
  return k;
}

Eigen::Vector2d Distort(const std::array<double, 5>& d, const Eigen::Vector2d& u) {
  const double x = u.x(), y = u.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x),
          y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y};
}

Eigen::Vector2d Undistort(const std::array<double, 5>& d, const Eigen::Vector2d& distorted) {
  Eigen::Vector2d u = distorted;
  for (int i = 0; i < 20; ++i) {
    const double x = u.x(), y = u.y(), r2 = x * x + y * y;
    const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const Eigen::Vector2d tangential(2 * d[2] * x * y + d[3] * (r2 + 2 * x * x),
                                     d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y);
    u = (distorted - tangential) / radial;
  }
  return u;
}

}  // namespace sylva::sim
