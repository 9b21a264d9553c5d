#pragma once
// Perturbations applied to what the sensor models produce: LiDAR scans, IMU samples, the GNSS
// receiver's epochs, camera images, and the dynamic agents the LiDAR and cameras see. The kinds
// themselves are sim/perturb/perturbation.hpp's.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/perturb/perturbation.hpp"
#include "sim/sensors/camera.hpp"
#include "sim/sensors/gnss.hpp"
#include "sim/sensors/imu.hpp"
#include "sim/sensors/lidar.hpp"
#include "sim/world/agents.hpp"

namespace sylva::sim {

struct PerturbationStats {
  long lidar_points_removed = 0, lidar_outliers_added = 0, lidar_scans_dropped = 0;
  long lidar_points_occluded = 0;  // moved onto an occluding body
  long imu_samples_dropped = 0;
};

// In place. A dropped scan comes back with no points and `dropped` set.
void PerturbLidar(const std::vector<Perturbation>& ps, const LidarConfig& lidar, std::uint64_t seed,
                  int scan_index, LidarFrame* frame, bool* dropped, PerturbationStats* stats);
void PerturbImu(const std::vector<Perturbation>& ps, const ImuConfig& imu, std::uint64_t seed,
                ImuRecord* record, PerturbationStats* stats);
// What the GNSS receiver suffers at each epoch, for SimulateGnss (a copy of `ps` is kept).
GnssConditionsAt GnssConditionsOf(const std::vector<Perturbation>& ps);
// A camera image (8-bit RGB) at true time t under the active blur perturbations.
void BlurImage(const std::vector<Perturbation>& ps, const std::string& camera, msgs::TimeNs t_ns,
               int width, int height, std::vector<std::uint8_t>* rgb);

// An occlusion on a camera image at true time t: pixels whose ray lies in an active sector get
// the body (or black for a mask), before the imaging noise. Truth (when the frame has it):
// instance kOccluderId, depth body_m.
void OccludeImage(const std::vector<Perturbation>& ps, const std::string& camera, msgs::TimeNs t_ns,
                  const msgs::CameraIntrinsics& intrinsics, CameraFrame* frame);

// The walkers of every dynamic_agents perturbation that targets `sensor`, for it to intersect or
// draw (the same walkers, with the same instance ids, for every sensor: each set is seeded by its
// perturbation's place, and the perturbations' ids follow on from kAgentIdBase in their order).
std::vector<AgentSet> MakeAgents(const std::vector<Perturbation>& ps, const scenes::Forest& forest,
                                 std::uint64_t seed, const std::string& sensor = "lidar");
// The instance ids of every dynamic_agents perturbation's walkers, whatever sensors they target.
std::vector<std::uint32_t> AgentIds(const std::vector<Perturbation>& ps);

}  // namespace sylva::sim
