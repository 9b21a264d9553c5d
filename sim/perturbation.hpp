#pragma once
// Perturbations declared in a scenario, each with a time window (true time) and target sensors,
// composable: they are applied in order to what the sensor models produce.
//   noise        scale the sensor's noise sigmas by `scale`; LiDAR also `range_noise_pct`
//                (additive white range noise, % of range, as in the paper's noise sweep)
//   occlusion    inside the head-azimuth sector `azimuth_deg` [from, to] (clockwise from forward):
//                `body_m` = 0, a mask: LiDAR no returns, cameras black; `body_m` > 0, a body that
//                close blocks the sensor: LiDAR returns from it (none below the minimum range),
//                cameras see it dark and unfocused (Truth: instance kOccluderId at that depth)
//   outliers     LiDAR: spurious points at `ratio` per real point, at random ranges on real beams
//   dropout      the sensor goes silent (LiDAR scans, IMU samples, GNSS fixes)
//   clock        the sensor's clock reads `offset_step_s` + `drift_ppm` x (t - start) extra
//   gnss_denial  GNSS: no fix (RMC status V, GGA quality 0)
//   low_light    cameras: exposure multiplied by `scale` (< 1 darkens; noise then dominates)
//   blur         cameras: a box blur of `blur_px` pixels along the image rows (motion blur)
//   dynamic_agents  `count` people or animals walking at `speed_mps` through the scene, seen by
//                the LiDAR and drawn by the cameras (class other)
// Sensors: lidar, imu, gnss, stereo, multispectral.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/camera.hpp"
#include "sim/gnss.hpp"
#include "sim/imu.hpp"
#include "sim/lidar.hpp"

namespace sylva::sim {

struct Perturbation {
  std::string type = "noise";
  std::vector<std::string> sensors;       // lidar, imu, gnss; empty: every sensor the type applies to
  double start_s = 0, end_s = 1e9;        // window [start, end) in true time
  double scale = 1.0;                     // noise
  double range_noise_pct = 0;             // noise, LiDAR
  std::array<double, 2> azimuth_deg{0, 90};  // occlusion sector, clockwise from forward
  double body_m = 0;                      // occlusion: distance of the blocking body (0: a mask)
  double ratio = 0;                       // outliers
  double offset_step_s = 0, drift_ppm = 0;  // clock
  int blur_px = 5;                        // blur
  int count = 5;                          // dynamic_agents
  double speed_mps = 1.2;                 // dynamic_agents (walking pace)

  bool Active(msgs::TimeNs t_ns) const;
  bool Targets(const std::string& sensor) const;
  std::string Validate() const;           // empty when valid; "field: rule"
};

constexpr std::uint32_t kOutlierId = 0xFFFFFFFFu;  // LidarPointTruth::object_id of a spurious point
constexpr std::uint32_t kOccluderId = 0xFFFFFFFDu; // instance id of an occluding body

struct PerturbationStats {
  long lidar_points_removed = 0, lidar_outliers_added = 0, lidar_scans_dropped = 0;
  long lidar_points_occluded = 0;  // moved onto an occluding body
  long imu_samples_dropped = 0;
};

// In place. A dropped scan comes back with no points and `dropped` set.
void PerturbLidar(const std::vector<Perturbation>& ps, const LidarConfig& lidar, std::uint64_t seed, int scan_index,
                  LidarFrame* frame, bool* dropped, PerturbationStats* stats);
void PerturbImu(const std::vector<Perturbation>& ps, const ImuConfig& imu, std::uint64_t seed, ImuRecord* record,
                PerturbationStats* stats);
// What the GNSS receiver model asks at each epoch (applied inside SimulateGnss).
double NoiseScale(const std::vector<Perturbation>& ps, const std::string& sensor, msgs::TimeNs t_ns);
bool Silenced(const std::vector<Perturbation>& ps, const std::string& sensor, msgs::TimeNs t_ns);
bool GnssDenied(const std::vector<Perturbation>& ps, msgs::TimeNs t_ns);
// A camera image (8-bit RGB) at true time t under the active low_light and blur perturbations;
// `exposure` starts at the camera's and is returned scaled.
double CameraExposure(const std::vector<Perturbation>& ps, const std::string& camera, msgs::TimeNs t_ns, double exposure);
void BlurImage(const std::vector<Perturbation>& ps, const std::string& camera, msgs::TimeNs t_ns, int width, int height,
               std::vector<std::uint8_t>* rgb);

// An occlusion on a camera image at true time t: pixels whose ray lies in an active sector get
// the body (or black for a mask), before the imaging noise. Truth (when the frame has it):
// instance kOccluderId, depth body_m.
void OccludeImage(const std::vector<Perturbation>& ps, const std::string& camera, msgs::TimeNs t_ns,
                  const msgs::CameraIntrinsics& intrinsics, CameraFrame* frame);

// The walkers of every dynamic_agents perturbation that targets `sensor`, for it to intersect or
// draw (the same walkers, with the same instance ids, for every sensor: each set is seeded by its
// perturbation's place, and the perturbations' ids follow on from kAgentIdBase in their order).
std::vector<AgentSet> MakeAgents(const std::vector<Perturbation>& ps, const scenes::Forest& forest, std::uint64_t seed,
                                 const std::string& sensor = "lidar");
// The instance ids of every dynamic_agents perturbation's walkers, whatever sensors they target.
std::vector<std::uint32_t> AgentIds(const std::vector<Perturbation>& ps);

// Extra clock error of `sensor` at true time t from clock perturbations (ns).
msgs::TimeNs ClockPerturbation(const std::vector<Perturbation>& ps, const std::string& sensor, msgs::TimeNs t_ns);

}  // namespace sylva::sim
