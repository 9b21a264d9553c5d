#pragma once
// Dataset export: the simulated payload of a scenario written in formats other SLAM systems
// read, so that they can be run and scored on exactly the forests Sylva scores its own stack on.
//   velodyne/NNNNNN.bin       KITTI: float32 x y z intensity (intensity / 255), sensor frame
//   velodyne_pcd/NNNNNN.pcd   binary PCD, fields x y z intensity ring time (s from scan start,
//                             LIO-SAM's convention)
//   times.txt                 scan stamps (s) in the LiDAR's clock, one per scan
//   lidar_labels/NNNNNN.bin   Truth per point: uint32 instance, uint8 class, float32 true range
//   imu.csv                   t_ns (IMU clock), accel (m/s^2), gyro (rad/s), body (= IMU) frame
//   gnss.nmea, gnss.csv       the receiver's NMEA stream; parsed fixes
//   pps.csv                   PPS edges: true time and as the NUC and the Jetson latched them
//   sync_nmea.csv             the sync board's RMC after each edge: true times of the edge and of
//                             the line's last byte, that byte as the NUC and the Jetson stamped it
//   (gnss.csv stamps in the receiver's clock; gt.tum and lidar_labels are truth, in true time)
//   gt.tum                    ground-truth body trajectory (TUM), at output.gt_rate_hz
//   calib.yaml, calib.txt     T_body_lidar, beam table, IMU noise, cameras (intrinsics,
//                             distortion, T_body_camera); KITTI-style P2, P3, "Tr" (LiDAR -> IMU)
//   scenario.yaml             the fully resolved scenario
// Perturbations (`perturb:` in the scenario) are applied to every stream inside their windows;
// a LiDAR dropout leaves no scan files for its window (files are numbered consecutively).
// With sim.cameras.enabled: image_2/, image_3/ (stereo PNG, 10 Hz), image_2_depth/ (float32 m) and
// image_2_instances/ (uint32) as Truth, nir/ (R, G, NIR PNG, 15 Hz), times_cam.txt, times_nir.txt
// (Jetson clock), and P2/P3 in calib.txt.

#include <cstdio>
#include <string>

#include "eval/scenario/scenario.hpp"
#include "sim/perturb/apply.hpp"

namespace sylva::eval {

struct ExportSummary {
  int scans = 0;
  long points = 0, imu_samples = 0, gnss_fixes = 0;
  double seconds = 0;         // wall time
  double flight_seconds = 0;  // simulated
  sim::PerturbationStats perturbations;
  long camera_frames = 0;
};

// LiDAR scans are simulated on `threads` threads; the output is bit-identical whatever the
// count (each scan has its own random stream and scans are written in order).
// Throws ConfigError / SceneFileError / PlanError on bad input.
ExportSummary ExportDataset(const Scenario& scenario, const std::string& out_dir,
                            std::FILE* log_out, int threads = 1);

}  // namespace sylva::eval
