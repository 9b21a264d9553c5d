#pragma once
// The world: built once from a forest, immutable afterwards. It holds the forest (with its
// material table), the Embree scene (LiDAR, lines of sight, clearance), the MuJoCo render model
// (forest geoms + a mocap UAV, for cameras) and the MuJoCo physics model (the UAV alone).

#include <memory>

#include "scenes/forest.hpp"
#include "sim/world/mujoco_support.hpp"
#include "sim/world/ray_caster.hpp"
#include "sim/world/render_model.hpp"
#include "sim/world/uav.hpp"

namespace sylva::sim {

struct WorldConfig {
  UavConfig uav;
  double physics_dt_s = 0.001;     // 1 kHz physics and ground truth
  double payload_pitch_deg = 30;   // docs/sensors.md: payload pitched 30 degrees for all flights
  bool build_render_model = true;  // the MuJoCo forest model (needed by cameras)
  RenderModelConfig render;
};

struct WorldBuildStats {
  double embree_seconds = 0;
  double render_model_seconds = 0;
  double physics_model_seconds = 0;
  std::size_t primitives = 0;         // the Embree scene: the forest's parts, exact
  std::size_t terrain_triangles = 0;  // and the terrain's triangles
  int render_geoms = 0;
  std::size_t render_triangles = 0;
};

class World {
 public:
  // Throws MujocoError / std::runtime_error when a part cannot be built.
  World(scenes::Forest forest, const WorldConfig& config);

  const scenes::Forest& forest() const { return forest_; }
  const std::vector<scenes::Material>& materials() const { return forest_.materials; }
  const RayCaster& rays() const { return *rays_; }
  const mjModel* render_model() const { return render_model_.get(); }  // may be null
  const mjModel* physics_model() const { return physics_model_.get(); }
  const WorldConfig& config() const { return config_; }
  const WorldBuildStats& build_stats() const { return stats_; }

  double GroundHeight(double x, double y) const { return forest_.terrain.Height(x, y); }
  // What a render-model geom is (null: not part of the forest).
  const RenderGeom* RenderGeomInfo(int geom) const;
  // The level-of-detail groups of the render model (RenderGeom::group indexes them).
  const std::vector<LodGroup>& render_groups() const { return render_groups_; }
  // The render model's surfaces (one object's parts of one material), by texel index.
  const std::vector<RenderSurface>& render_surfaces() const { return render_surfaces_; }

 private:
  scenes::Forest forest_;
  WorldConfig config_;
  std::unique_ptr<RayCaster> rays_;
  MjModelPtr render_model_;
  MjModelPtr physics_model_;
  std::vector<RenderGeom> render_geoms_;  // render geom id -> what it is
  std::vector<LodGroup> render_groups_;
  std::vector<RenderSurface> render_surfaces_;
  WorldBuildStats stats_;
};

}  // namespace sylva::sim
