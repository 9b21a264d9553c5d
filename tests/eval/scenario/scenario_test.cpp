#include "eval/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "eval/config/config_error.hpp"

namespace sylva::eval {
namespace {

struct BadCase {
  const char* yaml;
  std::vector<std::string> overrides;
  const char* expected;  // the whole message must contain this
};

std::string ErrorOf(const BadCase& c) {
  try {
    ParseScenario(c.yaml, "bad.yaml", c.overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// Every bad scenario gives one message naming the file, the line and the key.
TEST(Scenario, BadFilesGiveTheirExpectedErrors) {
  const std::vector<BadCase> cases = {
      {"seed: 1\nfoo: 2\n", {}, "bad.yaml:2: foo: unknown key"},
      {"seed: abc\n", {}, "bad.yaml:1: seed: expected a non-negative integer, got 'abc'"},
      {"seed: -3\n", {}, "bad.yaml:1: seed: expected a non-negative integer"},
      {"seed:\n", {}, "bad.yaml:1: seed: has no value"},
      {"flight:\n  lawnmower:\n    altitude_m: -5\n",
       {},
       "bad.yaml:3: flight.lawnmower.altitude_m: must be in [1, 500]"},
      {"flight:\n  lawnmower:\n    speed_mps: fast\n",
       {},
       "bad.yaml:3: flight.lawnmower.speed_mps: expected a number, got 'fast'"},
      {"scene:\n  stand: jungle\n",
       {},
       "bad.yaml:2: scene.stand: expected one of pine_plantation, mixed_broadleaf"},
      {"uav:\n  mass: 3\n", {}, "bad.yaml:2: uav.mass: unknown key (known here:"},
      {"scene:\n  size_m: [100]\n", {}, "bad.yaml:2: scene.size_m: expected a list of 2 numbers"},
      {"scene:\n  size_m: [5, 100]\n",
       {},
       "bad.yaml:2: scene.size_m: each side must be in [10, 1000] m"},
      {"flight: 3\n", {}, "bad.yaml:1: flight: expected a map of keys"},
      {"system:\n  loop_closure:\n    kernel: tukey\n",
       {},
       "bad.yaml:3: system.loop_closure.kernel: expected one of none, huber, cauchy"},
      {"system:\n  back_end:\n    window_keyframes: 1\n",
       {},
       "bad.yaml:3: system.back_end.window_keyframes: must be at least 2"},
      {"system:\n  gps:\n    min_sigma_m: -1\n",
       {},
       "bad.yaml:3: system.gps.min_sigma_m: must be a positive number"},
      {"system:\n  imu_factors:\n    min_sigma_rad: 0\n",
       {},
       "bad.yaml:3: system.imu_factors.min_sigma_rad: must be a positive number"},
      {"system:\n  front_end:\n    max_edges_per_subregion: -1\n",
       {},
       "bad.yaml:3: system.front_end.max_edges_per_subregion: must be in [0, 1000]"},
      {"system:\n  front_end:\n    degenerate_eigenvalue: 0\n",
       {},
       "bad.yaml:3: system.front_end.degenerate_eigenvalue: must be a positive number"},
      {"system:\n  loop_closure:\n    sigma_m: 0\n",
       {},
       "bad.yaml:3: system.loop_closure.sigma_m: must be a positive number"},
      {"",
       {"system.odometry_factors.degenerate_scale=0.5"},
       "--set system.odometry_factors.degenerate_scale=0.5: "
       "system.odometry_factors.degenerate_scale: must be at least 1"},
      {"", {"perturb.7.ratio=0.1"}, "--set perturb.7.ratio=0.1: 'perturb' has 0 items, no item 7"},
      {"flight:\n  plan: spiral\n",
       {},
       "bad.yaml:2: flight.plan: expected one of lawnmower, loop, waypoints, got 'spiral'"},
      {"scene:\n  params:\n    dbh_mean_cm: 500\n",
       {},
       "bad.yaml:3: scene.params.dbh_mean_cm: must be in [dbh_min_cm, dbh_max_cm]"},
      {"scene:\n  params:\n    species:\n      - {species: baobab, fraction: 1}\n",
       {},
       "bad.yaml:4: scene.params.species[0].species: expected one of maritime_pine"},
      {"scene:\n  params:\n    layout: spiral\n",
       {},
       "bad.yaml:3: scene.params.layout: expected one of random, rows"},
      {"payload:\n  mount_pitch_deg: 120\n",
       {},
       "bad.yaml:2: payload.mount_pitch_deg: must be in [-90, 90]"},
      {"output:\n  gt_rate_hz: 0\n", {}, "bad.yaml:2: output.gt_rate_hz: must be in (0, 1000]"},
      {"uav:\n  max_thrust_to_weight: 1.0\n",
       {},
       "bad.yaml:2: uav.max_thrust_to_weight: must be in (1.05, 10]"},
      {"flight:\n  controller:\n    kp_pos: 0\n", {}, "bad.yaml:3: flight.controller.kp_pos:"},
      {"flight:\n  waypoints:\n    points: [[1, 2]]\n",
       {},
       "bad.yaml:3: flight.waypoints.points: expected a list of 3 numbers"},
      {"flight:\n  plan: waypoints\n",
       {},
       "bad.yaml:1: flight.waypoints.points: needs at least two points"},
      {"seed: [1, 2\n", {}, "bad.yaml:2: not valid YAML"},
      {"- a\n- b\n", {}, "bad.yaml: a scenario is a map of keys"},
      {"duration_s: -1\n", {}, "bad.yaml:1: duration_s: must be in [0, 36000]"},
      {"seed: 1\nseed: 2\n", {}, "bad.yaml:2: seed: duplicate key"},
      {"sim:\n  lidar:\n    rotation_hz: 40\n",
       {},
       "bad.yaml:3: sim.lidar.rotation_hz: must be in [5, 20]"},
      {"sim:\n  imu:\n    gyro:\n      noise_density: -1\n",
       {},
       "bad.yaml:4: sim.imu.gyro.noise_density: must be >= 0"},
      {"sim:\n  gnss:\n    start_utc: yesterday\n",
       {},
       "bad.yaml:3: sim.gnss.start_utc: expected YYYY-MM-DDThh:mm:ssZ"},
      {"sim:\n  camera: {}\n", {}, "bad.yaml:2: sim.camera: unknown key"},
      {"perturb:\n  - type: fog\n",
       {},
       "bad.yaml:2: perturb[0].type: expected one of noise, occlusion"},
      {"perturb:\n  - type: occlusion\n    sensors: [imu]\n",
       {},
       "bad.yaml:3: perturb[0].sensors: 'imu' is not a target"},
      {"perturb:\n  - type: noise\n    start_s: 5\n    end_s: 1\n",
       {},
       "bad.yaml:3: perturb[0].start_s: the window"},
      // Each kind takes its own fields only.
      {"perturb:\n  - type: occlusion\n    ratio: 0.1\n",
       {},
       "bad.yaml:3: perturb[0].ratio: unknown key (known here: azimuth_deg, body_m, end_s, "
       "sensors, start_s, type)"},
      {"perturb:\n  - type: low_light\n    scale: 2\n",
       {},
       "bad.yaml:3: perturb[0].scale: low_light multiplies the exposure by (0, 1]"},
      {"perturb:\n  - type: noise\n    scale: 0.5\n",
       {},
       "bad.yaml:3: perturb[0].scale: must be in [1, 100]"},
      // Range noise has one home: the noise perturbation.
      {"sim:\n  lidar:\n    range_noise_pct: 2\n",
       {},
       "bad.yaml:3: sim.lidar.range_noise_pct: unknown key"},
      {"output:\n  gt_rate_hz: 300\n", {}, "bad.yaml:2: output.gt_rate_hz: must divide 1000 Hz"},
      {"scene:\n  size_m: [1000, 1000]\n",
       {},
       "bad.yaml:2: scene.size_m: the area is limited to 25 ha"},
      {"scene:\n  params:\n    stems_per_ha: 5000\n",
       {},
       "bad.yaml:3: scene.params.stems_per_ha: cannot be placed"},
      {"scene:\n  params:\n    tree_spacing_m: 0.1\n",
       {},
       "bad.yaml:3: scene.params.tree_spacing_m: must be in"},
      {"scene:\n  params:\n    logs_per_ha: -1\n",
       {},
       "bad.yaml:3: scene.params.logs_per_ha: must be in"},
      {"flight:\n  loop:\n    centre: [500, 0]\n",
       {},
       "bad.yaml:3: flight.loop.centre: must lie inside the forest"},
      {"uav:\n  drag_quadratic: -1\n", {}, "bad.yaml:2: uav.drag_quadratic: must be in"},
      {"flight:\n  controller:\n    k_rate: 0\n",
       {},
       "bad.yaml:3: flight.controller.k_rate: must be in"},
      // --set overrides are named as such.
      {"",
       {"flight.lawnmower.altitude_m=-5"},
       "--set flight.lawnmower.altitude_m=-5: flight.lawnmower.altitude_m: must be in"},
      {"", {"flight.nonsense=1"}, "--set flight.nonsense=1: flight.nonsense: unknown key"},
      {"", {"seed"}, "--set seed: expected key.path=value"},
      {"", {"seed.x=1"}, "--set seed.x=1: seed: expected a single value, got a map"},
  };
  for (const auto& c : cases) {
    const std::string msg = ErrorOf(c);
    EXPECT_NE(msg.find(c.expected), std::string::npos)
        << "yaml:\n"
        << c.yaml << "\ngot: " << msg << "\nwanted: " << c.expected;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

TEST(Scenario, TheDefaultIsTheOneHectareBroadleafLawnmower) {
  const Scenario s = DefaultScenario();
  EXPECT_EQ(s.scene.stand, "mixed_broadleaf");
  EXPECT_EQ(s.scene.size_m[0] * s.scene.size_m[1], 1e4);
  EXPECT_EQ(s.flight.plan, "lawnmower");
  EXPECT_EQ(s.flight.lawnmower.altitude_m, 30);
  EXPECT_EQ(s.flight.lawnmower.speed_mps, 3);
  EXPECT_EQ(s.flight.lawnmower.line_spacing_m, 20);
  EXPECT_EQ(s.payload.mount_pitch_deg, 30);
}

TEST(Scenario, OverridesReachAnyKeyAndTheStandPresetFollowsTheStand) {
  const Scenario s = DefaultScenario({"scene.stand=pine_plantation", "scene.size_m=[50, 60]",
                                      "flight.loop.centre=[3, 4]", "scene.params.row_spacing_m=5",
                                      "uav.inertia_kgm2=[1, 2, 3]"});
  EXPECT_EQ(s.scene.params.layout, scenes::Layout::kRows);  // the pine preset
  EXPECT_EQ(s.scene.params.row_spacing_m, 5);               // then the override
  EXPECT_EQ(s.scene.size_m[1], 60);
  EXPECT_EQ(s.flight.loop.centre.y(), 4);
  EXPECT_EQ(s.uav.inertia_kgm2.z(), 3);
  // The stack's keys: the ablation switch and a kernel.
  const Scenario p =
      DefaultScenario({"perturb.outliers.ratio=0.2", "perturb.noise.range_noise_pct=3",
                       "perturb.outliers.start_s=5"});
  ASSERT_EQ(p.perturb.size(), 2u);
  EXPECT_EQ(std::string(p.perturb[0].type()), "outliers");
  EXPECT_DOUBLE_EQ(p.perturb[0].As<sim::perturb::Outliers>()->ratio, 0.2);
  EXPECT_DOUBLE_EQ(p.perturb[0].start_s, 5);
  EXPECT_DOUBLE_EQ(p.perturb[1].As<sim::perturb::Noise>()->range_noise_pct, 3);
  EXPECT_EQ(DefaultScenario({"system.front_end.max_edges_per_subregion=0"})
                .system.stack.front_end.max_edges_per_subregion,
            0);
  const Scenario t =
      DefaultScenario({"system.loop_closure.enabled=false", "system.gps.kernel=cauchy"});
  EXPECT_FALSE(t.system.stack.back_end.loop_closure.enabled);
  EXPECT_EQ(t.system.stack.back_end.gps.kernel, graph::Kernel::kCauchy);
  EXPECT_TRUE(t.system.stack.back_end.gps.enabled);
  EXPECT_DOUBLE_EQ(DefaultScenario({"system.imu_factors.min_sigma_rad=0.002"})
                       .system.stack.back_end.imu_factors.min_sigma_rad,
                   0.002);
}

TEST(Scenario, TheResolvedYamlParsesBackToTheSameScenario) {
  const Scenario s =
      DefaultScenario({"scene.stand=sparse_burned", "flight.plan=waypoints",
                       "flight.waypoints.points=[[0, 0, 10], [10, 5, 12.5]]", "seed=42"});
  const std::string yaml = ScenarioToYaml(s);
  const Scenario back = ParseScenario(yaml, "resolved.yaml");
  EXPECT_EQ(ScenarioToYaml(back), yaml);
  EXPECT_EQ(back.seed, 42u);
  EXPECT_EQ(back.scene.params.ground_material, "ash");
  ASSERT_EQ(back.flight.waypoints.points.size(), 2u);
  EXPECT_EQ(back.flight.waypoints.points[1].z(), 12.5);
  EXPECT_NE(yaml.find("stems_per_ha"), std::string::npos);  // every key, defaults included
}

TEST(Scenario, FilesTakeTheirNameFromTheFileAndMissingFilesAreErrors) {
  const auto path = std::filesystem::temp_directory_path() / "sylva_named_scenario.yaml";
  std::ofstream(path) << "seed: 3\n";
  EXPECT_EQ(LoadScenario(path.string()).name, "sylva_named_scenario");
  EXPECT_EQ(LoadScenario(path.string(), {"name=other"}).name, "other");  // an override names it
  std::ofstream(path) << "# name: in a comment\nseed: 3\n";
  EXPECT_EQ(LoadScenario(path.string()).name, "sylva_named_scenario");
  std::filesystem::remove(path);
  EXPECT_THROW(LoadScenario("/nonexistent/x.yaml"), ConfigError);
}

TEST(Scenario, EveryShippedScenarioIsValid) {
  int n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(SYLVA_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

}  // namespace
}  // namespace sylva::eval
