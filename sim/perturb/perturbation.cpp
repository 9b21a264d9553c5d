#include "sim/perturb/perturbation.hpp"

#include <algorithm>
#include <cmath>

namespace sylva::sim {
namespace {

// The kinds' names in PerturbationKind's order, and a default value of each by index.
template <std::size_t... I>
std::vector<std::string> TypeNames(std::index_sequence<I...>) {
  return {std::variant_alternative_t<I, PerturbationKind>::kType...};
}

template <std::size_t I = 0>
bool MakeByIndex(std::size_t index, PerturbationKind* kind) {
  if constexpr (I < std::variant_size_v<PerturbationKind>) {
    if (index == I) {
      kind->emplace<I>();
      return true;
    }
    return MakeByIndex<I + 1>(index, kind);
  } else {
    return false;
  }
}

unsigned KindSensors(const PerturbationKind& kind) {
  return std::visit([](const auto& k) { return std::decay_t<decltype(k)>::kSensors; }, kind);
}

}  // namespace

unsigned SensorBit(const std::string& sensor) {
  if (sensor == "lidar") return kLidarSensor;
  if (sensor == "imu") return kImuSensor;
  if (sensor == "gnss") return kGnssSensor;
  if (sensor == "stereo") return kStereoSensor;
  if (sensor == "multispectral") return kMultispectralSensor;
  return 0;
}

namespace perturb {

std::string Noise::Validate() const {
  if (!(scale >= 1 && scale <= 100))
    return "scale: must be in [1, 100] (noise is added, never removed)";
  if (!(range_noise_pct >= 0 && range_noise_pct <= 100))
    return "range_noise_pct: must be in [0, 100]";
  return {};
}

std::string Occlusion::Validate() const {
  if (!(body_m >= 0 && body_m <= 10)) return "body_m: must be in [0, 10] (0: a mask)";
  return {};
}

std::string Outliers::Validate() const {
  if (!(ratio >= 0 && ratio <= 1)) return "ratio: must be in [0, 1]";
  return {};
}

std::string Clock::Validate() const {
  if (!(std::abs(offset_step_s) <= 3600 && std::abs(drift_ppm) <= 1000))
    return "offset_step_s: offset within +-3600 s, drift within +-1000 ppm";
  return {};
}

std::string LowLight::Validate() const {
  if (!(scale > 0 && scale <= 1)) return "scale: low_light multiplies the exposure by (0, 1]";
  return {};
}

std::string Blur::Validate() const {
  if (!(blur_px >= 1 && blur_px <= 101)) return "blur_px: must be in [1, 101]";
  return {};
}

std::string DynamicAgents::Validate() const {
  if (!(count >= 0 && count <= 200)) return "count: must be in [0, 200]";
  if (!(speed_mps >= 0 && speed_mps <= 15)) return "speed_mps: must be in [0, 15]";
  return {};
}

}  // namespace perturb

const std::vector<std::string>& PerturbationTypes() {
  static const std::vector<std::string> kTypes =
      TypeNames(std::make_index_sequence<std::variant_size_v<PerturbationKind>>());
  return kTypes;
}

bool MakePerturbationKind(const std::string& type, PerturbationKind* kind) {
  const auto& types = PerturbationTypes();
  const auto it = std::find(types.begin(), types.end(), type);
  return it != types.end() && MakeByIndex(static_cast<std::size_t>(it - types.begin()), kind);
}

const char* Perturbation::type() const {
  return std::visit([](const auto& k) { return std::decay_t<decltype(k)>::kType; }, kind);
}

bool Perturbation::Active(msgs::TimeNs t_ns) const {
  const double t = msgs::NsToSeconds(t_ns);
  return t >= start_s && t < end_s;
}

bool Perturbation::Targets(const std::string& sensor) const {
  if (!(SensorBit(sensor) & KindSensors(kind))) return false;
  return sensors.empty() || std::find(sensors.begin(), sensors.end(), sensor) != sensors.end();
}

std::string Perturbation::Validate() const {
  for (const auto& s : sensors) {
    if (!(SensorBit(s) & KindSensors(kind)))
      return "sensors: '" + s + "' is not a target of " + type();
  }
  if (!(start_s >= 0 && end_s > start_s)) return "start_s: the window needs 0 <= start_s < end_s";
  return std::visit([](const auto& k) { return k.Validate(); }, kind);
}

double NoiseScale(const std::vector<Perturbation>& ps, const std::string& sensor, msgs::TimeNs t) {
  double s = 1.0;
  for (const auto& p : ps) {
    if (const auto* n = p.As<perturb::Noise>(); n && p.Targets(sensor) && p.Active(t))
      s *= n->scale;
  }
  return s;
}

bool Silenced(const std::vector<Perturbation>& ps, const std::string& sensor, msgs::TimeNs t) {
  for (const auto& p : ps) {
    if (p.As<perturb::Dropout>() && p.Targets(sensor) && p.Active(t)) return true;
  }
  return false;
}

double CameraExposure(const std::vector<Perturbation>& ps, const std::string& camera,
                      msgs::TimeNs t, double exposure) {
  for (const auto& p : ps) {
    if (const auto* l = p.As<perturb::LowLight>(); l && p.Targets(camera) && p.Active(t))
      exposure *= l->scale;
  }
  return exposure;
}

msgs::TimeNs ClockError(const std::vector<Perturbation>& ps, const std::string& sensor,
                        msgs::TimeNs t) {
  double extra = 0;
  for (const auto& p : ps) {
    if (const auto* c = p.As<perturb::Clock>(); c && p.Targets(sensor) && p.Active(t)) {
      extra += c->offset_step_s + c->drift_ppm * 1e-6 * (msgs::NsToSeconds(t) - p.start_s);
    }
  }
  return msgs::SecondsToNs(extra);
}

}  // namespace sylva::sim
