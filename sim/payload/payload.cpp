#include "sim/payload/payload.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "sim/sensors/imu.hpp"

namespace sylva::sim {
namespace {

Eigen::Isometry3d Pose(const BodyState& s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = s.q_world_body.toRotationMatrix();
  T.translation() = s.p_world_body;
  return T;
}

}  // namespace

Payload::Payload(const SensorsConfig& sensors, const std::vector<Perturbation>& perturb,
                 std::uint64_t seed, const World& world, const Trajectory& truth)
    : sensors_(sensors),
      perturb_(perturb),
      seed_(seed),
      world_(world),
      truth_(truth),
      lidar_(world, sensors.lidar, seed),
      lidar_agents_(MakeAgents(perturb, world.forest(), seed)),
      lidar_clock_(sensors.lidar_clock, seed, "lidar"),
      nuc_clock_(sensors.nuc_clock, seed, "nuc"),
      jetson_clock_(sensors.jetson_clock, seed, "jetson"),
      scan_count_(lidar_.ScanCount(truth)) {
  if (sensors.cameras.enabled) {
    // The same walkers the LiDAR sees, where a dynamic_agents perturbation targets the camera.
    stereo_agents_ = MakeAgents(perturb, world.forest(), seed, "stereo");
    multispectral_agents_ = MakeAgents(perturb, world.forest(), seed, "multispectral");
  }
}

std::vector<PayloadScan> Payload::Scans(int first, int n, int threads) {
  n = std::max(0, std::min(n, scan_count_ - first));
  std::vector<PayloadScan> out(n);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int k; (k = next++) < n;) out[k].frame = lidar_.Scan(truth_, first + k, &lidar_agents_);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  for (int k = 0; k < n; ++k) {
    LidarFrame& f = out[k].frame;
    PerturbLidar(perturb_, sensors_.lidar, seed_, first + k, &f, &out[k].dropped, &stats_);
    if (out[k].dropped) continue;
    f.scan.stamp_ns =
        lidar_clock_.Stamp(f.true_stamp_ns) + ClockError(perturb_, "lidar", f.true_stamp_ns);
  }
  return out;
}

std::vector<msgs::ImuSample> Payload::Imu() {
  ImuRecord imu = SimulateImu(truth_, sensors_.imu, seed_);
  PerturbImu(perturb_, sensors_.imu, seed_, &imu, &stats_);
  DeviceClock clock(sensors_.imu_clock, seed_, "imu");
  std::vector<msgs::ImuSample> out = imu.samples;
  for (msgs::ImuSample& m : out)
    m.stamp_ns = clock.Stamp(m.stamp_ns) + ClockError(perturb_, "imu", m.stamp_ns);
  return out;
}

const GnssRecord& Payload::Gnss() {
  if (!gnss_)
    gnss_ = SimulateGnss(world_, truth_, sensors_.gnss, seed_, GnssConditionsOf(perturb_));
  return *gnss_;
}

std::vector<msgs::GnssFix> Payload::GnssFixes() {
  DeviceClock clock(sensors_.gnss_clock, seed_, "gnss");
  std::vector<msgs::GnssFix> out = Gnss().fixes;
  for (msgs::GnssFix& f : out)
    f.stamp_ns = clock.Stamp(f.stamp_ns) + ClockError(perturb_, "gnss", f.stamp_ns);
  return out;
}

void Payload::StampTimeSync() {
  if (pps_) return;
  const GnssRecord& gnss = Gnss();
  pps_.emplace();
  for (const auto& e : gnss.pps) {
    PpsStamp p;
    p.true_ns = e.stamp_ns;
    p.nuc_ns = nuc_clock_.Stamp(e.stamp_ns);
    p.jetson_ns = jetson_clock_.Stamp(e.stamp_ns);
    pps_->push_back(p);
  }
  for (const SyncMessage& m : SyncBoardNmea(gnss, sensors_.sync_board)) {
    SyncStamp s;
    s.message = m;
    s.nuc_ns = nuc_clock_.Stamp(m.received_ns);
    s.jetson_ns = jetson_clock_.Stamp(m.received_ns);
    sync_.push_back(s);
  }
}

const std::vector<PpsStamp>& Payload::Pps() {
  StampTimeSync();
  return *pps_;
}

const std::vector<SyncStamp>& Payload::SyncNmea() {
  StampTimeSync();
  return sync_;
}

const std::vector<CameraShot>& Payload::CameraShots() {
  if (shots_) return *shots_;
  StampTimeSync();
  shots_.emplace();
  const CamerasConfig& c = sensors_.cameras;
  if (!c.enabled || truth_.empty()) return *shots_;
  const double duration = msgs::NsToSeconds(truth_.back().t_ns - truth_.front().t_ns);
  const int n_stereo = static_cast<int>(std::floor(duration * c.stereo_rate_hz + 1e-9)) + 1;
  const int n_ms = static_cast<int>(std::floor(duration * c.multispectral_rate_hz + 1e-9)) + 1;
  int stereo_files = 0, ms_files = 0;
  for (int i = 0; i < n_stereo; ++i) {
    const msgs::TimeNs t = truth_.front().t_ns + msgs::SecondsToNs(i / c.stereo_rate_hz);
    if (Silenced(perturb_, "stereo", t)) continue;  // dropout: no image
    const msgs::TimeNs stamp = jetson_clock_.Stamp(t);
    shots_->push_back({CameraShot::Camera::kLeft, i, t, stamp, stereo_files});
    shots_->push_back({CameraShot::Camera::kRight, i, t, stamp, stereo_files});
    ++stereo_files;
  }
  for (int i = 0; i < n_ms; ++i) {
    const msgs::TimeNs t = truth_.front().t_ns + msgs::SecondsToNs(i / c.multispectral_rate_hz);
    if (Silenced(perturb_, "multispectral", t)) continue;
    shots_->push_back(
        {CameraShot::Camera::kMultispectral, i, t, jetson_clock_.Stamp(t), ms_files++});
  }
  return *shots_;
}

CameraFrame Payload::Render(const CameraShot& shot, CameraRenderer* renderer) const {
  const CamerasConfig& c = sensors_.cameras;
  const bool stereo = shot.camera != CameraShot::Camera::kMultispectral;
  const bool left = shot.camera == CameraShot::Camera::kLeft;
  const std::string camera = stereo ? "stereo" : "multispectral";
  CameraConfig config = stereo ? c.stereo : c.multispectral;
  config.exposure = CameraExposure(perturb_, camera, shot.t_ns, config.exposure);
  const CameraMounts mounts = PayloadCameraMounts(c);
  const Eigen::Isometry3d& mount = left     ? mounts.left
                                   : stereo ? mounts.right
                                            : mounts.multispectral;
  // The camera's pose at any time of its exposure and readout (motion blur, rolling shutter).
  const CameraRenderer::PoseAt pose_at = [&](msgs::TimeNs t) {
    return Pose(Interpolate(truth_, t)) * mount;
  };
  // Truth for the left camera only; the multispectral camera records R, G and NIR.
  CameraFrame f = renderer->Render(pose_at, shot.t_ns, config, left,
                                   stereo ? &stereo_agents_ : &multispectral_agents_,
                                   stereo ? Bands::kRgb : Bands::kRgn);
  OccludeImage(perturb_, camera, shot.t_ns, Intrinsics(config), &f);
  ApplyImaging(config, seed_,
               left     ? "left"
               : stereo ? "right"
                        : "multispectral",
               shot.index, &f.rgb);
  BlurImage(perturb_, camera, shot.t_ns, f.width, f.height, &f.rgb);
  return f;
}

}  // namespace sylva::sim
