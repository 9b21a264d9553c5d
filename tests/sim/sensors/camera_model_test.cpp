#include "sim/sensors/camera_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace sylva::sim {
namespace {

TEST(CameraModel, IntrinsicsFollowTheLensAndSensor) {
  const msgs::CameraIntrinsics k = Intrinsics(CameraConfig{});
  EXPECT_NEAR(k.fx, 8.5 / 14.1 * 640, 1e-9);  // 385.8 px
  EXPECT_EQ(k.fx, k.fy);
  EXPECT_EQ(k.cx, 320);
  EXPECT_EQ(k.cy, 240);
}

TEST(CameraImaging, NoiseAndExposureFollowTheModel) {
  CameraConfig c;
  c.shot_noise = 0;
  c.read_noise_dn = 2.0;
  std::vector<std::uint8_t> img(200000, 100);
  ApplyImaging(c, 1, "left", 0, &img);
  double sum = 0, sum2 = 0;
  for (std::uint8_t v : img) sum += v, sum2 += (v - 100.0) * (v - 100.0);
  EXPECT_NEAR(sum / img.size(), 100.0, 0.05);
  // Rounding to integers adds 1/12 DN^2 of variance to the 4 DN^2 of read noise.
  EXPECT_NEAR(std::sqrt(sum2 / img.size()), std::sqrt(4.0 + 1.0 / 12), 0.03);
  c.read_noise_dn = 0;
  c.exposure = 0.25;  // low light: a quarter of the signal
  std::vector<std::uint8_t> dark(1000, 200);
  ApplyImaging(c, 1, "left", 0, &dark);
  EXPECT_EQ(dark[7], 50);
  std::vector<std::uint8_t> again(200000, 100);
  c = CameraConfig{};
  ApplyImaging(c, 1, "left", 3, &again);
  std::vector<std::uint8_t> same(200000, 100);
  ApplyImaging(c, 1, "left", 3, &same);
  EXPECT_EQ(again, same);  // reproducible per (seed, camera, frame)
}

TEST(CameraDistortion, UndistortInvertsDistort) {
  const std::array<double, 5> d = {-0.28, 0.07, 0.001, -0.0005, 0.0};
  for (const Eigen::Vector2d& u :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5, -0.3), Eigen::Vector2d(-0.8, 0.6)}) {
    EXPECT_LT((Undistort(d, Distort(d, u)) - u).norm(), 1e-9) << u.transpose();
  }
  EXPECT_LT(Distort(d, {0.8, 0}).x(), 0.8);  // barrel: the edges pulled in
  EXPECT_EQ(Distort({}, {0.3, 0.2}), Eigen::Vector2d(0.3, 0.2));
}

}  // namespace
}  // namespace sylva::sim
