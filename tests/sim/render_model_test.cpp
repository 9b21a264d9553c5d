#include "sim/render_model.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "scenes/generator.hpp"
#include "sim/mujoco_support.hpp"
#include "test_forests.hpp"

namespace sylva::sim {
namespace {

bool Small(const scenes::Object& o) {
  return o.cls == scenes::SemanticClass::kFuel || o.cls == scenes::SemanticClass::kRock;
}

TEST(RenderModel, EverySurfaceComesAtEveryLevelOnceForEachPass) {
  const scenes::Forest f = scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 40, 40, 3);
  const RenderModelConfig config;
  const int levels = static_cast<int>(config.levels.size());
  const RenderMjcf r = BuildRenderMjcf(f, "", config);
  ASSERT_FALSE(r.geoms.empty());
  EXPECT_EQ(r.geoms[0].object, 0u);  // the terrain: both passes, every distance
  EXPECT_EQ(r.geoms[0].lod, -1);
  EXPECT_EQ(r.geoms[0].passes, kBothPasses);
  // Truth pass: (object, lod) of single-object geoms, and (object, part position) of small-object
  // tile members per lod. Colour pass: (tile geom, lod) per material.
  std::map<std::pair<std::uint32_t, int>, int> truth;
  std::map<int, std::multiset<std::tuple<std::uint32_t, double, double, double>>> members;
  std::map<std::pair<int, std::uint16_t>, int> colour_per_group_material;  // per lod 0 only
  for (std::size_t g = 1; g < r.geoms.size(); ++g) {
    const RenderGeom& geom = r.geoms[g];
    ASSERT_GE(geom.lod, 0);
    ASSERT_LT(geom.lod, levels);
    ASSERT_GE(geom.group, 0);
    ASSERT_LT(geom.group, static_cast<int>(r.groups.size()));
    if (!geom.members.empty()) {
      EXPECT_EQ(geom.object, kTileObject);
      EXPECT_EQ(geom.passes, kBothPasses);
      for (const TileMember& m : geom.members) {
        EXPECT_EQ(m.part.material, geom.material);  // a tile holds one material
        members[geom.lod].insert({m.object, m.part.pos.x(), m.part.pos.y(), m.part.pos.z()});
        // The group's box holds the part.
        const auto [lo, hi] = scenes::PartBounds(m.part);
        EXPECT_TRUE((lo.array() >= r.groups[geom.group].lo.array() - 1e-9).all());
        EXPECT_TRUE((hi.array() <= r.groups[geom.group].hi.array() + 1e-9).all());
      }
    } else if (geom.passes == kTruthPass) {
      EXPECT_NE(geom.object, kTileObject);
      ++truth[{geom.object, geom.lod}];
    } else {
      EXPECT_EQ(geom.passes, kColourPass);
      EXPECT_EQ(geom.object, kTileObject);
      EXPECT_NE(geom.material, kMixedMaterial);
      if (geom.lod == 0) ++colour_per_group_material[{geom.group, geom.material}];
    }
  }
  std::size_t small_parts = 0, objects = 0;
  for (const scenes::Object& o : f.objects) {
    if (Small(o)) {
      for (const scenes::Part& p : o.parts) {
        ++small_parts;
        for (int lod = 0; lod < levels; ++lod) EXPECT_EQ(members[lod].count({o.id, p.pos.x(), p.pos.y(), p.pos.z()}), 1u);
      }
      continue;
    }
    ++objects;
    for (int lod = 0; lod < levels; ++lod) EXPECT_EQ((truth[{o.id, lod}]), 1) << "object " << o.id << " lod " << lod;
  }
  EXPECT_GT(small_parts, 50u);  // the stand has understory: tiles were exercised
  EXPECT_EQ(members[0].size(), small_parts);
  for (const auto& [key, n] : colour_per_group_material) EXPECT_EQ(n, 1);  // one colour geom per tile and material
  // The colour pass draws far fewer geoms than there are objects.
  EXPECT_LT(colour_per_group_material.size(), objects / 2);

  // It loads, with one model geom per entry; each level is coarser than the one before, and the
  // colour tiles hold the same triangles as the objects' Truth geoms.
  const MjModelPtr m = LoadMjcfString(r.xml, "render model", r.files);
  ASSERT_EQ(m->ngeom, static_cast<int>(r.geoms.size()));
  std::vector<long> truth_tris(levels, 0), colour_tris(levels, 0);
  long all = 0;
  for (int g = 1; g < m->ngeom; ++g) {
    const long n = m->mesh_facenum[m->geom_dataid[g]];
    all += n;
    if (r.geoms[g].passes == kTruthPass) truth_tris[r.geoms[g].lod] += n;
    if (r.geoms[g].passes == kColourPass) colour_tris[r.geoms[g].lod] += n;
  }
  for (int lod = 0; lod < levels; ++lod) {
    EXPECT_EQ(truth_tris[lod], colour_tris[lod]) << "lod " << lod;
    if (lod > 0) {
      EXPECT_LT(truth_tris[lod], truth_tris[lod - 1] * 3 / 4) << "lod " << lod;
    }
  }
  EXPECT_EQ(static_cast<std::size_t>(all), r.triangles);
}

TEST(RenderModel, HiddenTrianglesAreLeftOut) {
  // Two overlapping spheres of one object: a fine level's triangles deep inside the other sphere
  // are dropped, so the object has fewer triangles than its two spheres apart. A sphere sunk
  // under the ground loses its buried half.
  scenes::Forest f = testing::FlatForest(40);
  const std::uint16_t leaf = f.MaterialIndex("foliage_broadleaf");
  testing::AddObject(&f, scenes::SemanticClass::kCanopy, "crown", scenes::EllipsoidPart({0, 0, 5}, {1, 1, 1}, 0, leaf));
  f.objects.back().parts.push_back(scenes::EllipsoidPart({0.5, 0, 5}, {1, 1, 1}, 0, leaf));
  testing::AddObject(&f, scenes::SemanticClass::kCanopy, "sunk", scenes::EllipsoidPart({8, 8, 0}, {1, 1, 1}, 0, leaf));
  RenderModelConfig config;
  config.levels = {{0.02, 6, 64}};
  const RenderMjcf r = BuildRenderMjcf(f, "", config);
  TriangleMesh alone;
  TessellatePart(scenes::EllipsoidPart({0, 0, 5}, {1, 1, 1}, 0, leaf), 0, config.levels[0], &alone);
  const MjModelPtr m = LoadMjcfString(r.xml, "render model", r.files);
  std::map<std::uint32_t, long> tris;
  for (int g = 1; g < m->ngeom; ++g) {
    if (r.geoms[g].passes == kTruthPass) tris[r.geoms[g].object] += m->mesh_facenum[m->geom_dataid[g]];
  }
  const long sphere = static_cast<long>(alone.num_triangles());
  ASSERT_EQ(tris.size(), 2u);  // a wholly buried object would have none
  EXPECT_LT(tris.begin()->second, 2 * sphere * 85 / 100);  // the overlap lens is gone from both
  EXPECT_GT(tris.begin()->second, sphere);                 // the outer shells stay
  EXPECT_LT(tris.rbegin()->second, sphere * 60 / 100);     // the buried half is gone

  // A wholly buried object gets no geom at all (MuJoCo refuses a mesh without faces).
  testing::AddObject(&f, scenes::SemanticClass::kCanopy, "buried", scenes::EllipsoidPart({-8, -8, -3}, {1, 1, 1}, 0, leaf));
  const RenderMjcf buried = BuildRenderMjcf(f, "", config);
  for (const RenderGeom& g : buried.geoms) EXPECT_NE(g.object, f.objects.back().id);
  EXPECT_EQ(LoadMjcfString(buried.xml, "render model", buried.files)->ngeom, static_cast<int>(buried.geoms.size()));
}

TEST(RenderModel, PartDistanceIsExactOnSpheresCapsulesAndCylinders) {
  const scenes::Part sphere = scenes::EllipsoidPart({1, 2, 3}, {0.5, 0.5, 0.5}, 0.3, 0);
  EXPECT_NEAR(PartDistance(sphere, {1, 2, 4}), 0.5, 1e-12);
  EXPECT_NEAR(PartDistance(sphere, {1.25, 2, 3}), -0.25, 1e-12);
  const scenes::Part capsule = scenes::SegmentPart(scenes::Shape::kCapsule, {0, 0, 0}, {0, 0, 2}, 0.1, 0);
  EXPECT_NEAR(PartDistance(capsule, {0.5, 0, 1}), 0.4, 1e-12);
  EXPECT_NEAR(PartDistance(capsule, {0, 0, 2.6}), 0.5, 1e-12);  // beyond the cap
  const scenes::Part cylinder = scenes::SegmentPart(scenes::Shape::kCylinder, {0, 0, 0}, {0, 0, 2}, 0.1, 0);
  EXPECT_NEAR(PartDistance(cylinder, {0, 0, 2.6}), 0.6, 1e-12);   // above the flat end
  EXPECT_NEAR(PartDistance(cylinder, {0.4, 0, 2.4}), 0.5, 1e-12);  // off the rim: 0.3-0.4-0.5
  EXPECT_NEAR(PartDistance(cylinder, {0.05, 0, 1}), -0.05, 1e-12);
  // An elongated ellipsoid: first-order distance, close to the truth near the surface.
  const scenes::Part ellipsoid = scenes::EllipsoidPart({0, 0, 0}, {2, 1, 0.5}, 0, 0);
  EXPECT_NEAR(PartDistance(ellipsoid, {2.1, 0, 0}), 0.1, 0.01);
  EXPECT_NEAR(PartDistance(ellipsoid, {0, 0, 0.55}), 0.05, 0.01);
}

TEST(RenderModel, NearestMemberFindsTheObjectWhoseSurfaceIsSeen) {
  const auto member = [](std::uint32_t object, const scenes::Part& p) {
    const auto [lo, hi] = scenes::PartBounds(p);
    return TileMember{object, p, 0.5 * (lo + hi), 0.5 * (hi - lo).norm()};
  };
  // A tuft of grass inside a shrub's reach and a rock beside it.
  const std::vector<TileMember> tile = {
      member(7, scenes::EllipsoidPart({0, 0, 0.5}, {0.8, 0.8, 0.5}, 0, 0)),
      member(8, scenes::EllipsoidPart({0.9, 0, 0.2}, {0.15, 0.15, 0.2}, 0, 0)),
      member(9, scenes::EllipsoidPart({3, 0, 0.3}, {0.4, 0.4, 0.3}, 0, 0)),
  };
  EXPECT_EQ(NearestMember(tile, {0, 0, 1.0}), 7u);      // on the shrub's top
  EXPECT_EQ(NearestMember(tile, {1.05, 0, 0.2}), 8u);   // on the grass, which pokes out of the shrub
  EXPECT_EQ(NearestMember(tile, {2.62, 0, 0.3}), 9u);   // a coarse facet, 2 cm inside the rock
  EXPECT_EQ(NearestMember(tile, {6, 0, 0.3}), 9u);      // far from everything: the nearest sphere
}

}  // namespace
}  // namespace sylva::sim
