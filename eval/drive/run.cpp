#include "eval/drive/run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "eval/drive/progress.hpp"
#include "eval/metrics/tum.hpp"
#include "scenes/topdown.hpp"
#include "sim/payload/payload.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

class RunLog {
 public:
  RunLog(const std::string& path, std::FILE* echo) : out_(path), echo_(echo) {
    if (!out_) throw std::runtime_error("cannot write " + path);
  }
  void Line(const std::string& s) {
    out_ << s << "\n";
    out_.flush();
    if (echo_) std::fprintf(echo_, "%s\n", s.c_str());
  }

 private:
  std::ofstream out_;
  std::FILE* echo_;
};

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << text;
}

nlohmann::json SummaryJson(const Scenario& s, const RunSummary& r) {
  const auto& f = r.flight;
  return {
      {"scenario", s.name},
      {"seed", s.seed},
      {"stage_seconds", r.stage_seconds},
      {"forest", {{"trees", r.trees}, {"objects", r.objects}, {"parts", r.parts}}},
      {"plan",
       {{"type", s.flight.plan}, {"length_m", r.plan_length_m}, {"duration_s", r.plan_duration_s}}},
      {"flight",
       {{"steps", f.steps},
        {"sim_seconds", f.sim_seconds},
        {"wall_seconds", f.wall_seconds},
        {"realtime_factor", f.realtime_factor},
        {"tracking_rms_m", f.tracking_rms_m},
        {"tracking_max_m", f.tracking_max_m},
        {"tilt_limited_steps", f.tilt_limited_steps},
        {"thrust_limited_steps", f.thrust_limited_steps},
        {"proximity_violations", f.proximity_violations},
        {"first_violation", f.first_violation},
        {"non_finite_states", f.non_finite_states},
        {"diverged", f.diverged},
        {"divergence", f.divergence}}}};
}

}  // namespace

namespace {

// The forest, world, plan and flight, each stage's line in the run log as it ends.
FlownScenario FlyLogged(const Scenario& s, RunLog* log, std::FILE* log_out, RunSummary* r) {
  std::optional<Progress> bar;  // from the flight's start
  double duration = 0;
  FlightStages stages;
  stages.progress = [&](double f) {
    bar->Update(f, fmt::format("{:.0f}/{:.0f} s", f * duration, duration));
  };
  stages.after_stage = [&](const std::string& stage, double seconds, const scenes::Forest& forest,
                           const FlownScenario& so_far) {
    if (stage == "scene") {
      r->trees = forest.trees.size(), r->objects = forest.objects.size(),
      r->parts = forest.PartCount();
      log->Line(fmt::format("scene    {:7.2f} s  {} {:g} x {:g} m: {} trees, {} objects, {} parts",
                            seconds, forest.stand, forest.size_x, forest.size_y, r->trees,
                            r->objects, r->parts));
    } else if (stage == "world") {
      const auto& ws = so_far.world->build_stats();
      log->Line(
          fmt::format("world    {:7.2f} s  Embree {:.2f} s ({} primitives, {} terrain triangles), "
                      "MuJoCo physics {:.3f} s",
                      seconds, ws.embree_seconds, ws.primitives, ws.terrain_triangles,
                      ws.physics_model_seconds));
    } else if (stage == "plan") {
      const sim::ReferenceTrajectory& ref = so_far.reference;
      r->plan_length_m = ref.length_m(), r->plan_duration_s = ref.duration_s();
      duration = s.duration_s > 0 ? std::min(s.duration_s, ref.duration_s()) : ref.duration_s();
      log->Line(
          fmt::format("plan     {:7.2f} s  {}: {:.0f} m, {:.1f} s of flight, clear of every "
                      "surface by {:.2f} m",
                      seconds, s.flight.plan, ref.length_m(), ref.duration_s(),
                      s.uav.radius_m + s.flight.clearance_m));
      bar.emplace("flight", log_out);
    }
  };
  // No render model: a run has no cameras (the stack is LiDAR-inertial; `sylva export` renders
  // them).
  FlownScenario flown = FlyScenario(s, false, stages);
  for (const auto& [stage, seconds] : flown.stage_seconds) r->stage_seconds[stage] = seconds;
  r->flight = flown.flight.stats;
  bar->Done();
  const auto& fs_ = flown.flight.stats;
  log->Line(
      fmt::format("flight   {:7.2f} s  {:.1f} s simulated at 1 kHz, {:.0f}x real time; tracking "
                  "RMS {:.3f} m, max {:.3f} m",
                  r->stage_seconds["flight"], fs_.sim_seconds, fs_.realtime_factor,
                  fs_.tracking_rms_m, fs_.tracking_max_m));
  if (fs_.proximity_violations)
    log->Line("warning: UAV came closer than its radius to a surface " +
              std::to_string(fs_.proximity_violations) + " times; first " + fs_.first_violation);
  if (fs_.diverged) log->Line("warning: the flight diverged and stopped, " + fs_.divergence);
  if (fs_.tilt_limited_steps || fs_.thrust_limited_steps)
    log->Line(fmt::format("note: tilt limit active {} steps, thrust limit {} steps",
                          fs_.tilt_limited_steps, fs_.thrust_limited_steps));
  return flown;
}

// The stack in lockstep with the payload: scans simulated a few at a time (two threads), the
// IMU and GNSS up to each scan's end delivered first, as the sensors would; its outputs written
// into `out_dir` and scored against `gt`.
SlamSummary RunStack(const Scenario& s, const FlownScenario& flown, const std::vector<TumPose>& gt,
                     const std::string& out_dir, std::FILE* log_out) {
  sim::Payload payload(s.sensors, s.perturb, s.seed, *flown.world, flown.flight.truth);
  const std::vector<msgs::ImuSample> imu = payload.Imu();
  graph::StackConfig config = s.system.stack;
  config.front_end.scan_duration_s = 1.0 / s.sensors.lidar.rotation_hz;
  // The receiver's fixes, when the stack uses them.
  std::vector<msgs::GnssFix> gnss;
  if (config.back_end.enabled && config.back_end.gps.enabled) gnss = payload.GnssFixes();
  SlamRecorder stack(s.sensors.lidar.T_body_lidar, config);
  std::size_t next_imu = 0, next_gnss = 0;
  Progress sbar("stack", log_out);
  const int scans = payload.scan_count();
  for (int first = 0; first < scans; first += 8) {
    for (const sim::PayloadScan& p : payload.Scans(first, 8, 2)) {
      if (p.dropped) continue;
      stack.AddScanInOrder(p.frame.scan, config.front_end.scan_duration_s, imu, &next_imu, gnss,
                           &next_gnss);
    }
    sbar.Update(static_cast<double>(std::min(first + 8, scans)) / scans,
                fmt::format("scan {}/{}", std::min(first + 8, scans), scans));
  }
  sbar.Done();
  return stack.Finish(out_dir, &gt);
}

}  // namespace

RunSummary RunScenario(const Scenario& s, const std::string& out_dir, std::FILE* log_out) {
  fs::create_directories(out_dir);
  const fs::path dir(out_dir);
  WriteText(dir / "scenario.yaml", ScenarioToYaml(s));
  RunLog log((dir / "run.log").string(), log_out);
  RunSummary r;
  log.Line(fmt::format("sylva run: scenario '{}', seed {}, into {}", s.name, s.seed, out_dir));
  const FlownScenario flown = FlyLogged(s, &log, log_out, &r);
  const sim::World& world = *flown.world;
  const sim::Trajectory& truth = flown.flight.truth;

  const std::vector<TumPose> gt = TruthPoses(truth, GtStride(s));
  if (s.system.enabled && !truth.empty()) {
    const auto t0 = Clock::now();
    r.slam = RunStack(s, flown, gt, out_dir, log_out);
    r.stack_ran = true;
    r.stage_seconds["stack"] = Since(t0);
    log.Line(fmt::format(
        "stack    {:7.2f} s  {} scans, {} keyframes; ATE {:.3f} m / {:.2f} deg (scans {:.3f} m), "
        "drift {:.2f} %; latency median {:.1f} ms, "
        "p95 {:.1f} ms; {:.1f}x real time; {} degenerate; {} loop closures, {} GPS factors{}",
        r.stage_seconds["stack"], r.slam.scans, r.slam.keyframes, r.slam.ate_rmse_m,
        r.slam.ate_rot_rmse_deg, r.slam.scan_ate_rmse_m, r.slam.rpe_trans_pct,
        r.slam.latency_ms_median, r.slam.latency_ms_p95, r.slam.realtime_factor, r.slam.degenerate,
        r.slam.back_end.loop_closures, r.slam.back_end.gps_factors,
        r.slam.diverged ? "; DIVERGED" : ""));
  }

  const auto t0 = Clock::now();
  WriteTum(gt, (dir / "gt.tum").string());
  scenes::TopdownOptions opt;
  for (std::size_t i = 0; i < truth.size(); i += 100) opt.path.push_back(truth[i].p_world_body);
  if (!truth.empty()) opt.path.push_back(truth.back().p_world_body);
  opt.title =
      fmt::format("{}: {} over {} {:g} x {:g} m, seed {}", s.name, s.flight.plan,
                  world.forest().stand, world.forest().size_x, world.forest().size_y, s.seed);
  scenes::WriteTopdownPng(world.forest(), opt, (dir / "topdown.png").string());
  r.stage_seconds["write"] = Since(t0);
  log.Line(fmt::format("write    {:7.2f} s  gt.tum ({:g} Hz), topdown.png",
                       r.stage_seconds["write"], s.output.gt_rate_hz));
  WriteText(dir / "run.json", SummaryJson(s, r).dump(2) + "\n");
  return r;
}

}  // namespace sylva::eval
