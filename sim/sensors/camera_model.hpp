#pragma once
// What a camera is, apart from how it is rendered: its configuration (lens, sensor, exposure,
// shutter, noise), the intrinsics and lens distortion of the calibration message, and the
// sensor's imaging noise applied to a rendered image. sim/sensors/camera.hpp renders through it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "system/msgs/messages.hpp"

namespace sylva::sim {

struct CameraConfig {
  int width = 640, height = 480;  // reduced from the Alvium 1800 U-2040c's 5496 x 3672
  double focal_mm = 8.5;          // lens
  double sensor_width_mm = 14.1;  // Alvium 1800 U-2040c
  // Lens distortion, OpenCV radial-tangential: k1 k2 p1 p2 k3 (all 0: a pinhole). The image is
  // rendered as a pinhole wide enough to cover the distorted view, then resampled.
  std::array<double, 5> distortion{};
  double near_m = 0.05;
  double max_distance_m = 80;  // far plane and culling distance
  // Level of detail: each tile of the render model is drawn at the coarsest level whose chord
  // error projects to at most this many pixels at the tile's least depth in view (the finest
  // otherwise).
  double lod_pixel_error = 3.0;
  // Imaging: digital numbers = gain x exposure x rendered + shot noise + read noise, clipped.
  double exposure = 1.0;  // relative exposure (low light: < 1)
  // Motion blur: the image is the mean of motion_blur_samples renders spread over
  // exposure_time_s around the frame time (1: an instant).
  double exposure_time_s = 0.005;
  int motion_blur_samples = 1;
  // Rolling shutter: rows are read out top to bottom over rolling_shutter_s (0: global shutter),
  // rendered in rolling_shutter_bands bands, each from the pose at its middle row's time.
  double rolling_shutter_s = 0;
  int rolling_shutter_bands = 16;
  double gain = 1.0;
  double shot_noise = 0.35;      // sigma = shot_noise x sqrt(DN) (photon noise)
  double read_noise_dn = 1.5;    // sigma in DN
  std::string Validate() const;  // empty when valid
};

// The sensor's noise and exposure applied to a rendered 8-bit image, in place (deterministic for a
// given seed and frame index).
void ApplyImaging(const CameraConfig& config, std::uint64_t seed, const std::string& camera,
                  int frame, std::vector<std::uint8_t>* rgb);

// Intrinsics of a config (square pixels, principal point at the centre) with its distortion.
msgs::CameraIntrinsics Intrinsics(const CameraConfig& config);

// OpenCV's radial-tangential model on normalised image coordinates, and its inverse (fixed-point
// iteration, as cv::undistortPoints does).
Eigen::Vector2d Distort(const std::array<double, 5>& d, const Eigen::Vector2d& undistorted);
Eigen::Vector2d Undistort(const std::array<double, 5>& d, const Eigen::Vector2d& distorted);

}  // namespace sylva::sim
