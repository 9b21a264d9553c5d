#include "eval/cli/commands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "eval/config/config_error.hpp"
#include "eval/drive/dataset.hpp"
#include "eval/drive/export.hpp"
#include "eval/drive/run.hpp"
#include "eval/drive/slam_run.hpp"
#include "eval/metrics/trajectory_metrics.hpp"
#include "eval/metrics/tum.hpp"
#include "eval/report/report.hpp"
#include "eval/scenario/scenario.hpp"
#include "eval/study/curves.hpp"
#include "eval/study/gate.hpp"
#include "eval/study/results_db.hpp"
#include "eval/study/slurm.hpp"
#include "eval/study/sweep.hpp"
#include "eval/study/sweep_runner.hpp"
#include "scenes/mjcf.hpp"
#include "scenes/scene_file.hpp"
#include "scenes/topdown.hpp"
#include "system/msgs/time.hpp"

namespace sylva::eval::cli {

void MakeOutputDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw ConfigError("--out " + dir + ": cannot make a folder there (" + ec.message() + ")");
}

namespace {

// A report that cannot be made is a warning: the results it would show are written.
void ReportOrWarn(ReportKind kind, const std::string& dir) {
  const std::string error = WriteReport(kind, dir);
  if (error.empty()) {
    std::printf("report: %s/report/index.html\n", dir.c_str());
  } else {
    std::fprintf(stderr, "sylva: warning: no report: %s\n", error.c_str());
  }
}

}  // namespace

int Run(const RunArgs& a) {
  const Scenario s =
      a.scenario.empty() ? DefaultScenario(a.overrides) : LoadScenario(a.scenario, a.overrides);
  const std::string out = a.out.empty() ? "runs/" + s.name : a.out;
  MakeOutputDir(out);
  const RunSummary r = RunScenario(s, out, a.quiet ? nullptr : stderr);
  std::printf(
      "%s: %.0f m %s flight, %.1f s simulated in %.1f s (%.0fx real time); ground truth in "
      "%s/gt.tum\n",
      s.name.c_str(), r.plan_length_m, s.flight.plan.c_str(), r.flight.sim_seconds,
      r.flight.wall_seconds, r.flight.realtime_factor, out.c_str());
  if (r.stack_ran) {
    std::printf(
        "stack: %d scans, %d keyframes, ATE %.3f m / %.2f deg (SE(3)-aligned), drift %.2f %%, "
        "latency median %.1f ms, "
        "%.1fx real time, %d loop closures, %d GPS factors%s -> %s/metrics.json\n",
        r.slam.scans, r.slam.keyframes, r.slam.ate_rmse_m, r.slam.ate_rot_rmse_deg,
        r.slam.rpe_trans_pct, r.slam.latency_ms_median, r.slam.realtime_factor,
        r.slam.back_end.loop_closures, r.slam.back_end.gps_factors,
        r.slam.diverged ? ", DIVERGED" : "", out.c_str());
  }
  if (a.report) ReportOrWarn(ReportKind::kRun, out);
  return 0;
}

int Export(const ExportArgs& a) {
  const Scenario s =
      a.scenario.empty() ? DefaultScenario(a.overrides) : LoadScenario(a.scenario, a.overrides);
  MakeOutputDir(a.out);
  if (a.threads < 1 || a.threads > 64)
    throw ConfigError("-j " + std::to_string(a.threads) + ": expected 1 to 64 threads");
  const ExportSummary r = ExportDataset(s, a.out, a.quiet ? nullptr : stderr, a.threads);
  std::printf(
      "%s: %.1f s of flight -> %d LiDAR scans (%ld points), %ld IMU samples, %ld GNSS fixes in %s "
      "(%.1f s)\n",
      s.name.c_str(), r.flight_seconds, r.scans, r.points, r.imu_samples, r.gnss_fixes,
      a.out.c_str(), r.seconds);
  if (r.camera_frames > 0) std::printf("cameras: %ld images\n", r.camera_frames);
  const sim::PerturbationStats& p = r.perturbations;
  if (!s.perturb.empty()) {
    std::printf(
        "perturbations: LiDAR %ld points removed, %ld on occluding bodies, %ld outliers added, %ld "
        "scans dropped; "
        "IMU %ld samples dropped\n",
        p.lidar_points_removed, p.lidar_points_occluded, p.lidar_outliers_added,
        p.lidar_scans_dropped, p.imu_samples_dropped);
  }
  return 0;
}

int Scene(const SceneArgs& a) {
  std::smatch m;
  static const std::regex kSize(R"(^\s*([0-9]+(?:\.[0-9]+)?)\s*[xX]\s*([0-9]+(?:\.[0-9]+)?)\s*$)");
  if (!std::regex_match(a.size, m, kSize))
    throw ConfigError("--size " + a.size + ": expected WxH in metres, e.g. 100x100");
  for (const std::string& side : {m[1].str(), m[2].str()}) {
    const double v = std::stod(side);
    if (!(v >= 10 && v <= 1000))
      throw ConfigError("--size " + a.size + ": each side must be in [10, 1000] m");
  }
  static const std::regex kSeed(R"(^[0-9]{1,19}$)");
  if (!std::regex_match(a.seed, kSeed))
    throw ConfigError("--seed " + a.seed + ": expected a non-negative integer below 1e19");
  std::vector<std::string> overrides = {"scene.stand=" + a.stand,
                                        "scene.size_m=[" + m[1].str() + ", " + m[2].str() + "]",
                                        "seed=" + a.seed};
  overrides.insert(overrides.end(), a.overrides.begin(), a.overrides.end());
  const Scenario s = DefaultScenario(overrides);

  const auto t0 = std::chrono::steady_clock::now();
  const scenes::Forest forest = MakeForest(s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  namespace fs = std::filesystem;
  MakeOutputDir(a.out);
  const fs::path dir(a.out);
  scenes::SaveScene(forest, (dir / "scene.json").string());
  scenes::WriteMjcf(forest, a.out);
  scenes::WriteTopdownPng(forest, {}, (dir / "topdown.png").string());
  std::printf(
      "%s %gx%g m seed %llu: %zu trees, %zu objects, %zu parts, generated in %.2f s -> "
      "%s/{scene.json, scene.xml, terrain.hfield, topdown.png}\n",
      forest.stand.c_str(), forest.size_x, forest.size_y,
      static_cast<unsigned long long>(forest.seed), forest.trees.size(), forest.objects.size(),
      forest.PartCount(), seconds, a.out.c_str());
  return 0;
}

int Score(const ScoreArgs& a) {
  ScoreConfig c;
  c.align = ParseAlignment(a.align, "--align");
  for (double d : a.deltas) {
    if (!(d > 0))
      throw ConfigError("--delta: segment lengths must be > 0 m, got " + fmt::format("{}", d));
  }
  if (!(a.max_dt_s > 0 && a.max_dt_s <= 1)) throw ConfigError("--max-dt: must be in (0, 1] s");
  c.rpe_deltas_m = a.deltas;
  c.max_dt_s = a.max_dt_s;
  const TrajectoryScore s = ScoreTrajectory(ReadTum(a.gt), ReadTum(a.est), c);
  std::fputs(FormatScore(s).c_str(), stdout);
  if (!a.json.empty()) {
    std::FILE* f = std::fopen(a.json.c_str(), "w");
    if (!f) throw ConfigError("--json: cannot write " + a.json);
    std::fputs(ScoreJson(s).c_str(), f);
    std::fclose(f);
  }
  return 0;
}

int Slam(const SlamArgs& a) {
  for (const std::string& o : a.overrides) {
    if (o.rfind("system.", 0) != 0)
      throw ConfigError("--set " + o + ": sylva slam takes the stack's keys only (system.*)");
  }
  graph::StackConfig config = DefaultScenario(a.overrides).system.stack;
  const Dataset d = OpenDataset(a.dataset);
  if (d.scan_period_s > 0) config.front_end.scan_duration_s = d.scan_period_s;  // else the default
  MakeOutputDir(a.out);
  const SlamSummary s = RunSlamOnDataset(d, config, a.out, a.quiet ? nullptr : stderr);
  std::printf(
      "%s: %d scans, %d keyframes, latency median %.1f ms / p95 %.1f ms, %.1fx real time, %d "
      "degenerate, "
      "%d loop closures, %d GPS factors%s\n",
      a.dataset.c_str(), s.scans, s.keyframes, s.latency_ms_median, s.latency_ms_p95,
      s.realtime_factor, s.degenerate, s.back_end.loop_closures, s.back_end.gps_factors,
      s.diverged ? ", DIVERGED" : "");
  if (s.scored)
    std::printf("ATE %.3f m (SE(3)-aligned), %.3f deg; drift %.2f %% -> %s/metrics.json\n",
                s.ate_rmse_m, s.ate_rot_rmse_deg, s.rpe_trans_pct, a.out.c_str());
  return 0;
}

int Sweep(const SweepArgs& a) {
  if (!a.merge.empty()) {
    if (!std::filesystem::is_directory(a.merge))
      throw ConfigError("--merge " + a.merge + ": not a folder");
    const SweepOutcome o = MergeRecords(a.merge, a.file);
    std::printf("merged %d of %d runs (%d ok, %d failed) -> %s/results.sqlite\n", o.ok + o.failed,
                o.total, o.ok, o.failed, a.merge.c_str());
    if (a.report) ReportOrWarn(ReportKind::kSweep, a.merge);
    return 0;
  }
  if (a.file.empty()) throw ConfigError("sylva sweep: give a sweep file (or --merge DIR)");
  const eval::Sweep sweep = LoadSweep(a.file);
  const std::string out = a.out.empty() ? "sweeps/" + sweep.name : a.out;
  if (a.slurm) {
    MakeOutputDir(out);
    SlurmOptions so;
    so.partition = a.slurm_partition;
    so.time_limit = a.slurm_time;
    const std::string script = WriteSlurmScript(sweep, a.file, out, "", so);
    std::printf(
        "%s: %d array tasks (grid points) x %zu seeds -> %s\nsubmit: sbatch %s\nthen:   sylva "
        "sweep --merge %s\n",
        sweep.name.c_str(), GridPoints(sweep), sweep.seeds.size(), script.c_str(), script.c_str(),
        out.c_str());
    return 0;
  }
  if (a.task < -1)
    throw ConfigError("--task " + std::to_string(a.task) +
                      ": expected a grid point number (0 or more)");
  if (a.task >= 0) {
    MakeOutputDir(out);
    RunSlurmTask(sweep, out, a.task, "");
    return 0;
  }
  if (a.dry_run) {
    ListSweep(sweep, out, stdout);
    return 0;
  }
  if (a.jobs < 1 || a.jobs > 256)
    throw ConfigError("-j " + std::to_string(a.jobs) + ": expected 1 to 256 parallel runs");
  MakeOutputDir(out);
  SweepOptions opt;
  opt.out = out;
  opt.jobs = a.jobs;
  opt.retry_failed = a.retry_failed;
  opt.log = a.quiet ? nullptr : stderr;
  const SweepOutcome o = RunSweep(sweep, opt);
  std::printf(
      "%s: %d runs: %d ran now (%d ok, %d failed), %d finished before; %.1f s wall, %.1f s in runs "
      "-> %s/results.sqlite\n",
      sweep.name.c_str(), o.total, o.ok + o.failed, o.ok, o.failed, o.skipped, o.wall_s,
      o.run_wall_s, out.c_str());
  if (a.report) ReportOrWarn(ReportKind::kSweep, out);
  return 0;
}

int Gate(const GateArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const eval::Gate gate = LoadGate(a.file);
  const std::string out = a.out.empty() ? "sweeps/" + gate.sweep.name : a.out;
  if (a.jobs < 1 || a.jobs > 256)
    throw ConfigError("-j " + std::to_string(a.jobs) + ": expected 1 to 256 parallel runs");
  MakeOutputDir(out);
  SweepOptions opt;
  opt.out = out;
  opt.jobs = a.jobs;
  opt.log = a.quiet ? nullptr : stderr;
  RunSweep(gate.sweep, opt);
  ResultsDb db(out + "/results.sqlite");
  const auto records = db.Records();
  const auto results = EvaluateGate(gate, records, ComputeCurves(gate.sweep, records));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int failed = 0;
  for (const auto& r : results) {
    std::printf("%s  %s: %s\n", r.passed ? "PASS" : "FAIL", r.name.c_str(), r.message.c_str());
    failed += r.passed ? 0 : 1;
  }
  if (!a.junit.empty()) {
    const std::filesystem::path p(a.junit);
    if (p.has_parent_path()) MakeOutputDir(p.parent_path().string());
    std::FILE* f = std::fopen(a.junit.c_str(), "w");
    if (!f) throw ConfigError("--junit " + a.junit + ": cannot write");
    const std::string xml = GateJUnit(gate, results, seconds);
    std::fwrite(xml.data(), 1, xml.size(), f);
    std::fclose(f);
  }
  if (a.report) ReportOrWarn(ReportKind::kSweep, out);
  std::printf("gate %s: %zu criteria, %d failed%s\n", gate.name.c_str(), results.size(), failed,
              a.junit.empty() ? "" : (" -> " + a.junit).c_str());
  return failed ? 1 : 0;
}

}  // namespace sylva::eval::cli
