#include "sim/world/world.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "random/rng.hpp"
#include "scenes/generator.hpp"
#include "scenes/mjcf.hpp"
#include "sim/world/render_model.hpp"

namespace sylva::sim {
namespace {

scenes::Forest SmallForest(std::uint64_t seed = 3) {
  return scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 40, 40, seed);
}

TEST(World, BuildsEmbreeRenderAndPhysicsModelsFromOneForest) {
  const scenes::Forest f = SmallForest();
  const std::size_t parts = f.PartCount();
  const World w(f, WorldConfig{});
  ASSERT_NE(w.render_model(), nullptr);
  ASSERT_NE(w.physics_model(), nullptr);
  const int uav_body = mj_name2id(w.render_model(), mjOBJ_BODY, "uav");
  ASSERT_GE(uav_body, 0);
  // Render model: the forest's meshes and the terrain's (render_model_test checks how they are
  // made) + the UAV's visual geoms (group 3).
  const RenderMjcf mjcf = BuildRenderMjcf(f, "");
  int forest_geoms = 0;
  for (int g = 0; g < w.render_model()->ngeom; ++g)
    forest_geoms += w.render_model()->geom_group[g] != 3;
  EXPECT_EQ(forest_geoms, static_cast<int>(mjcf.geoms.size()));
  EXPECT_EQ(w.build_stats().render_triangles, mjcf.triangles);
  EXPECT_EQ(w.RenderGeomInfo(forest_geoms - 1)->lod, -1);  // the terrain's tiles, last
  EXPECT_EQ(w.render_groups().size(), mjcf.groups.size());
  ASSERT_EQ(w.render_surfaces().size(), mjcf.surfaces.size());
  EXPECT_EQ(w.render_surfaces().front().object, 0u);  // the terrain
  EXPECT_EQ(w.render_surfaces()[1].object, f.objects.front().id);
  EXPECT_EQ(w.RenderGeomInfo(forest_geoms), nullptr);  // the UAV is not part of the forest
  // Far fewer geoms than parts: that is what makes the camera fast.
  EXPECT_LT(forest_geoms * 4, static_cast<int>(parts));
  // Physics model: the UAV alone, whatever the forest size.
  EXPECT_EQ(w.physics_model()->ngeom, 1);
  EXPECT_EQ(w.physics_model()->nbody, 2);
  EXPECT_DOUBLE_EQ(w.physics_model()->body_mass[1], w.config().uav.mass_kg);
  EXPECT_EQ(w.build_stats().primitives, parts);
}

TEST(World, TheWrittenMjcfLoadsInMujoco) {
  const scenes::Forest f = SmallForest();
  const auto dir = std::filesystem::temp_directory_path() / "sylva_world_test_mjcf";
  std::filesystem::create_directories(dir);
  scenes::WriteMjcf(f, dir.string());
  char error[1000] = {0};
  mjModel* m = mj_loadXML((dir / "scene.xml").c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  EXPECT_EQ(m->ngeom, static_cast<int>(f.PartCount()) + 1);
  EXPECT_EQ(m->nhfield, 1);
  EXPECT_EQ(m->hfield_nrow[0], f.terrain.ny);
  EXPECT_EQ(m->hfield_ncol[0], f.terrain.nx);
  mj_deleteModel(m);
  std::filesystem::remove_all(dir);
}

// Embree (the exact primitives, float rays; the terrain's triangles) and MuJoCo's mj_ray (the
// same primitives in double, hfield prisms) must see the same forest. Tolerance: 0.1 mm for the
// float ray stretched by the incidence angle (capped at 1/0.2); the hfield triangulates its cells
// as TessellateTerrain does. Only rays that graze a silhouette within float precision may hit in
// one and miss in the other: at most 0.2 % may disagree (none did when this was written).
TEST(World, EmbreeAndMjRayAgreeOnRandomRays) {
  const scenes::Forest f = SmallForest();
  const World w(f, WorldConfig{});
  // MuJoCo's model of the analytic primitives (what `sylva scene` writes): geom g >= 1 is part g
  // - 1.
  MjModelPtr model = LoadMjcfString(scenes::ForestToMjcf(f), "primitives",
                                    {{"terrain.hfield", scenes::TerrainHfield(f.terrain)}});
  const mjModel* m = model.get();
  std::vector<std::int64_t> geom_object{0};
  for (const auto& o : f.objects) geom_object.insert(geom_object.end(), o.parts.size(), o.id);
  MjDataPtr d(mj_makeData(m));
  mj_forward(m, d.get());
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};  // the forest, not the UAV (group 3)
  random::Rng rng(11, "world_test.rays");
  int agree = 0, hits = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Uniform(-15, 15), y = rng.Uniform(-15, 15);
    const Eigen::Vector3d o(x, y, w.GroundHeight(x, y) + rng.Uniform(0.5, 25));
    Eigen::Vector3d dir(rng.Normal(), rng.Normal(), rng.Normal());
    dir.normalize();
    const RayHit e = w.rays().Cast(o, dir, 0.0, 200.0);
    int geom = -1;
    const mjtNum pnt[3] = {o.x(), o.y(), o.z()}, vec[3] = {dir.x(), dir.y(), dir.z()};
    double md = mj_ray(m, d.get(), pnt, vec, groups, 1, -1, &geom);
    if (md > 200.0) md = -1;
    if (!e.hit && md < 0) {
      ++agree;
      continue;
    }
    if (e.hit && md >= 0) {
      ++hits;
      const double cos_inc = std::max(std::abs(e.normal.dot(dir)), 0.2);
      if (std::abs(e.distance - md) <= 1e-4 / cos_inc && geom >= 0 &&
          geom_object.at(geom) == e.object_id)
        ++agree;
    }
  }
  EXPECT_GE(agree, 0.998 * n) << "hits in both: " << hits;
  EXPECT_GT(hits, 300);  // the test must exercise hits, not just misses into the sky
}

}  // namespace
}  // namespace sylva::sim
