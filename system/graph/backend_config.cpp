#include "system/graph/backend_config.hpp"

#include <cmath>
#include <initializer_list>

namespace sylva::graph {

bool ParseKernel(const std::string& name, Kernel* kind) {
  if (name == "none") {
    *kind = Kernel::kNone;
  } else if (name == "huber") {
    *kind = Kernel::kHuber;
  } else if (name == "cauchy") {
    *kind = Kernel::kCauchy;
  } else {
    return false;
  }
  return true;
}

const char* KernelName(Kernel kind) {
  switch (kind) {
    case Kernel::kHuber:
      return "huber";
    case Kernel::kCauchy:
      return "cauchy";
    case Kernel::kNone:
      break;
  }
  return "none";
}

namespace {

// "key: must be a positive number" unless v is finite and > 0.
std::string Positive(const char* key, double v) {
  return v > 0 && std::isfinite(v) ? std::string()
                                   : std::string(key) + ": must be a positive number";
}

// The first non-empty message, each prefixed with `section.`.
std::string First(const std::string& section, std::initializer_list<std::string> errors) {
  for (const std::string& e : errors) {
    if (e.empty()) continue;
    if (section.empty()) return e;
    std::string key = section;
    key += '.';
    key += e;
    return key;
  }
  return {};
}

}  // namespace

std::string OdometryFactorConfig::Validate() const {
  return First("", {Positive("sigma_rad", sigma_rad), Positive("sigma_m", sigma_m),
                    degenerate_scale >= 1 ? "" : "degenerate_scale: must be at least 1",
                    Positive("kernel_scale", kernel_scale)});
}

std::string ImuFactorConfig::Validate() const {
  return First("", {Positive("min_sigma_rad", min_sigma_rad), Positive("min_sigma_v", min_sigma_v),
                    Positive("min_sigma_m", min_sigma_m)});
}

std::string GpsConfig::Validate() const {
  return First("",
               {Positive("max_sigma_m", max_sigma_m), Positive("min_sigma_m", min_sigma_m),
                Positive("align_spread_m", align_spread_m), Positive("kernel_scale", kernel_scale),
                global_every >= 1 ? "" : "global_every: must be at least 1",
                antenna_in_body.allFinite() ? "" : "antenna_in_body: must be finite"});
}

std::string LoopClosureConfig::Validate() const {
  return First(
      "", {Positive("search_radius_m", search_radius_m),
           min_age_s >= 0 ? "" : "min_age_s: must be >= 0",
           neighbours >= 0 ? "" : "neighbours: must be >= 0", Positive("fitness_m2", fitness_m2),
           interval_s >= 0 ? "" : "interval_s: must be >= 0",
           Positive("max_correction_m", max_correction_m), Positive("sigma_m", sigma_m),
           Positive("sigma_rad", sigma_rad), Positive("kernel_scale", kernel_scale)});
}

std::string BackendConfig::Validate() const {
  return First("", {First("back_end",
                          {window_keyframes >= 2 ? "" : "window_keyframes: must be at least 2",
                           window_iterations >= 1 ? "" : "window_iterations: must be at least 1",
                           global_iterations >= 1 ? "" : "global_iterations: must be at least 1"}),
                    First("odometry_factors", {odometry_factors.Validate()}),
                    First("imu_factors", {imu_factors.Validate()}), First("gps", {gps.Validate()}),
                    First("loop_closure", {loop_closure.Validate()})});
}

}  // namespace sylva::graph
