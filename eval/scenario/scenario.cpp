#include "eval/scenario/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "eval/config/yaml_config.hpp"
#include "eval/config/yaml_document.hpp"
#include "scenes/generator.hpp"

namespace sylva::eval {
namespace {

const std::vector<std::string> kLayouts = {"random", "rows"};

template <class V>
void VisitStand(V& v, scenes::StandConfig& c) {
  v("stems_per_ha", c.stems_per_ha);
  v.List("species", &c.species, [](auto& s, scenes::SpeciesShare& share) {
    s.Choice("species", share.species, scenes::SpeciesNames());
    s("fraction", share.fraction);
  });
  v("dbh_mean_cm", c.dbh_mean_cm);
  v("dbh_sd_cm", c.dbh_sd_cm);
  v("dbh_min_cm", c.dbh_min_cm);
  v("dbh_max_cm", c.dbh_max_cm);
  v("dead_fraction", c.dead_fraction);
  std::string layout = kLayouts[static_cast<int>(c.layout)];
  v.Choice("layout", layout, kLayouts);
  c.layout = layout == "rows" ? scenes::Layout::kRows : scenes::Layout::kRandom;
  v("min_spacing_m", c.min_spacing_m);
  v("row_spacing_m", c.row_spacing_m);
  v("tree_spacing_m", c.tree_spacing_m);
  v("row_jitter_m", c.row_jitter_m);
  v("row_angle_deg", c.row_angle_deg);
  v("missing_fraction", c.missing_fraction);
  v("stand_fraction", c.stand_fraction);
  v("shrubs_per_ha", c.shrubs_per_ha);
  v("grass_tufts_per_ha", c.grass_tufts_per_ha);
  v("logs_per_ha", c.logs_per_ha);
  v("rocks_per_ha", c.rocks_per_ha);
  v("open_grass_tufts_per_ha", c.open_grass_tufts_per_ha);
  v("shrub_height_max_m", c.shrub_height_max_m);
  v("ground_material", c.ground_material);
  v("slope_pct", c.slope_pct);
  v("relief_m", c.relief_m);
  v("relief_wavelength_m", c.relief_wavelength_m);
  v("terrain_resolution_m", c.terrain_resolution_m);
}

template <class V>
void VisitScene(V& v, SceneSource& s) {
  v.Choice("stand", s.stand, scenes::StandTypes());
  v("size_m", s.size_m);
  v("file", s.file);
  if constexpr (V::kReading)
    s.params = scenes::StandPreset(s.stand);  // overrides apply to the preset
  v.Section("params", [&](auto& p) { VisitStand(p, s.params); });
}

template <class V>
void VisitFlight(V& v, sim::FlightPlanConfig& f, sim::ControllerGains& g) {
  v.Choice("plan", f.plan, {"lawnmower", "loop", "waypoints"});
  v.Section("lawnmower", [&](auto& s) {
    s("altitude_m", f.lawnmower.altitude_m);
    s("speed_mps", f.lawnmower.speed_mps);
    s("line_spacing_m", f.lawnmower.line_spacing_m);
    s("margin_m", f.lawnmower.margin_m);
    s("heading_deg", f.lawnmower.heading_deg);
    s("area", f.lawnmower.area);
  });
  v.Section("loop", [&](auto& s) {
    s("height_m", f.loop.height_m);
    s("speed_mps", f.loop.speed_mps);
    s("length_m", f.loop.length_m);
    s("centre", f.loop.centre);
    s("waypoints", f.loop.waypoints);
    s("grid_m", f.loop.grid_m);
  });
  v.Section("waypoints", [&](auto& s) {
    s("speed_mps", f.waypoints.speed_mps);
    s("points", f.waypoints.points);
    s("z_above_ground", f.waypoints.z_above_ground);
    s("closed", f.waypoints.closed);
  });
  v("max_accel_mps2", f.max_accel_mps2);
  v("max_lateral_accel_mps2", f.max_lateral_accel_mps2);
  v("corner_radius_m", f.corner_radius_m);
  v("hover_s", f.hover_s);
  v("clearance_m", f.clearance_m);
  v.Section("controller", [&](auto& s) {
    s("kp_pos", g.kp_pos);
    s("kd_pos", g.kd_pos);
    s("ki_pos", g.ki_pos);
    s("k_att", g.k_att);
    s("k_rate", g.k_rate);
  });
}

template <class V>
void VisitUav(V& v, sim::UavConfig& u) {
  v("mass_kg", u.mass_kg);
  v("inertia_kgm2", u.inertia_kgm2);
  v("max_thrust_to_weight", u.max_thrust_to_weight);
  v("max_tilt_deg", u.max_tilt_deg);
  v("max_speed_mps", u.max_speed_mps);
  v("drag_linear", u.drag_linear);
  v("drag_quadratic", u.drag_quadratic);
  v("thrust_time_constant_s", u.thrust_time_constant_s);
  v("max_torque_nm", u.max_torque_nm);
  v("radius_m", u.radius_m);
}

template <class V>
void VisitAxis(V& v, sim::ImuAxisNoise& a) {
  v("noise_density", a.noise_density);
  v("random_walk", a.random_walk);
  v("turn_on_sigma", a.turn_on_sigma);
  v("scale_sigma_ppm", a.scale_sigma_ppm);
  v("misalignment_sigma_rad", a.misalignment_sigma_rad);
  v("saturation", a.saturation);
}

template <class V>
void VisitLidar(V& v, sim::SensorsConfig& s) {
  sim::LidarConfig& l = s.lidar;
  v("rotation_hz", l.rotation_hz);
  v("min_range_m", l.min_range_m);
  v("max_range_m", l.max_range_m);
  v("range_sigma_m", l.range_sigma_m);
  v("intensity_half_range_m", l.intensity_half_range_m);
  v("dropout_strength_scale", l.dropout_strength_scale);
  v("dual_return", l.dual_return);
  v("divergence_mrad", l.divergence_mrad);
  v("position_m", s.lidar_position_m);
  v("rpy_deg", s.lidar_rpy_deg);
}

template <class V>
void VisitGnss(V& v, sim::SensorsConfig& s) {
  sim::GnssConfig& g = s.gnss;
  v("rate_hz", g.rate_hz);
  v("origin_lat_deg", g.origin_lat_deg);
  v("origin_lon_deg", g.origin_lon_deg);
  v("origin_alt_m", g.origin_alt_m);
  v("geoid_separation_m", g.geoid_separation_m);
  v("start_utc", s.gnss_start_utc);
  v("satellites", g.satellites);
  v("elevation_mask_deg", g.elevation_mask_deg);
  v("uere_m", g.uere_m);
  v("foliage_uere_factor", g.foliage_uere_factor);
  v("error_time_constant_s", g.error_time_constant_s);
  v("multipath_bias_m", g.multipath_bias_m);
  v("multipath_time_constant_s", g.multipath_time_constant_s);
  v("pps_jitter_s", g.pps_jitter_s);
  v("antenna_in_body", g.antenna_in_body);
}

template <class V>
void VisitCamera(V& v, sim::CameraConfig& c) {
  v("width", c.width);
  v("height", c.height);
  v("focal_mm", c.focal_mm);
  v("sensor_width_mm", c.sensor_width_mm);
  v("near_m", c.near_m);
  v("max_distance_m", c.max_distance_m);
  v("lod_pixel_error", c.lod_pixel_error);
  v("distortion", c.distortion);
  v("exposure", c.exposure);
  v("exposure_time_s", c.exposure_time_s);
  v("motion_blur_samples", c.motion_blur_samples);
  v("rolling_shutter_s", c.rolling_shutter_s);
  v("rolling_shutter_bands", c.rolling_shutter_bands);
  v("gain", c.gain);
  v("shot_noise", c.shot_noise);
  v("read_noise_dn", c.read_noise_dn);
}

template <class V>
void VisitCameras(V& v, sim::CamerasConfig& c) {
  v("enabled", c.enabled);
  v("stereo_rate_hz", c.stereo_rate_hz);
  v("baseline_m", c.baseline_m);
  v("multispectral_rate_hz", c.multispectral_rate_hz);
  v.Section("stereo", [&](auto& x) { VisitCamera(x, c.stereo); });
  v.Section("multispectral", [&](auto& x) { VisitCamera(x, c.multispectral); });
}

template <class V>
void VisitClocks(V& v, sim::SensorsConfig& s) {
  const std::pair<const char*, sim::ClockConfig*> clocks[] = {{"lidar", &s.lidar_clock},
                                                              {"imu", &s.imu_clock},
                                                              {"gnss", &s.gnss_clock},
                                                              {"nuc", &s.nuc_clock},
                                                              {"jetson", &s.jetson_clock}};
  for (const auto& [name, clock] : clocks) {
    v.Section(name, [&](auto& y) {
      y("offset_s", clock->offset_s);
      y("drift_ppm", clock->drift_ppm);
      y("jitter_s", clock->jitter_s);
      y("steps", clock->steps);
    });
  }
}

template <class V>
void VisitSensors(V& v, sim::SensorsConfig& s) {
  v.Section("lidar", [&](auto& x) { VisitLidar(x, s); });
  v.Section("imu", [&](auto& x) {
    x("rate_hz", s.imu.rate_hz);
    x.Section("accel", [&](auto& y) { VisitAxis(y, s.imu.accel); });
    x.Section("gyro", [&](auto& y) { VisitAxis(y, s.imu.gyro); });
    x("vibration_hz", s.imu.vibration_hz);
    x("vibration_accel_mps2", s.imu.vibration_accel_mps2);
    x("vibration_gyro_radps", s.imu.vibration_gyro_radps);
  });
  v.Section("gnss", [&](auto& x) { VisitGnss(x, s); });
  v.Section("cameras", [&](auto& x) { VisitCameras(x, s.cameras); });
  v.Section("sync_board", [&](auto& x) {
    x("nmea_delay_s", s.sync_board.nmea_delay_s);
    x("baud", s.sync_board.baud);
  });
  v.Section("clocks", [&](auto& x) { VisitClocks(x, s); });
}

// "YYYY-MM-DDThh:mm:ss[.s]Z" -> UtcTime; false when malformed.
bool ParseUtc(const std::string& text, sim::UtcTime* t) {
  int n = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lfZ%n", &t->year, &t->month, &t->day,
                  &t->hour, &t->minute, &t->second, &n) != 6 ||
      n != static_cast<int>(text.size()))
    return false;
  return t->year >= 1980 && t->year <= 2100 && t->month >= 1 && t->month <= 12 && t->day >= 1 &&
         t->day <= 31 && t->hour >= 0 && t->hour < 24 && t->minute >= 0 && t->minute < 60 &&
         t->second >= 0 && t->second < 60;
}

template <class V>
void VisitKernel(V& v, graph::Kernel& kernel, double& kernel_scale) {
  std::string name = graph::KernelName(kernel);
  v.Choice("kernel", name, {"none", "huber", "cauchy"});
  graph::ParseKernel(name, &kernel);
  v("kernel_scale", kernel_scale);
}

template <class V>
void VisitSystem(V& v, SystemConfig& c) {
  v("enabled", c.enabled);
  lio::OdometryConfig& f = c.stack.front_end;
  graph::BackendConfig& b = c.stack.back_end;
  v.Section("front_end", [&](auto& x) {
    x("keyframe_m", f.keyframe_m);
    x("keyframe_rad", f.keyframe_rad);
    x("local_map_keyframes", f.local_map_keyframes);
    x("edge_leaf_m", f.edge_leaf_m);
    x("plane_leaf_m", f.plane_leaf_m);
    x("use_accelerometer", f.use_accelerometer);
    x("degenerate_eigenvalue", f.degenerate_eigenvalue);
    x("max_iterations", f.max_iterations);
    x("edge_threshold", f.edge_threshold);
    x("plane_threshold", f.plane_threshold);
    x("max_edges_per_subregion", f.max_edges_per_subregion);
    x("max_planes_per_subregion", f.max_planes_per_subregion);
    x("all_plane_points", f.all_plane_points);
    std::string anchor =
        f.residual_anchor == lio::ResidualAnchor::kNearest ? "nearest" : "centroid";
    x.Choice("residual_anchor", anchor, {"nearest", "centroid"});
    f.residual_anchor =
        anchor == "nearest" ? lio::ResidualAnchor::kNearest : lio::ResidualAnchor::kCentroid;
  });
  v.Section("back_end", [&](auto& x) {
    x("enabled", b.enabled);
    x("window_keyframes", b.window_keyframes);
    x("window_iterations", b.window_iterations);
    x("global_iterations", b.global_iterations);
  });
  v.Section("odometry_factors", [&](auto& x) {
    x("sigma_rad", b.odometry_factors.sigma_rad);
    x("sigma_m", b.odometry_factors.sigma_m);
    x("degenerate_scale", b.odometry_factors.degenerate_scale);
    x("from_registration", b.odometry_factors.from_registration);
    x("residual_sigma_m", b.odometry_factors.residual_sigma_m);
    VisitKernel(x, b.odometry_factors.kernel, b.odometry_factors.kernel_scale);
  });
  v.Section("imu_factors", [&](auto& x) {
    x("enabled", b.imu_factors.enabled);
    x("min_sigma_rad", b.imu_factors.min_sigma_rad);
    x("min_sigma_v", b.imu_factors.min_sigma_v);
    x("min_sigma_m", b.imu_factors.min_sigma_m);
  });
  v.Section("gps", [&](auto& x) {
    x("enabled", b.gps.enabled);
    x("always", b.gps.always);
    x("max_sigma_m", b.gps.max_sigma_m);
    x("min_sigma_m", b.gps.min_sigma_m);
    x("align_spread_m", b.gps.align_spread_m);
    x("global_every", b.gps.global_every);
    x("antenna_in_body", b.gps.antenna_in_body);
    VisitKernel(x, b.gps.kernel, b.gps.kernel_scale);
  });
  v.Section("loop_closure", [&](auto& x) {
    x("enabled", b.loop_closure.enabled);
    x("search_radius_m", b.loop_closure.search_radius_m);
    x("min_age_s", b.loop_closure.min_age_s);
    x("neighbours", b.loop_closure.neighbours);
    x("fitness_m2", b.loop_closure.fitness_m2);
    x("interval_s", b.loop_closure.interval_s);
    x("max_correction_m", b.loop_closure.max_correction_m);
    x("sigma_m", b.loop_closure.sigma_m);
    x("sigma_rad", b.loop_closure.sigma_rad);
    VisitKernel(x, b.loop_closure.kernel, b.loop_closure.kernel_scale);
  });
}

template <class V>
void VisitScenario(V& v, Scenario& s) {
  v("name", s.name);
  v("seed", s.seed);
  v("duration_s", s.duration_s);
  v.Section("scene", [&](auto& x) { VisitScene(x, s.scene); });
  v.Section("flight", [&](auto& x) { VisitFlight(x, s.flight, s.controller); });
  v.Section("uav", [&](auto& x) { VisitUav(x, s.uav); });
  v.Section("payload", [&](auto& x) { x("mount_pitch_deg", s.payload.mount_pitch_deg); });
  v.Section("sim", [&](auto& x) { VisitSensors(x, s.sensors); });
  v.List("perturb", &s.perturb, [](auto& x, sim::Perturbation& p) {
    std::string type = p.type();
    x.Choice("type", type, sim::PerturbationTypes());
    if constexpr (std::decay_t<decltype(x)>::kReading) sim::MakePerturbationKind(type, &p.kind);
    x("sensors", p.sensors);
    x("start_s", p.start_s);
    x("end_s", p.end_s);
    std::visit([&](auto& kind) { sim::perturb::Visit(x, kind); }, p.kind);
  });
  v.Section("system", [&](auto& x) { VisitSystem(x, s.system); });
  v.Section("output", [&](auto& x) { x("gt_rate_hz", s.output.gt_rate_hz); });
}

// "field.sub: rule" from a module's Validate() -> ConfigError at prefix.field.sub.
void Check(const ConfigSource& src, const std::string& prefix, const std::string& error) {
  if (error.empty()) return;
  const auto colon = error.find(':');
  std::string field = colon == std::string::npos ? "" : error.substr(0, colon);
  if (const auto comma = field.find(','); comma != std::string::npos)
    field = field.substr(0, comma);
  const std::string rule = colon == std::string::npos ? error : error.substr(colon + 2);
  src.Fail(field.empty() ? prefix : prefix + "." + field, rule);
}

void Validate(const Scenario& s, const ConfigSource& src) {
  Check(src, "system", s.system.stack.Validate());  // the stack checks its own settings
  if (s.name.empty() || s.name.find('/') != std::string::npos)
    src.Fail("name", "must be a non-empty name without '/'");
  if (!(s.duration_s >= 0 && s.duration_s <= 36000))
    src.Fail("duration_s", "must be in [0, 36000] (0: whole plan)");
  for (int i = 0; i < 2; ++i) {
    if (!(s.scene.size_m[i] >= 10 && s.scene.size_m[i] <= 1000))
      src.Fail("scene.size_m", "each side must be in [10, 1000] m");
  }
  // The cameras' render model takes ~0.3 GB per hectare: keep a run within this machine's memory.
  if (s.scene.size_m[0] * s.scene.size_m[1] > 25e4)
    src.Fail("scene.size_m", "the area is limited to 25 ha (e.g. 500 x 500 m)");
  const auto& l = s.flight.loop;
  if (std::abs(l.centre.x()) > s.scene.size_m[0] / 2 ||
      std::abs(l.centre.y()) > s.scene.size_m[1] / 2)
    src.Fail("flight.loop.centre", "must lie inside the forest");
  Check(src, "scene.params", scenes::ValidateStand(s.scene.params));
  Check(src, "flight", sim::ValidatePlan(s.flight));
  Check(src, "flight.controller", s.controller.Validate());
  Check(src, "uav", s.uav.Validate());
  if (!(s.payload.mount_pitch_deg >= -90 && s.payload.mount_pitch_deg <= 90))
    src.Fail("payload.mount_pitch_deg", "must be in [-90, 90] (0 level, 90 nadir)");
  Check(src, "sim.lidar", s.sensors.lidar.Validate());
  Check(src, "sim.imu", s.sensors.imu.Validate());
  Check(src, "sim.gnss", s.sensors.gnss.Validate());
  const std::pair<const char*, const sim::ClockConfig*> clocks[] = {
      {"lidar", &s.sensors.lidar_clock},
      {"imu", &s.sensors.imu_clock},
      {"gnss", &s.sensors.gnss_clock},
      {"nuc", &s.sensors.nuc_clock},
      {"jetson", &s.sensors.jetson_clock}};
  for (const auto& [name, clock] : clocks)
    Check(src, std::string("sim.clocks.") + name, clock->Validate());
  Check(src, "sim.sync_board", s.sensors.sync_board.Validate());
  Check(src, "sim.cameras.stereo", s.sensors.cameras.stereo.Validate());
  Check(src, "sim.cameras.multispectral", s.sensors.cameras.multispectral.Validate());
  const auto& cams = s.sensors.cameras;
  if (!(cams.stereo_rate_hz > 0 && cams.stereo_rate_hz <= 60))
    src.Fail("sim.cameras.stereo_rate_hz", "must be in (0, 60]");
  if (!(cams.multispectral_rate_hz > 0 && cams.multispectral_rate_hz <= 60))
    src.Fail("sim.cameras.multispectral_rate_hz", "must be in (0, 60]");
  if (!(cams.baseline_m > 0 && cams.baseline_m <= 2))
    src.Fail("sim.cameras.baseline_m", "must be in (0, 2]");
  for (std::size_t i = 0; i < s.perturb.size(); ++i)
    Check(src, "perturb[" + std::to_string(i) + "]", s.perturb[i].Validate());
  sim::UtcTime utc;
  if (!ParseUtc(s.sensors.gnss_start_utc, &utc))
    src.Fail("sim.gnss.start_utc", "expected YYYY-MM-DDThh:mm:ssZ (UTC)");
  if (!(s.output.gt_rate_hz > 0 && s.output.gt_rate_hz <= 1000))
    src.Fail("output.gt_rate_hz", "must be in (0, 1000]");
  const double stride = 1000.0 / s.output.gt_rate_hz;  // truth is sampled at 1 kHz
  if (std::abs(stride - std::round(stride)) > 1e-9)
    src.Fail("output.gt_rate_hz", "must divide 1000 Hz (1000, 500, 250, 200, 100, 50, ...)");
}

Scenario FromNode(YAML::Node root, const std::string& source_name,
                  const std::vector<std::string>& overrides, const std::string& default_name = "") {
  ConfigSource src(source_name);
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap())
    throw ConfigError(source_name +
                      ": a scenario is a map of keys (name, seed, scene, flight, ...)");
  for (const auto& o : overrides) ApplyOverride(o, &root, &src, {"perturb"});
  Scenario s;
  if (!default_name.empty() && !root["name"]) s.name = default_name;
  YamlIn in(root, "", &src);
  VisitScenario(in, s);
  in.Finish();
  Validate(s, src);
  ParseUtc(s.sensors.gnss_start_utc, &s.sensors.gnss.start_utc);
  s.sensors.lidar.T_body_lidar = sim::LidarMount(s.sensors);
  if (!s.scene.file.empty() && std::filesystem::path(s.scene.file).is_relative() &&
      source_name.find('/') != std::string::npos && !std::filesystem::exists(s.scene.file)) {
    // A scene file is looked up next to the scenario when it is not found as given.
    s.scene.file = (std::filesystem::path(source_name).parent_path() / s.scene.file).string();
  }
  return s;
}

}  // namespace

Scenario DefaultScenario(const std::vector<std::string>& overrides) {
  return FromNode(YAML::Node(YAML::NodeType::Map), "(built-in default scenario)", overrides);
}

Scenario ParseScenario(const std::string& text, const std::string& source_name,
                       const std::vector<std::string>& overrides, const std::string& default_name) {
  return FromNode(YamlDocument::Parse(text, source_name).root(), source_name, overrides,
                  default_name);
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return FromNode(YamlDocument::Load(path, "scenario file").root(), path, overrides,
                  std::filesystem::path(path).stem().string());
}

std::string ScenarioToYaml(const Scenario& scenario) {
  Scenario copy = scenario;
  YAML::Emitter e;
  e << YAML::BeginMap;
  YamlOut out(&e);
  VisitScenario(out, copy);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace sylva::eval
