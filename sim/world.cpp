#include "sim/world.hpp"

#include <chrono>
#include <stdexcept>

#include "scenes/mjcf.hpp"

namespace sylva::sim {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

World::World(scenes::Forest forest, const WorldConfig& config)
    : forest_(std::move(forest)), config_(config) {
  if (std::string err = config_.uav.Validate(); !err.empty()) throw std::invalid_argument("uav." + err);
  InstallMujocoHandlers();

  auto t0 = std::chrono::steady_clock::now();
  rays_ = std::make_unique<RayCaster>(forest_, config_.tessellation);
  stats_.embree_seconds = SecondsSince(t0);
  stats_.triangles = rays_->stats().triangles;

  geom_object_.push_back(0);  // geom 0: terrain
  geom_material_.push_back(forest_.terrain.material);
  for (const auto& o : forest_.objects) {
    geom_object_.insert(geom_object_.end(), o.parts.size(), o.id);
    for (const auto& p : o.parts) geom_material_.push_back(p.material);
  }

  if (config_.build_render_model) {
    t0 = std::chrono::steady_clock::now();
    scenes::MjcfOptions opt;
    opt.extra_worldbody = UavVisualMjcf(config_.uav, config_.payload_pitch_deg);
    render_model_ = LoadMjcfString(scenes::ForestToMjcf(forest_, opt), "render model",
                                   {{opt.hfield_file, scenes::TerrainHfield(forest_.terrain)}});
    stats_.render_model_seconds = SecondsSince(t0);
    stats_.render_geoms = render_model_->ngeom;
  }
  t0 = std::chrono::steady_clock::now();
  physics_model_ = LoadMjcfString(UavPhysicsMjcf(config_.uav, config_.physics_dt_s), "physics model");
  stats_.physics_model_seconds = SecondsSince(t0);
}

int World::MaterialOfRenderGeom(int geom) const {
  if (geom < 0 || geom >= static_cast<int>(geom_material_.size())) return -1;
  return geom_material_[geom];
}

std::int64_t World::ObjectOfRenderGeom(int geom) const {
  if (geom < 0 || geom >= static_cast<int>(geom_object_.size())) return -1;
  return geom_object_[geom];
}

}  // namespace sylva::sim
