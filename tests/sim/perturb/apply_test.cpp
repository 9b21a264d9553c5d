#include "sim/perturb/apply.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sim/perturb/windows.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

Trajectory Hover(double seconds) { return testing::Hover({0, 0, 10}, seconds); }

using testing::Window;

class PerturbationTest : public ::testing::Test {
 protected:
  PerturbationTest() : forest_(testing::FlatForest(200)) {
    testing::AddEllipsoid(&forest_, {0, 0, 10}, {60, 60, 60});  // every beam returns
    world_ = std::make_unique<World>(forest_, testing::NoRender());
    config_.range_sigma_m = 0;
    config_.dropout_strength_scale = 1e-9;
  }
  LidarFrame Scan(int i) const { return LidarSimulator(*world_, config_, 1).Scan(Hover(1), i); }
  scenes::Forest forest_;
  std::unique_ptr<World> world_;
  LidarConfig config_;
};

// The window [0.25, 0.35) s covers half of scan 2 ([0.2, 0.3)) and half of scan 3.
TEST_F(PerturbationTest, NoiseChangesRangesInsideTheWindowOnly) {
  Perturbation p = Window(perturb::Noise{1.0, 5.0}, 0.25, 0.35);
  LidarFrame f = Scan(2);
  const LidarFrame clean = f;
  bool dropped = false;
  PerturbationStats st;
  PerturbLidar({p}, config_, 1, 2, &f, &dropped, &st);
  ASSERT_EQ(f.scan.points.size(), clean.scan.points.size());
  double inside2 = 0;
  int n_in = 0;
  for (std::size_t i = 0; i < f.scan.points.size(); ++i) {
    const auto &a = f.scan.points[i], &b = clean.scan.points[i];
    const double t = msgs::NsToSeconds(f.true_stamp_ns) + a.time_offset_s;
    const double dr = std::hypot(a.x, a.y, a.z) - std::hypot(b.x, b.y, b.z);
    if (t < 0.25) {
      ASSERT_EQ(dr, 0.0) << "changed outside the window at " << t;
    } else {
      inside2 += std::pow(dr / std::hypot(b.x, b.y, b.z), 2), ++n_in;
    }
  }
  ASSERT_GT(n_in, 10000);
  EXPECT_NEAR(std::sqrt(inside2 / n_in), 0.05, 0.05 * 0.04);  // 5 % of range, 1 sigma
}

TEST_F(PerturbationTest, OcclusionMasksItsSectorInItsWindow) {
  Perturbation p = Window(perturb::Occlusion{{350, 20}}, 0.0, 0.25);  // wraps through forward
  for (int scan : {1, 5}) {
    LidarFrame f = Scan(scan);
    const std::size_t before = f.scan.points.size();
    bool dropped = false;
    PerturbationStats st;
    PerturbLidar({p}, config_, 1, scan, &f, &dropped, &st);
    int in_sector = 0;
    for (const auto& pt : f.scan.points) {
      double a = std::atan2(-pt.y, pt.x) * 180 / M_PI;
      if (a < 0) a += 360;
      in_sector += (a >= 350 || a <= 20);
    }
    if (scan == 1) {
      EXPECT_EQ(in_sector, 0);
      EXPECT_NEAR(static_cast<double>(before - f.scan.points.size()) / before, 30.0 / 360, 0.01);
    } else {
      EXPECT_EQ(f.scan.points.size(), before);  // scan 5 is at 0.5 s: outside
      EXPECT_GT(in_sector, 0);
    }
  }
}

TEST_F(PerturbationTest, AnOccludingBodyReturnsTheBeamsOfItsSector) {
  Perturbation p =
      Window(perturb::Occlusion{{80, 120}, 1.5}, 0.0, 0.25);  // a branch against the sensor's side
  LidarFrame f = Scan(1);
  const std::size_t before = f.scan.points.size();
  const std::vector<msgs::LidarPoint> original = f.scan.points;
  bool dropped = false;
  PerturbationStats st;
  PerturbLidar({p}, config_, 1, 1, &f, &dropped, &st);
  EXPECT_EQ(f.scan.points.size(), before);  // nothing lost: the beams hit the body instead
  int on_body = 0;
  for (std::size_t i = 0; i < f.scan.points.size(); ++i) {
    const auto& pt = f.scan.points[i];
    double a = std::atan2(-pt.y, pt.x) * 180 / M_PI;
    if (a < 0) a += 360;
    const double r = std::sqrt(pt.x * pt.x + pt.y * pt.y + pt.z * pt.z);
    if (a >= 80 && a <= 120) {
      EXPECT_NEAR(r, 1.5, 1e-5);
      EXPECT_EQ(f.truth[i].object_id, kOccluderId);
      ++on_body;
    } else {
      EXPECT_EQ(pt.x, original[i].x);  // outside the sector: untouched
      EXPECT_NE(f.truth[i].object_id, kOccluderId);
    }
  }
  EXPECT_EQ(st.lidar_points_occluded, on_body);
  EXPECT_NEAR(static_cast<double>(on_body) / before, 40.0 / 360, 0.01);
  // Closer than the minimum range: no returns at all.
  std::get<perturb::Occlusion>(p.kind).body_m = 0.3;
  LidarFrame g = Scan(1);
  PerturbLidar({p}, config_, 1, 1, &g, &dropped, &st);
  EXPECT_NEAR(static_cast<double>(before - g.scan.points.size()) / before, 40.0 / 360, 0.01);
}

TEST_F(PerturbationTest, OutliersAppearAtTheirRatioOnlyInTheWindow) {
  Perturbation p = Window(perturb::Outliers{0.1}, 0.2, 0.3);
  for (int scan : {2, 4}) {
    LidarFrame f = Scan(scan);
    const std::size_t before = f.scan.points.size();
    bool dropped = false;
    PerturbationStats st;
    PerturbLidar({p}, config_, 1, scan, &f, &dropped, &st);
    long outliers = 0;
    for (const auto& t : f.truth) outliers += t.object_id == kOutlierId;
    EXPECT_EQ(outliers, st.lidar_outliers_added);
    EXPECT_EQ(f.scan.points.size(), before + outliers);
    if (scan == 2) {
      // Binomial(n, 0.1): within 4 sigma.
      EXPECT_NEAR(outliers, 0.1 * before, 4 * std::sqrt(0.09 * before));
    } else {
      EXPECT_EQ(outliers, 0);
    }
  }
}

TEST_F(PerturbationTest, DropoutSilencesTheSensorInItsWindow) {
  const std::vector<Perturbation> ps = {Window(perturb::Dropout{}, 0.3, 0.5)};
  for (int scan : {2, 3, 4, 5}) {
    LidarFrame f = Scan(scan);
    bool dropped = false;
    PerturbationStats st;
    PerturbLidar(ps, config_, 1, scan, &f, &dropped, &st);
    EXPECT_EQ(dropped, scan == 3 || scan == 4) << scan;
    EXPECT_EQ(f.scan.points.empty(), dropped);
  }
  ImuRecord imu = SimulateImu(Hover(1), ImuConfig{}, 1);
  PerturbationStats st;
  PerturbImu(ps, ImuConfig{}, 1, &imu, &st);
  EXPECT_EQ(st.imu_samples_dropped, 80);  // 0.2 s at 400 Hz
  for (const auto& t : imu.truth) EXPECT_FALSE(t.t_ns >= 300'000'000 && t.t_ns < 500'000'000);
}

TEST_F(PerturbationTest, ImuNoiseScalesInsideTheWindow) {
  ImuConfig c;
  c.vibration_hz.clear();
  c.accel.random_walk = c.gyro.random_walk = 0;
  ImuRecord clean = SimulateImu(Hover(4), c, 3), noisy = clean;
  Perturbation p = Window(perturb::Noise{3.0}, 1.0, 3.0);
  PerturbationStats st;
  PerturbImu({p}, c, 3, &noisy, &st);
  double in2 = 0, out2 = 0;
  int n_in = 0, n_out = 0;
  for (std::size_t i = 0; i < noisy.samples.size(); ++i) {
    const double d = noisy.samples[i].accel_mps2.x() - clean.samples[i].accel_mps2.x();
    const double t = msgs::NsToSeconds(noisy.truth[i].t_ns);
    if (t >= 1.0 && t < 3.0)
      in2 += d * d, ++n_in;
    else
      out2 += d * d, ++n_out;
  }
  EXPECT_EQ(out2, 0.0);
  // The added noise has sqrt(3^2 - 1) times the white-noise sigma: total sigma 3x.
  const double sigma = c.accel.noise_density * std::sqrt(c.rate_hz) * std::sqrt(8.0);
  EXPECT_NEAR(std::sqrt(in2 / n_in), sigma, 0.1 * sigma);  // 800 samples: ~5 % sd of the sd
}

TEST_F(PerturbationTest, GnssDenialStaysInItsWindow) {
  Perturbation deny = Window(perturb::GnssDenial{}, 2.0, 4.0);
  const std::vector<Perturbation> ps = {deny};
  const World open(testing::FlatForest(200), testing::NoRender());
  const GnssRecord g = SimulateGnss(open, Hover(6), GnssConfig{}, 1, GnssConditionsOf(ps));
  for (const auto& f : g.fixes) {
    const double t = msgs::NsToSeconds(f.stamp_ns);
    EXPECT_EQ(f.quality == 0, t >= 2.0 && t < 4.0) << t;
  }
}

TEST(Perturbation, BlurActsOnItsCamerasInItsWindow) {
  Perturbation dark = Window(perturb::LowLight{0.2}, 1.0, 2.0);
  Perturbation blur = Window(perturb::Blur{5}, 1.0, 2.0);
  blur.sensors = {"stereo"};
  const std::vector<Perturbation> ps = {dark,
                                        blur};  // low light leaves the pixels to the camera model
  // A one-pixel-wide white line spreads over 5 pixels at a fifth of its value.
  const int w = 21, h = 3;
  std::vector<std::uint8_t> img(3 * w * h, 0);
  for (int y = 0; y < h; ++y)
    for (int ch = 0; ch < 3; ++ch) img[3 * (y * w + 10) + ch] = 250;
  std::vector<std::uint8_t> outside = img;
  BlurImage(ps, "stereo", 1'200'000'000, w, h, &img);
  EXPECT_EQ(img[3 * (1 * w + 10)], 50);
  EXPECT_EQ(img[3 * (1 * w + 8)], 50);
  EXPECT_EQ(img[3 * (1 * w + 7)], 0);
  BlurImage(ps, "stereo", 2'200'000'000, w, h, &outside);  // outside the window
  EXPECT_EQ(outside[3 * (1 * w + 10)], 250);
  std::vector<std::uint8_t> ms_img(3 * w * h, 0);
  ms_img[3 * (w + 10)] = 250;
  BlurImage(ps, "multispectral", 1'200'000'000, w, h,
            &ms_img);  // blur targets the stereo pair only
  EXPECT_EQ(ms_img[3 * (w + 10)], 250);
}

TEST(Perturbation, OcclusionCoversItsSectorOfACameraImageInItsWindow) {
  Perturbation body =
      Window(perturb::Occlusion{{10, 90}, 0.4}, 1.0, 2.0);  // the right part of the view
  body.sensors = {"stereo"};
  CameraConfig c;
  c.width = 64, c.height = 48;
  const msgs::CameraIntrinsics k = Intrinsics(c);
  CameraFrame f;
  f.width = c.width, f.height = c.height;
  f.rgb.assign(3 * 64 * 48, 200);
  f.depth_m.assign(64 * 48, 7.0f);
  f.instance.assign(64 * 48, 3);
  f.material.assign(64 * 48, 5);
  CameraFrame outside = f, other_camera = f;
  OccludeImage({body}, "stereo", 1'500'000'000, k, &f);
  const int first = static_cast<int>(
      std::ceil(k.cx + k.fx * std::tan(10 * M_PI / 180) - 0.5));  // first covered column
  for (int x : {0, first - 1, first, 63}) {
    const std::size_t i = 20 * 64 + x;
    if (x >= first) {
      EXPECT_LT(f.rgb[3 * i], 50) << x;
      EXPECT_EQ(f.instance[i], kOccluderId) << x;
      EXPECT_FLOAT_EQ(f.depth_m[i], 0.4f) << x;
    } else {
      EXPECT_EQ(f.rgb[3 * i], 200) << x;
      EXPECT_EQ(f.instance[i], 3u) << x;
    }
  }
  OccludeImage({body}, "stereo", 2'500'000'000, k, &outside);  // after the window
  EXPECT_EQ(outside.rgb, std::vector<std::uint8_t>(3 * 64 * 48, 200));
  OccludeImage({body}, "multispectral", 1'500'000'000, k, &other_camera);  // not a target
  EXPECT_EQ(other_camera.instance[20 * 64 + 63], 3u);
  // A mask blacks the sector out.
  Perturbation mask = body;
  std::get<perturb::Occlusion>(mask.kind).body_m = 0;
  CameraFrame m = outside;
  OccludeImage({mask}, "stereo", 1'500'000'000, k, &m);
  EXPECT_EQ(m.rgb[3 * (20 * 64 + 63)], 0);
  EXPECT_EQ(m.depth_m[20 * 64 + 63], 0.0f);
}

}  // namespace
}  // namespace sylva::sim

namespace sylva::sim {
namespace {

TEST(DynamicAgents, WalkersAreSeenByTheLidarInTheirWindowOnly) {
  scenes::Forest f = testing::FlatForest(60);
  const Perturbation p = Window(perturb::DynamicAgents{30, 1.2}, 0.2, 0.4);
  const std::vector<AgentSet> agents = MakeAgents({p}, f, 3);
  ASSERT_EQ(agents.size(), 1u);
  // The cameras get the same walkers; a perturbation aimed at the LiDAR alone leaves them out.
  const std::vector<AgentSet> seen = MakeAgents({p}, f, 3, "stereo");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].Position(7, 300'000'000), agents[0].Position(7, 300'000'000));
  Perturbation lidar_only = p;
  lidar_only.sensors = {"lidar"};
  EXPECT_TRUE(MakeAgents({lidar_only}, f, 3, "multispectral").empty());
  // Two perturbations' walkers never share an instance id, and keep theirs for every sensor.
  const std::vector<AgentSet> both = MakeAgents({lidar_only, p}, f, 3),
                              cameras = MakeAgents({lidar_only, p}, f, 3, "stereo");
  ASSERT_EQ(both.size(), 2u);
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(both[0].id(0), kAgentIdBase);
  EXPECT_EQ(both[1].id(0), both[0].id(both[0].size() - 1) + 1);
  EXPECT_EQ(cameras[0].id(0), both[1].id(0));
  const std::vector<std::uint32_t> ids = AgentIds({lidar_only, p});
  ASSERT_EQ(ids.size(), 60u);
  EXPECT_EQ(ids.front(), kAgentIdBase);
  EXPECT_EQ(ids.back(), both[1].id(29));
  // They walk at their speed and stay on the ground inside the forest.
  const Eigen::Vector3d a = agents[0].Position(0, 200'000'000),
                        b = agents[0].Position(0, 300'000'000);
  EXPECT_NEAR((b - a).head<2>().norm(), 0.12, 1e-6);
  EXPECT_NEAR(a.z(), 0.0, 1e-12);
  const World w(f, testing::NoRender());
  LidarConfig c;
  c.dropout_strength_scale = 1e-9;
  const LidarSimulator lidar(w, c, 1);
  const Trajectory t = testing::Hover({0, 0, 1.2}, 1.0);
  for (int scan : {1, 2, 3, 5}) {
    const LidarFrame frame = lidar.Scan(t, scan, &agents);
    int seen = 0;
    for (const auto& tr : frame.truth) {
      if (tr.object_id >= kAgentIdBase) {
        ++seen;
        EXPECT_EQ(tr.cls, scenes::SemanticClass::kOther);
      }
    }
    if (scan == 2 || scan == 3) {
      EXPECT_GT(seen, 50) << scan;  // 30 walkers in a 60 m square, seen from 1.2 m up
    } else {
      EXPECT_EQ(seen, 0) << scan;
    }
  }
}

}  // namespace
}  // namespace sylva::sim
