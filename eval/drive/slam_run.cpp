#include "eval/drive/slam_run.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/config/config_error.hpp"
#include "eval/drive/progress.hpp"
#include "eval/metrics/trajectory_metrics.hpp"

namespace sylva::eval {
namespace {

TumPose ToTum(msgs::TimeNs t, const Eigen::Isometry3d& T) {
  return {msgs::NsToSeconds(t), T.translation(), Eigen::Quaterniond(T.linear())};
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

struct SlamRecorder::State {
  State(const Eigen::Isometry3d& T, const graph::StackConfig& c) : stack(T, c) {}
  graph::LioSam stack;
  std::vector<TumPose> scans;
  std::vector<double> latency;
  std::vector<msgs::TimeNs> stamps;
  std::vector<int> features, matched;  // offered to the registration, and with a correspondence
  std::string timing =
      "stamp_ns,deskew_ms,features_ms,match_ms,map_ms,back_end_ms,loop_ms,total_ms,edges,planes,"
      "edge_matches,plane_matches,"
      "iterations,min_eigenvalue,registered,degenerate,keyframe,loop_closed,global\n";
  int degenerate = 0, unregistered = 0, run = 0, worst_run = 0;
  double busy_s = 0;  // time spent in the stack
};

SlamRecorder::SlamRecorder(const Eigen::Isometry3d& T_body_lidar, const graph::StackConfig& config)
    : state_(std::make_unique<State>(T_body_lidar, config)) {}
SlamRecorder::~SlamRecorder() = default;

void SlamRecorder::AddImu(const msgs::ImuSample& sample) {
  const auto t0 = std::chrono::steady_clock::now();
  state_->stack.AddImu(sample);
  state_->busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void SlamRecorder::AddGnss(const msgs::GnssFix& fix) {
  const auto t0 = std::chrono::steady_clock::now();
  state_->stack.AddGnss(fix);
  state_->busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void SlamRecorder::AddScanInOrder(const msgs::LidarScan& scan, double scan_s,
                                  const std::vector<msgs::ImuSample>& imu, std::size_t* next_imu,
                                  const std::vector<msgs::GnssFix>& gnss, std::size_t* next_gnss) {
  const msgs::TimeNs end = scan.stamp_ns + msgs::SecondsToNs(scan_s);
  while (*next_imu < imu.size() && imu[*next_imu].stamp_ns <= end) AddImu(imu[(*next_imu)++]);
  while (*next_gnss < gnss.size() && gnss[*next_gnss].stamp_ns <= end)
    AddGnss(gnss[(*next_gnss)++]);
  AddScan(scan);
}

void SlamRecorder::AddScan(const msgs::LidarScan& scan) {
  State& st = *state_;
  const auto t0 = std::chrono::steady_clock::now();
  const graph::StackScan out = st.stack.AddScan(scan);
  const lio::ScanEstimate& e = out.front;
  st.busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.scans.push_back(ToTum(e.stamp_ns, e.T_world_body));
  st.latency.push_back(out.total_ms);
  st.stamps.push_back(e.stamp_ns);
  st.features.push_back(e.edges + e.planes);
  st.matched.push_back(e.match.edge_matches + e.match.plane_matches);
  st.degenerate += e.degenerate;
  st.unregistered += !e.registered;
  st.run = e.registered || st.scans.size() == 1 ? 0 : st.run + 1;
  st.worst_run = std::max(st.worst_run, st.run);
  st.timing += fmt::format(
      "{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{},{},{},{},{},{:.1f},{},{},{},{},{}\n",
      e.stamp_ns, e.timing.deskew_ms, e.timing.features_ms, e.timing.match_ms, e.timing.map_ms,
      out.back_end_ms, out.back.loop_ms, out.total_ms, e.edges, e.planes, e.match.edge_matches,
      e.match.plane_matches, e.match.iterations, e.match.min_eigenvalue, e.registered ? 1 : 0,
      e.degenerate ? 1 : 0, e.keyframe ? 1 : 0, out.back.loop_closed ? 1 : 0,
      out.back.global ? 1 : 0);
}

double Resilience(const std::vector<msgs::TimeNs>& stamps, const std::vector<int>& features,
                  const std::vector<int>& matched, double window_s, double kappa) {
  // P-Eq. 12 over windows of window_s: eps_i, the share of the window's features the
  // registration found no correspondence for.
  double sum = 0;
  int windows = 0;
  std::size_t k = 0;
  while (k < stamps.size()) {
    const msgs::TimeNs end = stamps[k] + msgs::SecondsToNs(window_s);
    long offered = 0, kept = 0;
    for (; k < stamps.size() && stamps[k] < end; ++k) {
      if (k == 0) continue;  // the first scan starts the map: nothing to match
      offered += features[k];
      kept += std::min(matched[k], features[k]);
    }
    if (offered == 0) continue;
    sum += std::exp(-kappa * (1.0 - static_cast<double>(kept) / static_cast<double>(offered)));
    ++windows;
  }
  return windows ? sum / windows : 0.0;
}

double Throughput(const std::vector<msgs::TimeNs>& stamps, const std::vector<double>& latency_ms,
                  double period_s) {
  // P-Eq. 13 with the measured latencies replayed at the sensor's rate: scan k arrives a period
  // after its stamp, waits for the previous one, takes its latency; the share done a period
  // after the last arrival.
  if (stamps.empty()) return 0;
  const double t0 = msgs::NsToSeconds(stamps.front());
  double busy_until = 0, last_arrival = 0;
  std::vector<double> done(stamps.size());
  for (std::size_t k = 0; k < stamps.size(); ++k) {
    const double arrival = msgs::NsToSeconds(stamps[k]) - t0 + period_s;
    busy_until = std::max(busy_until, arrival) + latency_ms[k] / 1000.0;
    done[k] = busy_until;
    last_arrival = arrival;
  }
  const double by = last_arrival + period_s;
  const auto n = std::count_if(done.begin(), done.end(), [&](double d) { return d <= by; });
  return static_cast<double>(n) / static_cast<double>(stamps.size());
}

namespace {

// metrics.json's back_end: what the back end did, and which of its parts were on.
nlohmann::json BackEndJson(const graph::BackendStats& b, const graph::StackConfig& cfg) {
  return {{"enabled", cfg.back_end.enabled},
          {"imu_factors", b.imu_factors},
          {"odometry_factors", b.odometry_factors},
          {"gps_factors", b.gps_factors},
          {"gps_aligned", b.gps_aligned},
          {"gnss_fixes", b.gnss_fixes},
          {"gnss_rejected", b.gnss_rejected},
          {"loop_closures", b.loop_closures},
          {"loop_attempts", b.loop_attempts},
          {"loop_rejected", b.loop_rejected},
          {"window_solves", b.window_solves},
          {"global_solves", b.global_solves},
          {"failed_solves", b.failed_solves},
          {"loop_closure_enabled", cfg.back_end.loop_closure.enabled},
          {"gps_enabled", cfg.back_end.gps.enabled}};
}

// The scans' and keyframes' scores against the truth into `sum` and `m`; the stack's answer is
// the optimised keyframes (with the back end on), else the scans. A trajectory that cannot be
// scored (stamps that match no truth) is reported in `m`, not fatal.
void Score(const std::vector<TumPose>& truth, const std::vector<TumPose>& scan_poses,
           const std::vector<TumPose>& keyframes, bool back_end, SlamSummary* sum,
           nlohmann::json* m) {
  try {
    const TrajectoryScore scans = ScoreTrajectory(truth, scan_poses);
    (*m)["est_scans"] = nlohmann::json::parse(ScoreJson(scans));
    TrajectoryScore primary = scans;
    std::string scored = "est_scans";
    if (keyframes.size() >= 3) {
      const TrajectoryScore kf = ScoreTrajectory(truth, keyframes);
      sum->keyframe_ate_rmse_m = kf.ate_trans_m.rmse;
      (*m)["est_keyframes"] = nlohmann::json::parse(ScoreJson(kf));
      if (back_end) primary = kf, scored = "est_keyframes";
    }
    sum->scored = true;
    sum->scan_ate_rmse_m = scans.ate_trans_m.rmse;
    sum->ate_rmse_m = primary.ate_trans_m.rmse;
    sum->ate_rot_rmse_deg = primary.ate_rot_deg.rmse;
    sum->rpe_trans_pct = primary.drift_pct;
    // Lost: 5 m of ATE, or 10 degrees of it where a path of 10 m or more fixes the alignment's
    // rotation (over a few centimetres of hover any rotation aligns the positions).
    sum->diverged = sum->diverged || sum->ate_rmse_m > 5 || sum->scan_ate_rmse_m > 5 ||
                    (primary.path_length_m >= 10 && sum->ate_rot_rmse_deg > 10);
    (*m)["scored_trajectory"] = scored;
    (*m)["ate_rmse_m"] = sum->ate_rmse_m;
    (*m)["ate_rot_rmse_deg"] = sum->ate_rot_rmse_deg;
    (*m)["rpe_trans_pct"] = sum->rpe_trans_pct;
  } catch (const ConfigError& e) {
    (*m)["score_error"] = e.what();
  }
}

}  // namespace

SlamSummary SlamRecorder::Finish(const std::string& out_dir, const std::vector<TumPose>* truth) {
  namespace fs = std::filesystem;
  const State& st = *state_;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw ConfigError("--out " + out_dir + ": cannot create (" + ec.message() + ")");
  SlamSummary sum;
  std::vector<TumPose> keyframes;
  for (const auto& [stamp, T] : st.stack.Keyframes()) keyframes.push_back(ToTum(stamp, T));
  sum.scans = static_cast<int>(st.scans.size());
  sum.keyframes = static_cast<int>(keyframes.size());
  sum.back_end = st.stack.back_end_stats();
  sum.degenerate = st.degenerate;
  sum.unregistered = st.unregistered;
  WriteTum(st.scans, (fs::path(out_dir) / "est_scans.tum").string());
  WriteTum(keyframes, (fs::path(out_dir) / "est_keyframes.tum").string());
  std::ofstream(fs::path(out_dir) / "timing.csv") << st.timing;
  sum.latency_ms_median = Percentile(st.latency, 0.5);
  sum.latency_ms_p95 = Percentile(st.latency, 0.95);
  sum.latency_ms_max =
      st.latency.empty() ? 0 : *std::max_element(st.latency.begin(), st.latency.end());
  const double span_s = st.scans.size() > 1 ? st.scans.back().t_s - st.scans.front().t_s + 0.1 : 0;
  sum.realtime_factor = st.busy_s > 0 ? span_s / st.busy_s : 0;
  sum.resilience = Resilience(st.stamps, st.features, st.matched);
  sum.throughput = Throughput(st.stamps, st.latency, st.stack.config().front_end.scan_duration_s);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  sum.peak_rss_mb = usage.ru_maxrss / 1024.0;  // kilobytes on Linux

  nlohmann::json m{{"scans", sum.scans},
                   {"keyframes", sum.keyframes},
                   {"latency_ms_median", sum.latency_ms_median},
                   {"latency_ms_p95", sum.latency_ms_p95},
                   {"latency_ms_max", sum.latency_ms_max},
                   {"realtime_factor", sum.realtime_factor},
                   {"peak_rss_mb", sum.peak_rss_mb},
                   {"resilience", sum.resilience},
                   {"throughput", sum.throughput},
                   {"loop_closures", sum.back_end.loop_closures},
                   {"degenerate_scans", sum.degenerate},
                   {"unregistered_scans", sum.unregistered}};
  m["stack"] = st.stack.config().back_end.enabled ? "lio front end + Ceres back end"
                                                  : "lio front end only (back end disabled)";
  m["back_end"] = BackEndJson(sum.back_end, st.stack.config());
  // Diverged: registration lost for over 2 s, or (with truth) an ATE beyond 5 m.
  sum.diverged = st.worst_run > 20;
  if (truth && st.scans.size() >= 3) {
    Score(*truth, st.scans, keyframes, st.stack.config().back_end.enabled, &sum, &m);
  }
  m["diverged"] = sum.diverged;
  std::ofstream(fs::path(out_dir) / "metrics.json") << m.dump(2) << "\n";
  return sum;
}

SlamSummary RunSlamOnDataset(const Dataset& d, const graph::StackConfig& config,
                             const std::string& out_dir, std::FILE* log_out) {
  SlamRecorder rec(d.T_body_lidar, config);
  std::size_t next_imu = 0, next_gnss = 0;
  Progress bar("slam", log_out);
  for (std::size_t k = 0; k < d.scan_files.size(); ++k) {
    msgs::LidarScan scan = ReadPcd(d.scan_files[k]);
    scan.stamp_ns = d.scan_stamps_ns[k];
    rec.AddScanInOrder(scan, config.front_end.scan_duration_s, d.imu, &next_imu, d.gnss,
                       &next_gnss);
    bar.Update(static_cast<double>(k + 1) / d.scan_files.size(),
               fmt::format("scan {}/{}", k + 1, d.scan_files.size()));
  }
  bar.Done();
  return rec.Finish(out_dir, d.ground_truth ? &*d.ground_truth : nullptr);
}

}  // namespace sylva::eval
