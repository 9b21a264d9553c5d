#pragma once
// The payload as its devices send it: every stream simulated from the flown truth, perturbed
// inside the scenario's windows and stamped in its device's clock. `sylva export` writes them,
// `sylva run` feeds them to the stack, and the hardware-in-the-loop server will put them on the
// wire. Same sensors, perturbations, seed and truth give the same streams, whatever the thread
// count.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "sim/flight/ground_truth.hpp"
#include "sim/payload/sensors_config.hpp"
#include "sim/perturb/apply.hpp"
#include "sim/perturb/perturbation.hpp"
#include "sim/sensors/camera.hpp"
#include "sim/sensors/clock.hpp"
#include "sim/sensors/gnss.hpp"
#include "sim/sensors/lidar.hpp"
#include "sim/sensors/sync_board.hpp"
#include "sim/world/world.hpp"

namespace sylva::sim {

struct PayloadScan {
  LidarFrame frame;      // frame.scan.stamp_ns: the LiDAR clock's stamp; truth in frame.truth
  bool dropped = false;  // silenced by a dropout: the sensor sent nothing
};

// A PPS edge as each computer latched it.
struct PpsStamp {
  msgs::TimeNs true_ns = 0, nuc_ns = 0, jetson_ns = 0;
};

// The sync board's RMC after an edge, its last byte as each computer's serial port stamped it.
struct SyncStamp {
  SyncMessage message;
  msgs::TimeNs nuc_ns = 0, jetson_ns = 0;
};

// One camera image to take: which camera, its frame index (seeds its noise), its true time, the
// Jetson's stamp, and its file number among its camera's images (consecutive: dropouts leave no
// gap; the two images of a stereo pair share index, stamp and number).
struct CameraShot {
  enum class Camera { kLeft, kRight, kMultispectral };
  Camera camera = Camera::kLeft;
  int index = 0;
  msgs::TimeNs t_ns = 0;
  msgs::TimeNs stamp_ns = 0;
  int file = 0;
};

class Payload {
 public:
  // `world` and `truth` (the body frame, 1 kHz) must outlive the payload.
  Payload(const SensorsConfig& sensors, const std::vector<Perturbation>& perturb,
          std::uint64_t seed, const World& world, const Trajectory& truth);

  const SensorsConfig& sensors() const { return sensors_; }

  // LiDAR scans [first, first + n) made on `threads` threads, returned in order; identical for
  // any thread count (call in increasing order: the clock's jitter is a stream).
  int scan_count() const { return scan_count_; }
  std::vector<PayloadScan> Scans(int first, int n, int threads);

  // The IMU's samples, perturbed and stamped in the IMU clock.
  std::vector<msgs::ImuSample> Imu();

  // The GNSS receiver in true time (simulated on the first call), and its fixes as it sends
  // them, stamped in its clock.
  const GnssRecord& Gnss();
  std::vector<msgs::GnssFix> GnssFixes();

  // Time sync: the PPS edges and the sync board's RMC as the NUC and the Jetson stamped them.
  const std::vector<PpsStamp>& Pps();
  const std::vector<SyncStamp>& SyncNmea();

  // The cameras' images over the flight (sensors().cameras.enabled), stereo pairs first, then the
  // multispectral camera; a dropout leaves its images out. Stamped after the time sync (the
  // Jetson's clock is one stream, drawn in that order).
  const std::vector<CameraShot>& CameraShots();
  // A shot rendered, perturbed and imaged: what the camera sends (the left camera's with Truth).
  CameraFrame Render(const CameraShot& shot, CameraRenderer* renderer) const;

  // What the perturbations did so far (LiDAR and IMU).
  const PerturbationStats& stats() const { return stats_; }

 private:
  void StampTimeSync();

  SensorsConfig sensors_;
  std::vector<Perturbation> perturb_;
  std::uint64_t seed_;
  const World& world_;
  const Trajectory& truth_;
  LidarSimulator lidar_;
  std::vector<AgentSet> lidar_agents_, stereo_agents_, multispectral_agents_;
  DeviceClock lidar_clock_, nuc_clock_, jetson_clock_;
  PerturbationStats stats_;
  int scan_count_ = 0;
  std::optional<GnssRecord> gnss_;
  std::optional<std::vector<PpsStamp>> pps_;
  std::vector<SyncStamp> sync_;
  std::optional<std::vector<CameraShot>> shots_;
};

}  // namespace sylva::sim
