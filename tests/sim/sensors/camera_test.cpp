#include "sim/sensors/camera.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <utility>

#include "scenes/mjcf.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

class CameraTest : public ::testing::Test {
 protected:
  CameraTest() : forest_(testing::FlatForest(100)) {
    wall_ = testing::AddObject(
        &forest_, scenes::SemanticClass::kOther, "wall",
        scenes::SegmentPart(scenes::Shape::kCylinder, {10, 0, 2}, {10.5, 0, 2}, 5, 0));
    behind_ = testing::AddEllipsoid(&forest_, {-10, 0, 2}, {1, 1, 1});
    // Two rocks side by side in front of the wall, in one tile: merged into one geom.
    rock_left_ = testing::AddObject(
        &forest_, scenes::SemanticClass::kRock, "rock",
        scenes::EllipsoidPart({6, 2.6, 1.0}, {0.4, 0.4, 0.4}, 0, forest_.MaterialIndex("rock")));
    rock_right_ = testing::AddObject(&forest_, scenes::SemanticClass::kRock, "rock",
                                     scenes::EllipsoidPart({6, 1.4, 1.0}, {0.4, 0.4, 0.4}, 0, 0));
    world_ = std::make_unique<World>(forest_, WorldConfig{});
    renderer_ = std::make_unique<CameraRenderer>(*world_);
  }
  scenes::Forest forest_;
  std::uint32_t wall_ = 0, behind_ = 0, rock_left_ = 0, rock_right_ = 0;
  std::unique_ptr<World> world_;
  std::unique_ptr<CameraRenderer> renderer_;
};

TEST_F(CameraTest, DepthAndInstancesAreExactTruth) {
  const CameraConfig c;
  const CameraFrame f = renderer_->Render(testing::LookingEast(), c);
  ASSERT_EQ(f.width, 640);
  ASSERT_EQ(f.rgb.size(), 640u * 480 * 3);
  const auto at = [&](int x, int y) { return static_cast<std::size_t>(y) * f.width + x; };
  // The wall's face is at x = 10 m: depth 10 at the centre (24-bit depth buffer: ~1 cm here).
  EXPECT_NEAR(f.depth_m[at(320, 240)], 10.0, 0.02);
  EXPECT_EQ(f.instance[at(320, 240)], wall_);
  // Bottom row: the flat ground at z = 0, seen 2 m below: depth 2 fy / (v - cy).
  const double fy = Intrinsics(c).fy;
  EXPECT_EQ(f.instance[at(320, 479)], 0u);
  EXPECT_NEAR(f.depth_m[at(320, 479)], 2 * fy / (479.5 - 240), 0.02);
  // Top row, above the wall: sky.
  EXPECT_EQ(f.instance[at(320, 0)], kSkyId);
  EXPECT_EQ(f.depth_m[at(320, 0)], 0.0f);
  // The wall is lit: not black, and brighter than nothing.
  const auto* px = &f.rgb[3 * at(320, 240)];
  EXPECT_GT(px[0] + px[1] + px[2], 30);
  for (std::uint32_t id : f.instance) EXPECT_NE(id, behind_);  // never seen from here
}

TEST(CameraNir, FoliageIsBrightInNirAndDarkInRed) {
  scenes::Forest f = testing::FlatForest(100);
  const std::uint16_t leaf = f.MaterialIndex("foliage_broadleaf"), ash = f.MaterialIndex("ash");
  const std::uint32_t crown = testing::AddObject(
      &f, scenes::SemanticClass::kCanopy, "crown",
      scenes::SegmentPart(scenes::Shape::kCylinder, {10, 2.5, 2}, {10.5, 2.5, 2}, 2.4, leaf));
  testing::AddObject(
      &f, scenes::SemanticClass::kOther, "wall",
      scenes::SegmentPart(scenes::Shape::kCylinder, {10, -2.5, 2}, {10.5, -2.5, 2}, 2.4, ash));
  const World w(f, WorldConfig{});
  CameraRenderer r(w);
  const CameraFrame frame = r.Render(testing::LookingEast(), CameraConfig{});
  const std::vector<std::uint8_t> rgn =
      r.Render(testing::LookingEast(), CameraConfig{}, false, nullptr, 0, Bands::kRgn).rgb;
  // Image left is world +y: the foliage disc; image right: the ash disc.
  const std::size_t leaf_px = 240 * 640 + 200, ash_px = 240 * 640 + 440, sky_px = 320;
  ASSERT_EQ(frame.instance[leaf_px], crown);
  EXPECT_GT(rgn[3 * leaf_px + 2], 3 * rgn[3 * leaf_px]);        // NIR 0.50 against red 0.06
  EXPECT_GT(rgn[3 * leaf_px + 2], 3 * rgn[3 * ash_px + 2]);     // ash is dark in NIR (0.06)
  EXPECT_EQ(rgn[3 * leaf_px + 1], frame.rgb[3 * leaf_px + 1]);  // R and G as rendered
  EXPECT_EQ(rgn[3 * ash_px], frame.rgb[3 * ash_px]);
  // The sky: R and G as in the visible, NIR their mean.
  ASSERT_EQ(frame.instance[sky_px], kSkyId);
  EXPECT_EQ(rgn[3 * sky_px], frame.rgb[3 * sky_px]);
  EXPECT_EQ(rgn[3 * sky_px + 2], (rgn[3 * sky_px] + rgn[3 * sky_px + 1] + 1) / 2);
}

TEST(CameraSky, SkyIsAGradientFromTheHorizonToTheZenith) {
  const World w(testing::FlatForest(100), WorldConfig{});
  CameraRenderer r(w);
  const auto colour = [](double t, int ch) {
    return std::lround(255 * (scenes::kSkyHorizonRgb[ch] +
                              t * (scenes::kSkyZenithRgb[ch] - scenes::kSkyHorizonRgb[ch])));
  };
  // Level, looking east from 2 m: the image centre row is the horizon (the flat forest is 100 m
  // wide and its far side beyond the far plane), the top row is 32 deg up.
  const CameraFrame level = r.Render(testing::LookingEast(), CameraConfig{});
  const msgs::CameraIntrinsics k = Intrinsics(CameraConfig{});
  const double up = std::atan((k.cy - 0.5) / k.fy);
  for (int ch = 0; ch < 3; ++ch)
    EXPECT_NEAR(level.rgb[3 * 320 + ch], colour(std::sin(up), ch), 1) << ch;
  // Straight up: the zenith's colour in the middle of the image.
  Eigen::Isometry3d T = testing::LookingEast();
  T.linear() =
      Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix() * T.linear();
  const CameraFrame zenith = r.Render(T, CameraConfig{});
  const std::size_t centre = 240 * 640 + 320;
  EXPECT_EQ(zenith.instance[centre], kSkyId);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(zenith.rgb[3 * centre + ch], colour(1.0, ch), 1) << ch;
}

TEST_F(CameraTest, ObjectsMergedIntoATileKeepTheirOwnInstancesAndMaterials) {
  const CameraFrame f = renderer_->Render(testing::LookingEast(), CameraConfig{});
  const msgs::CameraIntrinsics k = Intrinsics(CameraConfig{});
  // The rocks' near faces at 5.6 m depth, 2.6 m and 1.4 m to the left, 1 m below the camera.
  const auto pixel = [&](double y_world) {
    const int u = static_cast<int>(k.cx + k.fx * (-y_world) / 5.6),
              v = static_cast<int>(k.cy + k.fy * 1.0 / 5.6);
    return static_cast<std::size_t>(v) * f.width + u;
  };
  const auto at_row = [&](int v) { return static_cast<std::size_t>(v) * f.width + 320; };
  EXPECT_EQ(f.instance[pixel(2.6)], rock_left_);
  EXPECT_EQ(f.instance[pixel(1.4)], rock_right_);
  EXPECT_NEAR(f.depth_m[pixel(2.6)], 5.6, 0.05);
  // The gap between them shows the wall; the ground below them, the terrain's material.
  EXPECT_EQ(f.instance[pixel(2.0)], wall_);
  EXPECT_EQ(f.material[pixel(2.6)], forest_.MaterialIndex("rock"));
  EXPECT_EQ(f.material[pixel(1.4)], 0);
  EXPECT_EQ(f.material[at_row(479)], forest_.terrain.material);
  EXPECT_EQ(f.material[0], -1);  // sky
  // Every pixel's instance is one of the scene's, the terrain or the sky: no id is made up.
  for (std::uint32_t id : f.instance)
    ASSERT_TRUE(id == wall_ || id == 0 || id == kSkyId || id == rock_left_ || id == rock_right_)
        << id;
}

TEST_F(CameraTest, RightStereoImageNeedsNoTruthPass) {
  const CameraFrame f = renderer_->Render(testing::LookingEast(), CameraConfig{}, false);
  EXPECT_EQ(f.rgb.size(), 640u * 480 * 3);
  EXPECT_TRUE(f.depth_m.empty());
  EXPECT_TRUE(f.instance.empty());
  EXPECT_EQ(f.rgb,
            renderer_->Render(testing::LookingEast(), CameraConfig{}).rgb);  // the same picture
}

TEST(CameraAgents, WalkersAreDrawnInsideTheirWindowWithTheirOwnInstances) {
  const scenes::Forest forest = testing::FlatForest(60);
  const World world(forest, WorldConfig{});
  CameraRenderer renderer(world);
  const std::vector<AgentSet> agents = {
      AgentSet(forest, 1, 0.0, 1.0, 2.0, 5)};  // standing still, 1-2 s
  const msgs::TimeNs inside = msgs::SecondsToNs(1.5), after = msgs::SecondsToNs(2.5);
  const Eigen::Vector3d foot = agents[0].Position(0, inside);
  Eigen::Isometry3d T =
      Eigen::Isometry3d::Identity();  // 5 m west of the agent, at its mid height, looking east
  T.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  T.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  T.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  T.translation() = foot + Eigen::Vector3d(-5, 0, 0.85);
  const CameraFrame seen = renderer.Render(T, CameraConfig{}, true, &agents, inside);
  const std::size_t centre = 240 * 640 + 320;
  EXPECT_EQ(seen.instance[centre], kAgentIdBase);
  EXPECT_EQ(seen.material[centre], kAgentMaterial);
  EXPECT_NEAR(seen.depth_m[centre], 5 - agents[0].radius(), 0.02);
  const std::vector<std::uint8_t> rgn =
      renderer.Render(T, CameraConfig{}, false, &agents, inside, Bands::kRgn).rgb;
  EXPECT_GT(rgn[3 * centre + 2], 20);  // the agent has an NIR of its own
  const CameraFrame gone = renderer.Render(T, CameraConfig{}, true, &agents, after);
  EXPECT_EQ(gone.instance[centre], kSkyId);  // nothing behind it but the sky at eye height
}

// How many pixels of two images `width` wide differ, and the first ("" when none).
template <typename T>
std::string Mismatches(const std::vector<T>& a, const std::vector<T>& b, int width) {
  if (a.size() != b.size()) return "sizes differ";
  std::size_t count = 0, first = 0;
  for (std::size_t i = a.size(); i-- > 0;) {
    if (a[i] != b[i]) ++count, first = i;
  }
  if (count == 0) return "";
  return std::to_string(count) + " pixels, the first at (" + std::to_string(first % width) + ", " +
         std::to_string(first / width) + "): " + std::to_string(a[first]) + " against " +
         std::to_string(b[first]);
}

// Every pass of a program-shaded renderer against the same passes of the fixed pipeline, seen from
// pose_at(t) with camera `c`: pictures within 1 DN (the program lights each vertex as the fixed
// pipeline does, in its own float arithmetic), and the same depths, instances and materials (the
// same transform and texels, the program's in one pass). Returns the program's Truth frame.
CameraFrame ExpectShadedAsTheFixedPipeline(const World& world,
                                           const CameraRenderer::PoseAt& pose_at, msgs::TimeNs t,
                                           const CameraConfig& c,
                                           const std::vector<AgentSet>* agents,
                                           std::size_t lit_pixel) {
  CameraRenderer program(world), fixed(world, 0, 1, Shading::kFixedFunction);
  CameraFrame truth;
  for (const Bands bands : {Bands::kRgb, Bands::kRgn}) {
    const CameraFrame a = program.Render(pose_at, t, c, true, agents, bands);
    const CameraFrame b = fixed.Render(pose_at, t, c, true, agents, bands);
    EXPECT_EQ(a.rgb.size(), b.rgb.size());
    int worst = 0;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < std::min(a.rgb.size(), b.rgb.size()); ++i) {
      const int d = std::abs(a.rgb[i] - b.rgb[i]);
      worst = std::max(worst, d);
      differ += d != 0;
    }
    EXPECT_LE(worst, 1);
    EXPECT_LT(differ, a.rgb.size() / 100);
    EXPECT_EQ(Mismatches(a.depth_m, b.depth_m, c.width), "");
    EXPECT_EQ(Mismatches(a.instance, b.instance, c.width), "");
    EXPECT_EQ(Mismatches(a.material, b.material, c.width), "");
    // Lit, not black: the comparison is of something drawn.
    EXPECT_GT(a.rgb[3 * lit_pixel] + a.rgb[3 * lit_pixel + 1] + a.rgb[3 * lit_pixel + 2], 30);
    if (bands == Bands::kRgb) truth = a;
  }
  return truth;
}

TEST_F(CameraTest, TheProgramShadesAsTheFixedPipeline) {
  const CameraConfig c;
  const CameraFrame f = ExpectShadedAsTheFixedPipeline(
      *world_, [](msgs::TimeNs) { return testing::LookingEast(); }, 0, c, nullptr, 240 * 640 + 320);
  EXPECT_EQ(f.instance[240 * 640 + 320], wall_);
}

TEST_F(CameraTest, TheProgramShadesAsTheFixedPipelineWithMotionBlurAndARollingShutter) {
  // Sideways at 20 m/s: every sub-exposure and band from its own pose, the Truth from the middle
  // sub-exposure's bands.
  CameraConfig c;
  c.rolling_shutter_s = 0.03;
  c.motion_blur_samples = 3;
  c.exposure_time_s = 0.01;
  const auto moving = [](msgs::TimeNs t) {
    Eigen::Isometry3d T = testing::LookingEast();
    T.translation().y() += 20 * msgs::NsToSeconds(t);
    return T;
  };
  const CameraFrame f = ExpectShadedAsTheFixedPipeline(*world_, moving, msgs::SecondsToNs(0.05), c,
                                                       nullptr, 240 * 640 + 320);
  EXPECT_EQ(f.instance[240 * 640 + 320], wall_);
}

TEST(CameraAgents, TheProgramShadesTheAgentsAsTheFixedPipeline) {
  const scenes::Forest forest = testing::FlatForest(60);
  const World world(forest, WorldConfig{});
  const std::vector<AgentSet> agents = {AgentSet(forest, 1, 0.0, 1.0, 2.0, 5)};
  const msgs::TimeNs t = msgs::SecondsToNs(1.5);
  Eigen::Isometry3d T = testing::LookingEast();
  T.translation() = agents[0].Position(0, t) + Eigen::Vector3d(-5, 0, 0.85);
  // The agent at the centre, textured white by the program as the fixed pipeline leaves it.
  const std::size_t centre = 240 * 640 + 320;
  const CameraFrame f = ExpectShadedAsTheFixedPipeline(
      world, [&](msgs::TimeNs) { return T; }, t, CameraConfig{}, &agents, centre);
  EXPECT_EQ(f.instance[centre], kAgentIdBase);
  EXPECT_EQ(f.material[centre], kAgentMaterial);
}

TEST_F(CameraTest, DistortedImagesFollowTheLensModel) {
  CameraConfig c;
  c.distortion = {-0.25, 0.05, 0, 0, 0};  // barrel, as a wide lens
  const CameraFrame f = renderer_->Render(testing::LookingEast(), c);
  const msgs::CameraIntrinsics k = Intrinsics(c);
  EXPECT_EQ(k.distortion, c.distortion);
  // The optical axis is unmoved: the wall, 10 m ahead.
  EXPECT_NEAR(f.depth_m[240 * 640 + 320], 10.0, 0.02);
  EXPECT_EQ(f.instance[240 * 640 + 320], wall_);
  // Ground pixels near the bottom corners: each sees the ground where the undistorted ray of
  // that pixel meets z = 0, 2 m below the camera (depth = 2 / y_undistorted).
  int checked = 0;
  for (const auto& [x, y] :
       {std::pair{5, 470}, std::pair{630, 475}, std::pair{60, 440}, std::pair{320, 479}}) {
    const Eigen::Vector2d u =
        Undistort(c.distortion, {(x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy});
    const std::size_t i = static_cast<std::size_t>(y) * 640 + x;
    ASSERT_EQ(f.instance[i], 0u) << x << "," << y;
    EXPECT_NEAR(f.depth_m[i], 2.0 / u.y(), 0.03 * 2.0 / u.y()) << x << "," << y;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
  // A pinhole with the same focal length sees less: its corner ray is nearer the axis, so the
  // ground it sees there is farther than the barrel lens's.
  const CameraFrame pin = renderer_->Render(testing::LookingEast(), CameraConfig{});
  EXPECT_GT(pin.depth_m[475 * 640 + 630], 1.1 * f.depth_m[475 * 640 + 630]);
}

// The middle column of the wall's pixels on a row (-1: none).
double WallMiddle(const CameraFrame& f, std::uint32_t wall, int row) {
  int first = -1, last = -1;
  for (int x = 0; x < f.width; ++x) {
    if (f.instance[static_cast<std::size_t>(row) * f.width + x] != wall) continue;
    if (first < 0) first = x;
    last = x;
  }
  return first < 0 ? -1 : 0.5 * (first + last);
}

TEST_F(CameraTest, RollingShutterSkewsAMovingViewAndLeavesAStillOneAlone) {
  CameraConfig c;
  c.rolling_shutter_s = 0.03;
  const CameraFrame global = renderer_->Render(testing::LookingEast(), CameraConfig{});
  const CameraFrame still =
      renderer_->Render(testing::LookingEast(), c);  // bands from the same pose
  int same = 0;
  for (std::size_t i = 0; i < still.instance.size(); ++i)
    same += still.instance[i] == global.instance[i];
  EXPECT_GT(same, 0.998 * still.instance.size());
  EXPECT_NEAR(WallMiddle(still, wall_, 60), WallMiddle(still, wall_, 230), 0.5);
  // Sideways at 20 m/s (world +y is image left): later rows see the scene shifted right by
  // fx v dt / depth, dt between the middle rows of their bands (75 and 225 of 16 x 30 rows).
  const double v = 20;
  const CameraRenderer::PoseAt moving = [&](msgs::TimeNs t) {
    Eigen::Isometry3d T = testing::LookingEast();
    T.translation().y() += v * msgs::NsToSeconds(t);
    return T;
  };
  const CameraFrame skewed = renderer_->Render(moving, 0, c);
  const double dt = c.rolling_shutter_s * (225 - 75) / 480.0, fx = Intrinsics(c).fx;
  EXPECT_NEAR(WallMiddle(skewed, wall_, 230) - WallMiddle(skewed, wall_, 60), fx * v * dt / 10,
              1.0);
}

TEST_F(CameraTest, MotionBlurSmearsEdgesAlongTheMotion) {
  CameraConfig c;
  c.exposure_time_s = 0.02;
  c.motion_blur_samples = 8;
  const CameraRenderer::PoseAt moving = [&](msgs::TimeNs t) {
    Eigen::Isometry3d T = testing::LookingEast();
    T.translation().y() += 20 * msgs::NsToSeconds(t);  // 0.4 m during the exposure: ~15 px at 10 m
    return T;
  };
  const CameraFrame sharp = renderer_->Render(moving, 0, CameraConfig{});
  const CameraFrame blurred = renderer_->Render(moving, 0, c);
  // Row 240 across the wall's left edge: count the pixels between the wall's and the sky's
  // brightness (a sharp edge has at most a couple).
  const auto ramp = [](const CameraFrame& f) {
    const std::size_t row = 200 * 640;
    const int wall = f.rgb[3 * (row + 320)], sky = f.rgb[3 * (row + 5)];
    int between = 0;
    for (int x = 5; x < 320; ++x) {
      const int v = f.rgb[3 * (row + x)];
      between += v > std::min(wall, sky) + 8 && v < std::max(wall, sky) - 8;
    }
    return between;
  };
  EXPECT_LE(ramp(sharp), 3);
  EXPECT_GE(ramp(blurred), 8);
  // Truth stays sharp: the middle sub-exposure's (the 5th of 8, at 1.25 ms), ids and depths.
  for (std::uint32_t id : blurred.instance)
    ASSERT_TRUE(id == wall_ || id == 0 || id == kSkyId || id == rock_left_ || id == rock_right_);
  const CameraFrame middle =
      renderer_->Render(moving, msgs::SecondsToNs(0.02 * (4.5 / 8 - 0.5)), CameraConfig{});
  EXPECT_EQ(blurred.instance, middle.instance);
  EXPECT_EQ(blurred.depth_m, middle.depth_m);
}

TEST_F(CameraTest, CullsWhatIsOutOfViewOrFar) {
  CameraConfig c;
  const CameraFrame f = renderer_->Render(testing::LookingEast(), c);
  EXPECT_GE(f.geoms_culled, 1);  // the ellipsoid behind the camera
  c.max_distance_m =
      2.5;  // the wall mesh's bounding sphere (MuJoCo's, around its box) starts 3.2 m away
  const CameraFrame near = renderer_->Render(testing::LookingEast(), c);
  EXPECT_NE(near.instance[240 * 640 + 320], wall_);
  EXPECT_GT(near.geoms_culled, f.geoms_culled);
}

TEST(CameraCulling, AGeomAboveTheViewIsCulledThoughInsideTheCornersCone) {
  // Looking east from 2 m: the image spans 31.9 deg up, its corners 47.5 deg off the axis. A
  // ball 40 deg up, straight ahead, is inside the corners' cone but above the top edge; one
  // 25 deg up is in view. Each alone in its tile.
  const auto drawn = [](double elevation_deg) {
    scenes::Forest f = testing::FlatForest(100);
    const double x = 17.5, z = 2 + x * std::tan(elevation_deg * M_PI / 180);
    testing::AddEllipsoid(&f, {x, 2.5, z}, {0.3, 0.3, 0.3});
    const World w(f, WorldConfig{});
    CameraRenderer r(w);
    return r.Render(testing::LookingEast(), CameraConfig{}, false).geoms_drawn;
  };
  const World bare(testing::FlatForest(100), WorldConfig{});
  const int terrain_only =
      CameraRenderer(bare).Render(testing::LookingEast(), CameraConfig{}, false).geoms_drawn;
  EXPECT_EQ(drawn(25), terrain_only + 1);
  EXPECT_EQ(drawn(40), terrain_only);
}

TEST(CameraCulling, ATileWhoseBoxIsOutOfViewIsCulledThoughItsBoundingSphereReachesIn) {
  // Looking east from 2 m, the image's left edge 39.7 deg off the axis: a log from 2 m to 30 m
  // ahead, 30 m to the left, is at least 45 deg off it, wholly out of view; its mesh's bounding
  // sphere (14 m round its middle, 34 m away) reaches 2 deg into the view.
  const auto drawn = [](double far_end_m) {
    scenes::Forest f = testing::FlatForest(100);
    testing::AddObject(
        &f, scenes::SemanticClass::kOther, "log",
        scenes::SegmentPart(scenes::Shape::kCylinder, {2, 30, 0.3}, {far_end_m, 30, 0.3}, 0.3, 0));
    const World w(f, WorldConfig{});
    CameraRenderer r(w);
    return r.Render(testing::LookingEast(), CameraConfig{}, false).geoms_drawn;
  };
  const World bare(testing::FlatForest(100), WorldConfig{});
  const int terrain_only =
      CameraRenderer(bare).Render(testing::LookingEast(), CameraConfig{}, false).geoms_drawn;
  EXPECT_EQ(drawn(30), terrain_only);
  EXPECT_EQ(drawn(45), terrain_only + 1);  // its far end in view (beyond 36 m ahead)
}

TEST(CameraLevels, ATileIsDrawnAtTheLevelOfItsPartInView) {
  // A log 60 m long straight ahead, its top 2.4 m below a camera pitched 28 deg up: its box's
  // nearest point is 2.4 m away, under the view, but the view reaches down to it only some 30 m
  // ahead (the bottom edge looks 3.9 deg down). The tile is drawn at the level for 30 m (20 cm
  // chord error: 2.6 px there), not the finest that 2.4 m would take.
  scenes::Forest f = testing::FlatForest(100);
  testing::AddObject(
      &f, scenes::SemanticClass::kOther, "log",
      scenes::SegmentPart(scenes::Shape::kCylinder, {0.5, 0, 0.3}, {60, 0, 0.3}, 0.3, 0));
  const World w(f, WorldConfig{});
  CameraRenderer r(w);
  Eigen::Isometry3d T = testing::LookingEast();
  T.translation().z() = 3;
  T.linear() =
      Eigen::AngleAxisd(-28 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * T.linear();
  ASSERT_GT(T.linear().col(2).z(), 0.4);  // looking up
  const CameraFrame frame = r.Render(T, CameraConfig{}, false);
  // The terrain's tiles in view, as the same view of the bare terrain draws them.
  const World bare(testing::FlatForest(100), WorldConfig{});
  const long terrain_triangles =
      CameraRenderer(bare).Render(T, CameraConfig{}, false).triangles_drawn;
  // The log's geom at each level: the frame drew the 20 cm one's triangles.
  const mjModel* m = w.render_model();
  std::vector<long> level_triangles(w.config().render.levels.size(), 0);
  for (int g = 0; g < m->ngeom; ++g) {
    const RenderGeom* info = w.RenderGeomInfo(g);
    if (info && info->lod >= 0) level_triangles[info->lod] = m->mesh_facenum[m->geom_dataid[g]];
  }
  ASSERT_EQ(w.config().render.levels[3].max_error_m, 0.2);
  EXPECT_EQ(frame.geoms_coarse, 1);
  EXPECT_EQ(frame.triangles_drawn - terrain_triangles, level_triangles[3]);
  EXPECT_LT(level_triangles[3], level_triangles[0]);
}

}  // namespace
}  // namespace sylva::sim
