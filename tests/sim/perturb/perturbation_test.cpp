#include "sim/perturb/perturbation.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/sim/perturb/windows.hpp"

namespace sylva::sim {
namespace {

using testing::Window;

TEST(Perturbation, EveryKindIsMadeByItsNameAndSaysIt) {
  const std::vector<std::string> expected = {"noise",     "occlusion", "outliers",
                                             "dropout",   "clock",     "gnss_denial",
                                             "low_light", "blur",      "dynamic_agents"};
  EXPECT_EQ(PerturbationTypes(), expected);
  for (const std::string& type : expected) {
    Perturbation p;
    ASSERT_TRUE(MakePerturbationKind(type, &p.kind)) << type;
    EXPECT_EQ(p.type(), type);
    EXPECT_EQ(p.Validate(), "") << type;  // the defaults are valid
  }
  PerturbationKind k = perturb::Blur{9};
  EXPECT_FALSE(MakePerturbationKind("fog", &k));
  ASSERT_NE(std::get_if<perturb::Blur>(&k), nullptr);  // left as it was
  EXPECT_EQ(std::get<perturb::Blur>(k).blur_px, 9);
  // A kind made by name starts from its defaults.
  ASSERT_TRUE(MakePerturbationKind("dynamic_agents", &k));
  EXPECT_EQ(std::get<perturb::DynamicAgents>(k).count, 5);
}

TEST(Perturbation, TargetsOnlyTheSensorsItsKindActsOn) {
  const Perturbation outliers = Window(perturb::Outliers{0.1}, 0, 1);
  EXPECT_TRUE(outliers.Targets("lidar"));
  EXPECT_FALSE(outliers.Targets("imu"));
  EXPECT_FALSE(outliers.Targets("radar"));
  Perturbation dropout = Window(perturb::Dropout{}, 0, 1);
  for (const char* s : {"lidar", "imu", "gnss", "stereo", "multispectral"})
    EXPECT_TRUE(dropout.Targets(s)) << s;
  dropout.sensors = {"imu"};
  EXPECT_TRUE(dropout.Targets("imu"));
  EXPECT_FALSE(dropout.Targets("lidar"));
  EXPECT_FALSE(Window(perturb::LowLight{}, 0, 1).Targets("lidar"));
  EXPECT_EQ(SensorBit("gnss"), kGnssSensor);
  EXPECT_EQ(SensorBit("GNSS"), 0u);
}

TEST(Perturbation, IsActiveInItsHalfOpenWindow) {
  const Perturbation p = Window(perturb::Dropout{}, 1.0, 2.0);
  EXPECT_FALSE(p.Active(999'999'999));
  EXPECT_TRUE(p.Active(1'000'000'000));
  EXPECT_TRUE(p.Active(1'999'999'999));
  EXPECT_FALSE(p.Active(2'000'000'000));
}

TEST(Perturbation, ValidationNamesTheField) {
  Perturbation p = Window(perturb::Occlusion{}, 0, 1);
  p.sensors = {"imu"};
  EXPECT_EQ(p.Validate(), "sensors: 'imu' is not a target of occlusion");
  p = Perturbation{};
  p.start_s = 5, p.end_s = 2;
  EXPECT_EQ(p.Validate().rfind("start_s:", 0), 0u);
  EXPECT_EQ(Window(perturb::Noise{0.5}, 0, 1).Validate().rfind("scale:", 0), 0u);
  EXPECT_EQ(Window(perturb::Noise{1, 101}, 0, 1).Validate().rfind("range_noise_pct:", 0), 0u);
  EXPECT_EQ(Window(perturb::LowLight{2}, 0, 1).Validate().rfind("scale:", 0), 0u);
  EXPECT_EQ(Window(perturb::LowLight{0.2}, 0, 1).Validate(),
            "");  // darkening is what low light does
  EXPECT_EQ(Window(perturb::Occlusion{{0, 90}, 11}, 0, 1).Validate().rfind("body_m:", 0), 0u);
  EXPECT_EQ(Window(perturb::Outliers{1.5}, 0, 1).Validate().rfind("ratio:", 0), 0u);
  EXPECT_EQ(Window(perturb::Clock{4000}, 0, 1).Validate().rfind("offset_step_s:", 0), 0u);
  EXPECT_EQ(Window(perturb::Blur{0}, 0, 1).Validate().rfind("blur_px:", 0), 0u);
  EXPECT_EQ(Window(perturb::DynamicAgents{201}, 0, 1).Validate().rfind("count:", 0), 0u);
  EXPECT_EQ(Window(perturb::DynamicAgents{5, 16}, 0, 1).Validate().rfind("speed_mps:", 0), 0u);
}

TEST(Perturbation, QueriesCombineTheActiveKindsOfTheirSensor) {
  Perturbation noisy = Window(perturb::Noise{2}, 1.0, 3.0),
               noisier = Window(perturb::Noise{3}, 2.0, 4.0);
  noisier.sensors = {"imu"};
  const Perturbation gone = Window(perturb::Dropout{}, 2.0, 2.5);
  const Perturbation dark = Window(perturb::LowLight{0.2}, 1.0, 2.0);
  const std::vector<Perturbation> ps = {noisy, noisier, gone, dark};
  EXPECT_DOUBLE_EQ(NoiseScale(ps, "imu", 500'000'000), 1.0);
  EXPECT_DOUBLE_EQ(NoiseScale(ps, "imu", 2'500'000'000), 6.0);  // both windows
  EXPECT_DOUBLE_EQ(NoiseScale(ps, "lidar", 2'500'000'000), 2.0);
  EXPECT_DOUBLE_EQ(NoiseScale(ps, "stereo", 2'500'000'000), 1.0);  // noise is not a camera's
  EXPECT_TRUE(Silenced(ps, "gnss", 2'200'000'000));
  EXPECT_FALSE(Silenced(ps, "gnss", 2'500'000'000));
  EXPECT_DOUBLE_EQ(CameraExposure(ps, "stereo", 1'500'000'000, 1.0), 0.2);
  EXPECT_DOUBLE_EQ(CameraExposure(ps, "multispectral", 1'500'000'000, 1.0),
                   0.2);  // no sensors: every camera
  EXPECT_DOUBLE_EQ(CameraExposure(ps, "stereo", 2'500'000'000, 1.0), 1.0);
}

TEST(Perturbation, ClockStepsAndDriftStayInTheirWindow) {
  Perturbation clock = Window(perturb::Clock{0.5, 100}, 1.0, 2.0);
  clock.sensors = {"lidar"};
  const std::vector<Perturbation> cs = {clock};
  EXPECT_EQ(ClockError(cs, "lidar", 500'000'000), 0);
  EXPECT_EQ(ClockError(cs, "lidar", 1'500'000'000), 500'000'000 + 50'000);
  EXPECT_EQ(ClockError(cs, "imu", 1'500'000'000), 0);  // not a target
  EXPECT_EQ(ClockError(cs, "lidar", 2'000'000'000), 0);
}

}  // namespace
}  // namespace sylva::sim
