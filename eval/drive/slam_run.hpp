#pragma once
// Running the SLAM stack on a dataset folder (`sylva slam --dataset DIR --out OUT`): the IMU and
// the scans fed in time order, as they would arrive, and the estimates, per-scan timings and
// metrics written to OUT. Scores against gt.tum when the dataset has one.
//   est_scans.tum      every scan's pose (front end), in the stack's gravity-aligned world
//   est_keyframes.tum  the keyframes as the back end optimised them (the front end's when it is
//   off) timing.csv         per scan: stage times (ms, back end included), features, registered,
//   degenerate metrics.json       ate_rmse_m, ate_rot_rmse_deg, rpe_trans_pct (SE(3)-aligned,
//   docs/metrics.md) of the
//                      optimised keyframes (the scans without a back end; both also in full),
//                      latency_ms_median/_p95/_max, realtime_factor, peak_rss_mb, loop_closures,
//                      degenerate_scans, diverged, and the same errors for the keyframes

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "eval/drive/dataset.hpp"
#include "system/graph/lio_sam.hpp"

namespace sylva::eval {

struct SlamSummary {
  int scans = 0, keyframes = 0, degenerate = 0, unregistered = 0;
  graph::BackendStats back_end;
  double latency_ms_median = 0, latency_ms_p95 = 0, latency_ms_max = 0;
  double realtime_factor = 0;  // data seconds per processing second
  double peak_rss_mb = 0;
  double resilience = 0;  // P-Eq. 12 (see Resilience)
  double throughput = 0;  // P-Eq. 13 (see Throughput)
  // More than 20 scans in a row unregistered, an ATE over 5 m (keyframes or scans), or over 10
  // degrees (on a scored path of 10 m or more).
  bool diverged = false;
  bool scored = false;
  // Of the stack's answer: the optimised keyframes (the scans' front-end poses without a back end).
  double ate_rmse_m = 0, ate_rot_rmse_deg = 0, rpe_trans_pct = 0;
  double keyframe_ate_rmse_m = 0, scan_ate_rmse_m = 0;
};

// P-Eq. 12 resilience Xi = (1/N) sum_i exp(-kappa eps_i) over windows of `window_s`, eps_i the
// share of the window's scan features (edges and planes offered to the registration) that found
// no correspondence: the registration's rejected outliers (the stack has no landmark association
// yet, whose rejections the paper counts). 1: nothing rejected.
double Resilience(const std::vector<msgs::TimeNs>& stamps, const std::vector<int>& features,
                  const std::vector<int>& matched, double window_s = 1.0, double kappa = 1.0);
// P-Eq. 13 throughput Psi = N_proc(t) / N_in(t) with the scans arriving in real time (a period
// after their stamps) and processed one after another with their measured latencies, at t one
// period after the last arrival: 1 when the stack keeps up with the sensor, the share it got
// through otherwise.
double Throughput(const std::vector<msgs::TimeNs>& stamps, const std::vector<double>& latency_ms,
                  double period_s);

// The stack fed message by message, its estimates and timings kept, and the run's outputs
// written at the end (what `sylva slam` and `sylva run` share).
class SlamRecorder {
 public:
  SlamRecorder(const Eigen::Isometry3d& T_body_lidar, const graph::StackConfig& config);
  ~SlamRecorder();
  SlamRecorder(const SlamRecorder&) = delete;
  SlamRecorder& operator=(const SlamRecorder&) = delete;

  void AddImu(const msgs::ImuSample& sample);
  void AddGnss(const msgs::GnssFix& fix);
  void AddScan(const msgs::LidarScan& scan);
  // A scan after the IMU and GNSS messages stamped up to its end (`scan_s` after its start), as
  // they would have arrived; next_imu / next_gnss index the first undelivered message.
  void AddScanInOrder(const msgs::LidarScan& scan, double scan_s,
                      const std::vector<msgs::ImuSample>& imu, std::size_t* next_imu,
                      const std::vector<msgs::GnssFix>& gnss, std::size_t* next_gnss);
  // Writes est_scans.tum, est_keyframes.tum, timing.csv and metrics.json into out_dir, scored
  // against `truth` when given.
  SlamSummary Finish(const std::string& out_dir, const std::vector<TumPose>* truth);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

SlamSummary RunSlamOnDataset(const Dataset& dataset, const graph::StackConfig& config,
                             const std::string& out_dir, std::FILE* log_out);

}  // namespace sylva::eval
