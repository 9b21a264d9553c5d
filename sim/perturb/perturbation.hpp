#pragma once
// Perturbations declared in a scenario: each a typed kind with its own fields, a time window (true
// time) and target sensors; composable, applied in order to what the sensor models produce.
//   noise        scale the sensor's noise sigmas by `scale`; LiDAR also `range_noise_pct`
//                (additive white range noise, % of range, as in the paper's noise sweep)
//   occlusion    inside the head-azimuth sector `azimuth_deg` [from, to] (clockwise from forward):
//                `body_m` = 0, a mask: LiDAR no returns, cameras black; `body_m` > 0, a body that
//                close blocks the sensor: LiDAR returns from it (none below the minimum range),
//                cameras see it dark and unfocused (Truth: instance kOccluderId at that depth)
//   outliers     LiDAR: spurious points at `ratio` per real point, at random ranges on real beams
//   dropout      the sensor goes silent (LiDAR scans, IMU samples, GNSS fixes, camera images)
//   clock        the sensor's clock reads `offset_step_s` + `drift_ppm` x (t - start) extra
//   gnss_denial  GNSS: no fix (RMC status V, GGA quality 0)
//   low_light    cameras: exposure multiplied by `scale` (< 1 darkens; noise then dominates)
//   blur         cameras: a box blur of `blur_px` pixels along the image rows (motion blur)
//   dynamic_agents  `count` people or animals walking at `speed_mps` through the scene, seen by
//                the LiDAR and drawn by the cameras (class other)
// Sensors: lidar, imu, gnss, stereo, multispectral.
//
// A kind is a struct here with its YAML name (kType), the sensors it can act on (kSensors), its
// fields named as their YAML keys, a Visit listing them and a Validate checking them; adding a
// kind is adding it to PerturbationKind and giving it those. Applying them to the sensors' output
// is sim/perturb/apply.hpp's.

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "system/msgs/time.hpp"

namespace sylva::sim {

// The sensors a perturbation can act on, as a bit set.
enum SensorBits : unsigned {
  kLidarSensor = 1,
  kImuSensor = 2,
  kGnssSensor = 4,
  kStereoSensor = 8,
  kMultispectralSensor = 16,
};
// The bit of a sensor's name ("lidar", ...); 0 for a name that is none.
unsigned SensorBit(const std::string& sensor);

namespace perturb {

struct Noise {
  static constexpr const char* kType = "noise";
  static constexpr unsigned kSensors = kLidarSensor | kImuSensor | kGnssSensor;
  double scale = 1.0;          // noise sigmas times this (>= 1: noise is added, never removed)
  double range_noise_pct = 0;  // LiDAR: extra white range noise, sigma as % of range
  std::string Validate() const;
};

struct Occlusion {
  static constexpr const char* kType = "occlusion";
  static constexpr unsigned kSensors = kLidarSensor | kStereoSensor | kMultispectralSensor;
  std::array<double, 2> azimuth_deg{0, 90};  // sector [from, to], clockwise from forward
  double body_m = 0;                         // distance of the blocking body (0: a mask)
  std::string Validate() const;
};

struct Outliers {
  static constexpr const char* kType = "outliers";
  static constexpr unsigned kSensors = kLidarSensor;
  double ratio = 0;  // spurious points per real point
  std::string Validate() const;
};

struct Dropout {
  static constexpr const char* kType = "dropout";
  static constexpr unsigned kSensors =
      kLidarSensor | kImuSensor | kGnssSensor | kStereoSensor | kMultispectralSensor;
  std::string Validate() const { return {}; }
};

struct Clock {
  static constexpr const char* kType = "clock";
  static constexpr unsigned kSensors =
      kLidarSensor | kImuSensor | kGnssSensor | kStereoSensor | kMultispectralSensor;
  double offset_step_s = 0, drift_ppm = 0;
  std::string Validate() const;
};

struct GnssDenial {
  static constexpr const char* kType = "gnss_denial";
  static constexpr unsigned kSensors = kGnssSensor;
  std::string Validate() const { return {}; }
};

struct LowLight {
  static constexpr const char* kType = "low_light";
  static constexpr unsigned kSensors = kStereoSensor | kMultispectralSensor;
  double scale = 1.0;  // exposure times this, in (0, 1]
  std::string Validate() const;
};

struct Blur {
  static constexpr const char* kType = "blur";
  static constexpr unsigned kSensors = kStereoSensor | kMultispectralSensor;
  int blur_px = 5;  // box width along the rows
  std::string Validate() const;
};

struct DynamicAgents {
  static constexpr const char* kType = "dynamic_agents";
  static constexpr unsigned kSensors = kLidarSensor | kStereoSensor | kMultispectralSensor;
  int count = 5;
  double speed_mps = 1.2;  // walking pace
  std::string Validate() const;
};

// Each kind's fields as v(yaml_key, field), for the YAML reader and writer.
template <class V>
void Visit(V& v, Noise& p) {
  v("scale", p.scale);
  v("range_noise_pct", p.range_noise_pct);
}
template <class V>
void Visit(V& v, Occlusion& p) {
  v("azimuth_deg", p.azimuth_deg);
  v("body_m", p.body_m);
}
template <class V>
void Visit(V& v, Outliers& p) {
  v("ratio", p.ratio);
}
template <class V>
void Visit(V&, Dropout&) {}
template <class V>
void Visit(V& v, Clock& p) {
  v("offset_step_s", p.offset_step_s);
  v("drift_ppm", p.drift_ppm);
}
template <class V>
void Visit(V&, GnssDenial&) {}
template <class V>
void Visit(V& v, LowLight& p) {
  v("scale", p.scale);
}
template <class V>
void Visit(V& v, Blur& p) {
  v("blur_px", p.blur_px);
}
template <class V>
void Visit(V& v, DynamicAgents& p) {
  v("count", p.count);
  v("speed_mps", p.speed_mps);
}

}  // namespace perturb

using PerturbationKind = std::variant<perturb::Noise, perturb::Occlusion, perturb::Outliers,
                                      perturb::Dropout, perturb::Clock, perturb::GnssDenial,
                                      perturb::LowLight, perturb::Blur, perturb::DynamicAgents>;

// The kinds' YAML names, in PerturbationKind's order.
const std::vector<std::string>& PerturbationTypes();
// The default value of the kind named `type`; false for a name that is no kind.
bool MakePerturbationKind(const std::string& type, PerturbationKind* kind);

struct Perturbation {
  PerturbationKind kind;             // what it does (and its fields)
  std::vector<std::string> sensors;  // empty: every sensor its kind acts on
  double start_s = 0, end_s = 1e9;   // window [start, end) in true time

  const char* type() const;  // the kind's YAML name
  template <class T>
  const T* As() const {
    return std::get_if<T>(&kind);
  }
  bool Active(msgs::TimeNs t) const;
  bool Targets(const std::string& sensor) const;
  std::string Validate() const;  // empty when valid; "field: rule"
};

constexpr std::uint32_t kOutlierId = 0xFFFFFFFFu;  // LidarPointTruth::object_id of a spurious point
constexpr std::uint32_t kOccluderId = 0xFFFFFFFDu;  // instance id of an occluding body

// The product of the active noise scales of `sensor` at true time t.
double NoiseScale(const std::vector<Perturbation>& ps, const std::string& sensor,
                  msgs::TimeNs t_ns);
// Whether a dropout silences `sensor` at true time t.
bool Silenced(const std::vector<Perturbation>& ps, const std::string& sensor, msgs::TimeNs t_ns);
// A camera's exposure at true time t under the active low_light perturbations: `exposure` (the
// camera's) scaled.
double CameraExposure(const std::vector<Perturbation>& ps, const std::string& camera,
                      msgs::TimeNs t_ns, double exposure);
// Extra clock error of `sensor` at true time t from clock perturbations (ns).
msgs::TimeNs ClockError(const std::vector<Perturbation>& ps, const std::string& sensor,
                        msgs::TimeNs t_ns);

}  // namespace sylva::sim
