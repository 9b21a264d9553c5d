#include "sim/world/world.hpp"

#include <chrono>
#include <stdexcept>

#include "sim/world/render_model.hpp"

namespace sylva::sim {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

World::World(scenes::Forest forest, const WorldConfig& config)
    : forest_(std::move(forest)), config_(config) {
  if (std::string err = config_.uav.Validate(); !err.empty())
    throw std::invalid_argument("uav." + err);
  InstallMujocoHandlers();

  auto t0 = std::chrono::steady_clock::now();
  rays_ = std::make_unique<RayCaster>(forest_);
  stats_.embree_seconds = SecondsSince(t0);
  stats_.primitives = rays_->stats().primitives;
  stats_.terrain_triangles = rays_->stats().terrain_triangles;

  if (config_.build_render_model) {
    t0 = std::chrono::steady_clock::now();
    RenderMjcf mjcf = BuildRenderMjcf(
        forest_, UavVisualMjcf(config_.uav, config_.payload_pitch_deg), config_.render);
    render_model_ = LoadMjcfString(mjcf.xml, "render model", mjcf.files);
    render_geoms_ = std::move(mjcf.geoms);
    render_groups_ = std::move(mjcf.groups);
    render_surfaces_ = std::move(mjcf.surfaces);
    stats_.render_model_seconds = SecondsSince(t0);
    stats_.render_geoms = render_model_->ngeom;
    stats_.render_triangles = mjcf.triangles;
  }
  t0 = std::chrono::steady_clock::now();
  physics_model_ =
      LoadMjcfString(UavPhysicsMjcf(config_.uav, config_.physics_dt_s), "physics model");
  stats_.physics_model_seconds = SecondsSince(t0);
}

const RenderGeom* World::RenderGeomInfo(int geom) const {
  return geom >= 0 && geom < static_cast<int>(render_geoms_.size()) ? &render_geoms_[geom]
                                                                    : nullptr;
}

}  // namespace sylva::sim
