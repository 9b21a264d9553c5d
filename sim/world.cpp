#include "sim/world.hpp"

#include <chrono>
#include <stdexcept>

#include "sim/render_model.hpp"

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

  if (config_.build_render_model) {
    t0 = std::chrono::steady_clock::now();
    RenderMjcf mjcf = BuildRenderMjcf(forest_, UavVisualMjcf(config_.uav, config_.payload_pitch_deg), config_.render);
    render_model_ = LoadMjcfString(mjcf.xml, "render model", mjcf.files);
    geom_object_ = std::move(mjcf.geom_object);
    geom_material_ = std::move(mjcf.geom_material);
    geom_lod_ = std::move(mjcf.geom_lod);
    geom_members_ = std::move(mjcf.geom_members);
    stats_.render_model_seconds = SecondsSince(t0);
    stats_.render_geoms = render_model_->ngeom;
    stats_.render_triangles = mjcf.triangles;
  }
  t0 = std::chrono::steady_clock::now();
  physics_model_ = LoadMjcfString(UavPhysicsMjcf(config_.uav, config_.physics_dt_s), "physics model");
  stats_.physics_model_seconds = SecondsSince(t0);
}

int World::MaterialOfRenderGeom(int geom) const {
  if (geom < 0 || geom >= static_cast<int>(geom_material_.size())) return -1;
  return geom_material_[geom];
}

std::int64_t World::ObjectAtRenderGeom(int geom, const Eigen::Vector3d& p) const {
  if (geom < 0 || geom >= static_cast<int>(geom_object_.size())) return -1;
  if (geom_object_[geom] != kTileObject) return geom_object_[geom];
  return NearestMember(geom_members_[geom], p);
}

Lod World::LodOfRenderGeom(int geom) const {
  if (geom < 0 || geom >= static_cast<int>(geom_lod_.size())) return Lod::kNone;
  return geom_lod_[geom];
}

std::int64_t World::ObjectOfRenderGeom(int geom) const {
  if (geom < 0 || geom >= static_cast<int>(geom_object_.size())) return -1;
  return geom_object_[geom];
}

}  // namespace sylva::sim
