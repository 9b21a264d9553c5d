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

TEST(RenderModel, EverySurfaceComesOnceFineAndOnceCoarse) {
  const scenes::Forest f = scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 40, 40, 3);
  const RenderMjcf r = BuildRenderMjcf(f, "");
  ASSERT_EQ(r.geom_material.size(), r.geom_object.size());
  ASSERT_EQ(r.geom_lod.size(), r.geom_object.size());
  ASSERT_EQ(r.geom_members.size(), r.geom_object.size());
  EXPECT_EQ(r.geom_object[0], 0u);
  EXPECT_EQ(r.geom_lod[0], Lod::kNone);
  // (object, material, lod) of single-object geoms; (object, part position) of tile members per lod.
  std::map<std::tuple<std::uint32_t, int, Lod>, int> single;
  std::map<Lod, std::multiset<std::tuple<std::uint32_t, double, double, double>>> members;
  for (std::size_t g = 1; g < r.geom_object.size(); ++g) {
    if (r.geom_object[g] == kTileObject) {
      ASSERT_FALSE(r.geom_members[g].empty());
      for (const TileMember& m : r.geom_members[g]) {
        EXPECT_EQ(m.part.material, r.geom_material[g]);  // a tile holds one material
        members[r.geom_lod[g]].insert({m.object, m.part.pos.x(), m.part.pos.y(), m.part.pos.z()});
      }
    } else {
      EXPECT_TRUE(r.geom_members[g].empty());
      ++single[{r.geom_object[g], r.geom_material[g], r.geom_lod[g]}];
    }
  }
  std::size_t small_parts = 0;
  for (const scenes::Object& o : f.objects) {
    for (const scenes::Part& p : o.parts) {
      if (Small(o)) {
        ++small_parts;
        for (Lod lod : {Lod::kFine, Lod::kCoarse}) EXPECT_EQ(members[lod].count({o.id, p.pos.x(), p.pos.y(), p.pos.z()}), 1u);
      } else {
        EXPECT_EQ((single[{o.id, p.material, Lod::kFine}]), 1) << "object " << o.id;
        EXPECT_EQ((single[{o.id, p.material, Lod::kCoarse}]), 1) << "object " << o.id;
      }
    }
  }
  EXPECT_GT(small_parts, 50u);  // the stand has understory: tiles were exercised
  EXPECT_EQ(members[Lod::kFine].size(), small_parts);

  // It loads, with one model geom per entry, and coarse is coarser.
  const MjModelPtr m = LoadMjcfString(r.xml, "render model", r.files);
  EXPECT_EQ(m->ngeom, static_cast<int>(r.geom_object.size()));
  int fine = 0, coarse = 0;
  for (int g = 1; g < m->ngeom; ++g) (r.geom_lod[g] == Lod::kFine ? fine : coarse) += m->mesh_facenum[m->geom_dataid[g]];
  EXPECT_LT(coarse, fine / 2);
  EXPECT_EQ(static_cast<std::size_t>(fine + coarse), r.triangles);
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
