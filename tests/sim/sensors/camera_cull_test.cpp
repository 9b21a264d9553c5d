#include "sim/sensors/camera_cull.hpp"

#include <gtest/gtest.h>

#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

TEST(CameraCull, SpheresInTheViewOfTheRowsAndWithinTheFarDistanceAreKept) {
  const CameraConfig c;  // 640 x 480, 80 m
  const msgs::CameraIntrinsics k = Intrinsics(c);
  const CullView image = MakeCullView(testing::LookingEast(), c, k, 0, c.height);
  EXPECT_TRUE(InView(image, {10, 0, 2}, 0.5, c.max_distance_m));    // ahead
  EXPECT_FALSE(InView(image, {-10, 0, 2}, 0.5, c.max_distance_m));  // behind
  EXPECT_FALSE(InView(image, {100, 0, 2}, 0.5, c.max_distance_m));  // beyond the far distance
  EXPECT_FALSE(InView(image, {10, 20, 2}, 0.5, c.max_distance_m));  // off the left edge
  EXPECT_TRUE(InView(image, {10, 20, 2}, 20.0, c.max_distance_m));  // reaching into the view
  EXPECT_TRUE(InView(image, {0.5, 0, 2}, 1.0, c.max_distance_m));   // round the eye
  EXPECT_TRUE(InView(image, {10, 0, -3}, 0.1, c.max_distance_m));   // 5 m under the axis
  // The top half of the image sees nothing under the axis.
  const CullView top = MakeCullView(testing::LookingEast(), c, k, 0, c.height / 2);
  EXPECT_FALSE(InView(top, {10, 0, -3}, 0.1, c.max_distance_m));
  EXPECT_TRUE(InView(top, {10, 0, 7}, 0.1, c.max_distance_m));
}

TEST(CameraCull, GroupsAreDrawnAtTheCoarsestLevelInBudgetAtTheirNearestDepth) {
  const CameraConfig c;  // 3 pixels of chord error
  const msgs::CameraIntrinsics k = Intrinsics(c);
  const CullView v = MakeCullView(testing::LookingEast(), c, k, 0, c.height);
  const std::vector<TessellationConfig> levels = RenderModelConfig{}.levels;
  const auto level = [&](double x_lo) {
    LodGroup g;
    g.lo = {x_lo, -0.5, 1.5};
    g.hi = {x_lo + 1, 0.5, 2.5};
    return GroupLevel(g, v, levels, k.fx, c.lod_pixel_error);
  };
  EXPECT_EQ(level(1), 0);  // 1 m away: the finest
  // 60 m away, the coarsest's 0.32 m project to 0.32 x 386 / 60 = 2.1 pixels.
  EXPECT_EQ(level(60), static_cast<int>(levels.size()) - 1);
  // 20 m away: 0.13 m project to 2.5 pixels, 0.2 m to 3.9.
  EXPECT_EQ(level(20), 2);
  EXPECT_EQ(level(-11), kOutOfView);  // behind the camera
}

}  // namespace
}  // namespace sylva::sim
