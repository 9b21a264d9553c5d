#include "sim/sensors/camera_image.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "scenes/mjcf.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

msgs::CameraIntrinsics ThreeByThree() {
  msgs::CameraIntrinsics k;
  k.width = k.height = 3;
  k.fx = k.fy = 2;
  k.cx = k.cy = 1.5;
  return k;
}

TEST(CameraImage, TheSkyIsPaintedWhereNothingWasDrawn) {
  const msgs::CameraIntrinsics k = ThreeByThree();
  std::vector<unsigned char> rgba(4 * 9, 0), rgb(3 * 9, 0);
  const unsigned char drawn[4] = {10, 20, 30, 255};
  std::copy_n(drawn, 4, &rgba[0]);  // GL's first pixel: the image's bottom left
  // Looking at the horizon: the middle row's rays are level.
  PaintSky(rgba, std::vector<Eigen::Isometry3d>(3, testing::LookingEast(Eigen::Vector3d::Zero())),
           k, Bands::kRgb, &rgb);
  EXPECT_EQ(rgb[0], 10);
  EXPECT_EQ(rgb[1], 20);
  EXPECT_EQ(rgb[2], 30);
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_EQ(rgb[3 * 4 + ch],
              static_cast<unsigned char>(255.0 * scenes::kSkyHorizonRgb[ch] + 0.5));
  }
  // Looking up: the middle pixel sees the zenith; the NIR of the sky is the mean of R and G.
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  up.linear().col(1) = Eigen::Vector3d(1, 0, 0);
  up.linear().col(2) = Eigen::Vector3d(0, 0, 1);
  PaintSky(rgba, std::vector<Eigen::Isometry3d>(3, up), k, Bands::kRgn, &rgb);
  EXPECT_NEAR(rgb[3 * 4], 255.0 * scenes::kSkyZenithRgb[0], 1.0);
  EXPECT_NEAR(rgb[3 * 4 + 1], 255.0 * scenes::kSkyZenithRgb[1], 1.0);
  EXPECT_EQ(rgb[3 * 4 + 2], (rgb[3 * 4] + rgb[3 * 4 + 1] + 1) / 2);
}

TEST(CameraImage, AnIdentityRemapKeepsThePixelsWhoseFootprintIsInside) {
  CameraFrame p;
  p.width = p.height = 3;
  for (int i = 0; i < 27; ++i) p.rgb.push_back(static_cast<std::uint8_t>(7 * i));
  p.depth_m.assign(9, 5.0f);
  for (std::uint32_t i = 0; i < 9; ++i) p.instance.push_back(100 + i);
  p.material.assign(9, 3);
  CameraRemap map;
  map.width = map.height = 3;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) map.src.insert(map.src.end(), {x + 0.5f, y + 0.5f});
  }
  const CameraFrame f = Resample(p, map);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) {
      const int i = 3 * y + x;
      const bool inside = x < 2 && y < 2;  // the bilinear footprint's far corner in the image
      for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(f.rgb[3 * i + ch], inside ? p.rgb[3 * i + ch] : 0);
      EXPECT_EQ(f.instance[i], inside ? p.instance[i] : kSkyId);
      EXPECT_EQ(f.depth_m[i], inside ? 5.0f : 0.0f);
    }
  }
}

TEST(CameraImage, TheRemapOfADistortedCameraStaysInsideItsPinholeImage) {
  CameraConfig c;
  c.width = 64;
  c.height = 48;
  c.distortion = {-0.3, 0.1, 0, 0, 0};  // barrel
  CameraRemap map;
  PrepareRemap(c, &map);
  EXPECT_LT(map.render_fx, Intrinsics(c).fx);  // a wider view
  ASSERT_EQ(map.src.size(), 2u * 64 * 48);
  for (std::size_t i = 0; i < map.src.size(); i += 2) {
    EXPECT_GE(map.src[i], 2 - 1e-3);
    EXPECT_LE(map.src[i], 62 + 1e-3);
    EXPECT_GE(map.src[i + 1], 2 - 1e-3);
    EXPECT_LE(map.src[i + 1], 46 + 1e-3);
  }
}

}  // namespace
}  // namespace sylva::sim
