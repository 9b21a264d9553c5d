#pragma once
// Trajectory error of an estimate against ground truth, defined as evo defines its APE and RPE
// (docs/metrics.md has the definitions): poses associated by time, the estimate aligned to the
// truth (SE(3) or Sim(3) Umeyama, yaw-only 4-DoF, or none), absolute errors of translation and
// rotation, relative errors over path-length segments, and KITTI-style drift.

#include <string>
#include <vector>

#include "eval/metrics/tum.hpp"

namespace sylva::eval {

enum class Alignment { kSe3, kSim3, kYaw, kNone };
const char* AlignmentName(Alignment a);
// "se3", "sim3", "yaw", "none"; throws ConfigError naming `what` otherwise.
Alignment ParseAlignment(const std::string& name, const std::string& what);

struct ErrorStats {
  int count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
};
ErrorStats Stats(std::vector<double> values);  // all zero when empty

struct RpeStats {
  double delta_m = 0;    // segment length along the ground-truth path
  ErrorStats trans_m;    // translation part of the relative error
  ErrorStats rot_deg;    // rotation angle of the relative error
  double trans_pct = 0;  // mean translation error per segment length, in %
};

struct ScoreConfig {
  Alignment align = Alignment::kSe3;
  double max_dt_s = 0.01;  // association: nearest truth within 10 ms (evo's default)
  std::vector<double> rpe_deltas_m = {10, 20, 50};
  int drift_step = 10;  // KITTI: a segment starts at every 10th pose
};

struct TrajectoryScore {
  int estimated = 0, matched = 0;  // poses in the estimate, and those with a truth pose
  Alignment align = Alignment::kSe3;
  Eigen::Matrix3d R_align = Eigen::Matrix3d::Identity();  // truth ~ scale R est + t
  Eigen::Vector3d t_align = Eigen::Vector3d::Zero();
  double scale = 1;
  ErrorStats ate_trans_m, ate_rot_deg;
  std::vector<RpeStats> rpe;  // one per delta with at least one segment
  double drift_pct = 0;       // KITTI-style: mean over every delta's segments
  double drift_deg_per_m = 0;
  double path_length_m = 0;  // of the matched truth
};

// Throws ConfigError when fewer than 3 poses match (nothing to align or score).
TrajectoryScore ScoreTrajectory(const std::vector<TumPose>& truth,
                                const std::vector<TumPose>& estimate,
                                const ScoreConfig& config = {});

// The score as text lines (what `sylva score` prints) and as a JSON object.
std::string FormatScore(const TrajectoryScore& score);
std::string ScoreJson(const TrajectoryScore& score);

}  // namespace sylva::eval
