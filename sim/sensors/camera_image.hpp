#pragma once
// The camera's image stages on the CPU, around the GL passes (camera.hpp): the sky painted where
// nothing was drawn, and a distorted camera's image resampled from the pinhole image rendered for
// it.

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "sim/sensors/camera.hpp"
#include "sim/sensors/camera_model.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::sim {

// Where each pixel of a distorted image comes from in the pinhole image rendered for it.
struct CameraRemap {
  int width = 0, height = 0;
  double fx = 0;
  std::array<double, 5> distortion{};
  double render_fx = 0;  // the pinhole's focal length (shorter: a wider view)
  std::vector<float>
      src;  // per output pixel: x, y in the pinhole image (pixel units, centres at .5)
};

// The remap of a distorted camera (kept while the config's intrinsics stay the same): a pinhole
// focal length short enough that every distorted pixel's ray falls inside the pinhole image,
// and each pixel's source in it.
void PrepareRemap(const CameraConfig& config, CameraRemap* map);

// The distorted image from the `pinhole` one: bilinear for the picture, nearest for Truth; pixels
// whose source is off the pinhole image are black (and sky).
CameraFrame Resample(const CameraFrame& pinhole, const CameraRemap& map);

// A colour pass's picture from its read-back `rgba`, in OpenGL's row order: the colour where
// something was drawn (alpha not 0), else the sky; `row_pose` is the camera pose of each image
// row (top first), `k` the intrinsics rendered.
void PaintSky(const std::vector<unsigned char>& rgba,
              const std::vector<Eigen::Isometry3d>& row_pose, const msgs::CameraIntrinsics& k,
              Bands bands, std::vector<unsigned char>* rgb);

}  // namespace sylva::sim
