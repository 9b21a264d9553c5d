#include "sim/world/render_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "scenes/generator.hpp"
#include "sim/world/mujoco_support.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

// The surface index of a texel coordinate pair.
std::size_t SurfaceAt(const RenderMjcf& r, const float* texcoord) {
  const std::size_t height = (r.surfaces.size() + r.texture_width - 1) / r.texture_width;
  const auto col = static_cast<std::size_t>(texcoord[0] * r.texture_width),
             row = static_cast<std::size_t>(texcoord[1] * height);
  return row * r.texture_width + col;
}

// Triangles per object at level `lod`, by the surface of each face's first vertex.
std::map<std::uint32_t, long> TrianglesPerObject(const mjModel* m, const RenderMjcf& r, int lod) {
  std::map<std::uint32_t, long> tris;
  for (int g = 0; g < m->ngeom; ++g) {
    if (r.geoms[g].lod != lod) continue;
    const int mesh = m->geom_dataid[g];
    for (int f = 0; f < m->mesh_facenum[mesh]; ++f) {
      const int v = m->mesh_face[3 * (m->mesh_faceadr[mesh] + f)];
      ++tris[r.surfaces.at(SurfaceAt(r, &m->mesh_texcoord[2 * (m->mesh_texcoordadr[mesh] + v)]))
                 .object];
    }
  }
  return tris;
}

TEST(RenderModel, EveryTileIsOneGeomPerLevelAndEverySurfaceATexel) {
  const scenes::Forest f =
      scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 40, 40, 3);
  const RenderModelConfig config;
  const int levels = static_cast<int>(config.levels.size());
  const RenderMjcf r = BuildRenderMjcf(f, "", config);
  ASSERT_FALSE(r.geoms.empty());
  std::set<std::pair<int, int>> group_lod;
  std::set<int> terrain_groups;
  int terrain_geoms = 0;
  for (std::size_t g = 0; g < r.geoms.size(); ++g) {
    ASSERT_GE(r.geoms[g].group, 0);
    ASSERT_LT(r.geoms[g].group, static_cast<int>(r.groups.size()));
    EXPECT_TRUE(group_lod.insert({r.geoms[g].group, r.geoms[g].lod}).second)
        << "two geoms of one tile and level";
    if (r.geoms[g].lod < 0) {  // the terrain's tiles: every distance, each a group of its own
      ++terrain_geoms;
      terrain_groups.insert(r.geoms[g].group);
      continue;
    }
    ASSERT_LT(r.geoms[g].lod, levels);
  }
  EXPECT_EQ(terrain_geoms, 4);  // 40 m of terrain in 20 m tiles
  EXPECT_EQ(terrain_groups.size(), 4u);
  for (std::size_t g = 0; g < r.geoms.size(); ++g) {
    EXPECT_TRUE(r.geoms[g].lod < 0 || !terrain_groups.count(r.geoms[g].group))
        << "a forest tile in a terrain tile's group";
  }
  // One surface for the terrain and for each object's parts of each material, and no other.
  std::set<std::pair<std::uint32_t, std::uint16_t>> expected = {{0, f.terrain.material}}, surfaces;
  std::size_t objects = 0;
  for (const scenes::Object& o : f.objects) {
    objects += !o.parts.empty();
    for (const scenes::Part& p : o.parts) expected.insert({o.id, p.material});
  }
  for (const RenderSurface& s : r.surfaces)
    EXPECT_TRUE(surfaces.insert({s.object, s.material}).second);
  EXPECT_EQ(surfaces, expected);
  // The colour pass draws far fewer geoms than there are objects, per level.
  EXPECT_LT(r.geoms.size(), objects * levels / 4);

  // It loads, with one model geom per entry, and three surface textures: each texel's albedo (over
  // the scale), its R, G, NIR, and its own index encoded.
  const MjModelPtr m = LoadMjcfString(r.xml, "render model", r.files);
  ASSERT_EQ(m->ngeom, static_cast<int>(r.geoms.size()));
  const int rgb = mj_name2id(m.get(), mjOBJ_TEXTURE, kColourTexture),
            rgn = mj_name2id(m.get(), mjOBJ_TEXTURE, kRgnTexture),
            id = mj_name2id(m.get(), mjOBJ_TEXTURE, kTruthTexture);
  ASSERT_GE(rgb, 0);
  ASSERT_GE(rgn, 0);
  ASSERT_GE(id, 0);
  ASSERT_EQ(m->tex_width[id], r.texture_width);
  ASSERT_GE(static_cast<std::size_t>(m->tex_width[id]) * m->tex_height[id], r.surfaces.size());
  for (std::size_t i = 0; i < r.surfaces.size(); ++i) {
    const scenes::Material& mat = f.materials[r.surfaces[i].material];
    const mjtByte* c = &m->tex_rgb[m->tex_adr[rgb] + 3 * i];
    const mjtByte* n = &m->tex_rgb[m->tex_adr[rgn] + 3 * i];
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_NEAR(c[ch] / 255.0 * r.albedo_scale, mat.rgb[ch], 0.5 / 255) << i;
    EXPECT_NEAR(n[2] / 255.0 * r.albedo_scale, mat.nir, 0.5 / 255) << i;
    EXPECT_EQ(DecodeSurface(&m->tex_rgb[m->tex_adr[id] + 3 * i]), static_cast<std::int64_t>(i));
  }
  // Every vertex sits on its surface's texel centre; every object with parts has triangles at
  // every level (but those whose every part the level leaves out as too thin), and each level is
  // coarser than the one before.
  std::vector<long> tris(levels, 0);
  for (int lod = 0; lod < levels; ++lod) {
    const std::map<std::uint32_t, long> per_object = TrianglesPerObject(m.get(), r, lod);
    std::size_t drawn = 0;
    for (const scenes::Object& o : f.objects) {
      drawn += std::any_of(o.parts.begin(), o.parts.end(), [&](const scenes::Part& p) {
        const double diameter =
            2 * (p.shape == scenes::Shape::kEllipsoid ? p.size.maxCoeff() : p.size[0]);
        return lod == 0 || diameter > config.detail_fraction * config.levels[lod].max_error_m;
      });
    }
    EXPECT_GT(drawn, objects * 9 / 10) << "lod " << lod;
    EXPECT_EQ(per_object.size(), drawn) << "lod " << lod;
    for (const auto& [object, n] : per_object) tris[lod] += n;
    if (lod > 0) {
      EXPECT_LT(tris[lod], tris[lod - 1] * 9 / 10) << "lod " << lod;
    }
  }
  EXPECT_LT(tris[levels - 1], tris[0] / 4);  // the coarsest, against the finest
  const std::size_t height = (r.surfaces.size() + r.texture_width - 1) / r.texture_width;
  for (int v = 0; v < m->nmeshtexvert; ++v) {
    const float* tc = &m->mesh_texcoord[2 * v];
    EXPECT_NEAR(tc[0] * r.texture_width - std::floor(tc[0] * r.texture_width), 0.5, 1e-3);
    EXPECT_NEAR(tc[1] * height - std::floor(tc[1] * height), 0.5, 1e-3);
    ASSERT_LT(SurfaceAt(r, tc), r.surfaces.size());
  }
  long all = 0;
  for (long n : tris) all += n;
  for (int g = 0; g < m->ngeom; ++g)
    all += r.geoms[g].lod < 0 ? m->mesh_facenum[m->geom_dataid[g]] : 0;
  EXPECT_EQ(static_cast<std::size_t>(all), r.triangles);
}

TEST(RenderModel, PartsThinnerThanHalfALevelsErrorAreLeftOutOfIt) {
  // A 6 cm branch is thinner than half the chord error of levels 2 to 4 (13, 20 and 32 cm), not of
  // levels 0 and 1 (5 and 8 cm); a 20 cm stem is thicker than half of any; a 3.6 cm ball is thinner
  // than half of levels 1 to 4. The finest level keeps them all, and so does every level without
  // detail culling.
  scenes::Forest f = testing::FlatForest(40);
  const std::uint32_t branch = testing::AddObject(
      &f, scenes::SemanticClass::kCanopy, "branch",
      scenes::SegmentPart(scenes::Shape::kCapsule, {2, 2, 3}, {4, 2, 3}, 0.03, 0));
  const std::uint32_t stem = testing::AddObject(
      &f, scenes::SemanticClass::kTrunk, "stem",
      scenes::SegmentPart(scenes::Shape::kCylinder, {8, 8, 0}, {8, 8, 5}, 0.1, 0));
  const std::uint32_t ball = testing::AddEllipsoid(&f, {12, 2, 3}, {0.018, 0.018, 0.015});
  for (double fraction : {0.5, 0.0}) {
    RenderModelConfig config;
    config.detail_fraction = fraction;
    ASSERT_EQ(config.levels.size(), 5u);
    const RenderMjcf r = BuildRenderMjcf(f, "", config);
    const MjModelPtr m = LoadMjcfString(r.xml, "render model", r.files);
    for (int lod = 0; lod < 5; ++lod) {
      const std::map<std::uint32_t, long> per_object = TrianglesPerObject(m.get(), r, lod);
      const std::string where =
          "fraction " + std::to_string(fraction) + " lod " + std::to_string(lod);
      EXPECT_EQ(per_object.count(branch), fraction == 0 || lod < 2 ? 1u : 0u) << where;
      EXPECT_EQ(per_object.count(stem), 1u) << where;
      EXPECT_EQ(per_object.count(ball), fraction == 0 || lod < 1 ? 1u : 0u) << where;
    }
  }
}

TEST(RenderModel, TheTerrainIsTheLiDARsTriangulationInClosedTiles) {
  // The camera's ground is the LiDAR's: every cell's two triangles, on the grid's own points.
  // Each tile is a closed mesh (MuJoCo places a mesh by its volume, and a flat sheet has none).
  const scenes::Forest f =
      scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 40, 40, 3);
  ASSERT_GT(f.terrain.MaxHeight() - f.terrain.MinHeight(), 0.1);  // relief to get right
  const RenderMjcf r = BuildRenderMjcf(f, "");
  const MjModelPtr m = LoadMjcfString(r.xml, "render model", r.files);
  EXPECT_EQ(m->nhfield, 0);
  const TriangleMesh lidar = TessellateTerrain(f.terrain);
  using Key = std::array<long, 9>;  // a triangle's corners in mm, rotated to start at the least
  const auto key = [](const std::array<Eigen::Vector3d, 3>& v) {
    std::array<std::array<long, 3>, 3> mm;
    for (int i = 0; i < 3; ++i) {
      for (int c = 0; c < 3; ++c) mm[i][c] = std::lround(1000 * v[i][c]);
    }
    const int first = static_cast<int>(std::min_element(mm.begin(), mm.end()) - mm.begin());
    Key k;
    for (int i = 0; i < 3; ++i) {
      for (int c = 0; c < 3; ++c) k[3 * i + c] = mm[(first + i) % 3][c];
    }
    return k;
  };
  std::set<Key> expected, drawn;
  for (std::size_t t = 0; t < lidar.num_triangles(); ++t) {
    std::array<Eigen::Vector3d, 3> v;
    for (int i = 0; i < 3; ++i) {
      const float* p = &lidar.vertices[3 * lidar.indices[3 * t + i]];
      v[i] = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    expected.insert(key(v));
  }
  int tiles = 0;
  std::map<int, Eigen::Vector3d> lo, hi;  // of each tile's vertices
  for (int g = 0; g < m->ngeom; ++g) {
    if (r.geoms[g].lod >= 0) continue;
    ++tiles;
    EXPECT_GT(m->geom_rbound[g], 1.0) << g;
    const int mesh = m->geom_dataid[g];
    const Eigen::Quaterniond q(m->geom_quat[4 * g], m->geom_quat[4 * g + 1],
                               m->geom_quat[4 * g + 2], m->geom_quat[4 * g + 3]);
    const Eigen::Vector3d pos(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]);
    for (int face = 0; face < m->mesh_facenum[mesh]; ++face) {
      std::array<Eigen::Vector3d, 3> v;
      for (int i = 0; i < 3; ++i) {
        const float* p = &m->mesh_vert[3 * (m->mesh_vertadr[mesh] +
                                            m->mesh_face[3 * (m->mesh_faceadr[mesh] + face) + i])];
        v[i] = pos + q * Eigen::Vector3d(p[0], p[1], p[2]);
        // Inside its group's box, by which the camera culls it.
        const LodGroup& box = r.groups.at(r.geoms[g].group);
        EXPECT_TRUE(
            ((v[i].array() >= box.lo.array() - 1e-4) && (v[i].array() <= box.hi.array() + 1e-4))
                .all())
            << g;
        lo[g] = lo.count(g) ? lo[g].cwiseMin(v[i]) : v[i],
        hi[g] = hi.count(g) ? hi[g].cwiseMax(v[i]) : v[i];
      }
      if ((v[1] - v[0]).cross(v[2] - v[0]).normalized().z() > 0.1)
        drawn.insert(key(v));  // facing up: the ground, not a wall
    }
  }
  EXPECT_EQ(tiles, 4);             // 40 m in 20 m tiles
  for (const auto& [g, l] : lo) {  // the boxes are tight
    const LodGroup& box = r.groups.at(r.geoms[g].group);
    EXPECT_LT((l - box.lo).cwiseAbs().maxCoeff(), 1e-4) << g;
    EXPECT_LT((hi[g] - box.hi).cwiseAbs().maxCoeff(), 1e-4) << g;
  }
  EXPECT_EQ(drawn.size(), expected.size());
  std::size_t missing = 0;
  for (const Key& k : expected) missing += drawn.count(k) == 0;
  EXPECT_EQ(missing, 0u);
}

TEST(RenderModel, SurfaceIdsRoundTripAndNeverUseAFullChannel) {
  for (std::size_t i :
       {std::size_t{0}, std::size_t{253}, std::size_t{254}, std::size_t{255}, std::size_t{65024},
        std::size_t{65025}, std::size_t{1234567}, std::size_t{16581373}}) {
    const std::array<std::uint8_t, 3> c = EncodeSurface(i);
    for (std::uint8_t v : c) EXPECT_LT(v, 255);
    EXPECT_EQ(DecodeSurface(c.data()), static_cast<std::int64_t>(i));
  }
  const std::uint8_t black[3] = {0, 0, 0}, terrain[3] = {255, 255, 255}, agent[3] = {255, 0, 0};
  EXPECT_EQ(DecodeSurface(black), -1);
  EXPECT_EQ(DecodeSurface(terrain), -1);
  EXPECT_EQ(DecodeSurface(agent), -1);
}

TEST(RenderModel, HiddenTrianglesAreLeftOut) {
  // Two overlapping spheres of one object: a fine level's triangles deep inside the other sphere
  // are dropped, so the object has fewer triangles than its two spheres apart. A sphere sunk
  // under the ground loses its buried half.
  scenes::Forest f = testing::FlatForest(40);
  const std::uint16_t leaf = f.MaterialIndex("foliage_broadleaf");
  testing::AddObject(&f, scenes::SemanticClass::kCanopy, "crown",
                     scenes::EllipsoidPart({0, 0, 5}, {1, 1, 1}, 0, leaf));
  f.objects.back().parts.push_back(scenes::EllipsoidPart({0.5, 0, 5}, {1, 1, 1}, 0, leaf));
  testing::AddObject(&f, scenes::SemanticClass::kCanopy, "sunk",
                     scenes::EllipsoidPart({8, 8, 0}, {1, 1, 1}, 0, leaf));
  RenderModelConfig config;
  config.levels = {{0.02, 6, 64}};
  const RenderMjcf r = BuildRenderMjcf(f, "", config);
  TriangleMesh alone;
  TessellatePart(scenes::EllipsoidPart({0, 0, 5}, {1, 1, 1}, 0, leaf), config.levels[0], &alone);
  const MjModelPtr m = LoadMjcfString(r.xml, "render model", r.files);
  const std::map<std::uint32_t, long> tris = TrianglesPerObject(m.get(), r, 0);
  const long sphere = static_cast<long>(alone.num_triangles());
  ASSERT_EQ(tris.size(), 2u);                              // a wholly buried object would have none
  EXPECT_LT(tris.begin()->second, 2 * sphere * 85 / 100);  // the overlap lens is gone from both
  EXPECT_GT(tris.begin()->second, sphere);                 // the outer shells stay
  EXPECT_LT(tris.rbegin()->second, sphere * 60 / 100);     // the buried half is gone

  // A wholly buried object, alone in its tile, gets no geom at all (MuJoCo refuses a mesh without
  // faces).
  testing::AddObject(&f, scenes::SemanticClass::kCanopy, "buried",
                     scenes::EllipsoidPart({-8, -8, -3}, {1, 1, 1}, 0, leaf));
  const RenderMjcf buried = BuildRenderMjcf(f, "", config);
  EXPECT_EQ(buried.geoms.size(), r.geoms.size());
  EXPECT_EQ(LoadMjcfString(buried.xml, "render model", buried.files)->ngeom,
            static_cast<int>(buried.geoms.size()));
}

TEST(RenderModel, PartDistanceIsExactOnSpheresCapsulesAndCylinders) {
  const scenes::Part sphere = scenes::EllipsoidPart({1, 2, 3}, {0.5, 0.5, 0.5}, 0.3, 0);
  EXPECT_NEAR(PartDistance(sphere, {1, 2, 4}), 0.5, 1e-12);
  EXPECT_NEAR(PartDistance(sphere, {1.25, 2, 3}), -0.25, 1e-12);
  const scenes::Part capsule =
      scenes::SegmentPart(scenes::Shape::kCapsule, {0, 0, 0}, {0, 0, 2}, 0.1, 0);
  EXPECT_NEAR(PartDistance(capsule, {0.5, 0, 1}), 0.4, 1e-12);
  EXPECT_NEAR(PartDistance(capsule, {0, 0, 2.6}), 0.5, 1e-12);  // beyond the cap
  const scenes::Part cylinder =
      scenes::SegmentPart(scenes::Shape::kCylinder, {0, 0, 0}, {0, 0, 2}, 0.1, 0);
  EXPECT_NEAR(PartDistance(cylinder, {0, 0, 2.6}), 0.6, 1e-12);    // above the flat end
  EXPECT_NEAR(PartDistance(cylinder, {0.4, 0, 2.4}), 0.5, 1e-12);  // off the rim: 0.3-0.4-0.5
  EXPECT_NEAR(PartDistance(cylinder, {0.05, 0, 1}), -0.05, 1e-12);
  // An elongated ellipsoid: first-order distance, close to the truth near the surface.
  const scenes::Part ellipsoid = scenes::EllipsoidPart({0, 0, 0}, {2, 1, 0.5}, 0, 0);
  EXPECT_NEAR(PartDistance(ellipsoid, {2.1, 0, 0}), 0.1, 0.01);
  EXPECT_NEAR(PartDistance(ellipsoid, {0, 0, 0.55}), 0.05, 0.01);
}

// A camera at the origin looking along world +x (OpenCV: x right = world -y, y down = world -z)
// whose view is narrow: 14 degrees either side of the axis, each way.
struct NarrowView {
  Eigen::Matrix3d R_cam_world;
  std::array<Eigen::Vector3d, 4> planes = {
      Eigen::Vector3d(1, 0, 0.25).normalized(), Eigen::Vector3d(-1, 0, 0.25).normalized(),
      Eigen::Vector3d(0, 1, 0.25).normalized(), Eigen::Vector3d(0, -1, 0.25).normalized()};
  NarrowView() { R_cam_world << 0, -1, 0, 0, 0, -1, 1, 0, 0; }
  bool Sees(const Eigen::Vector3d& world) const {
    const Eigen::Vector3d p = R_cam_world * world;
    for (const Eigen::Vector3d& n : planes) {
      if (n.dot(p) < 0) return false;
    }
    return true;
  }
};

TEST(LodGroup, NearestDepthInViewIsTheLeastDepthOfTheBoxPartSeen) {
  const NarrowView v;
  const Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  const double inf = std::numeric_limits<double>::infinity();
  const auto depth = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return LodGroup{lo, hi}.NearestDepthInView(eye, v.R_cam_world, v.planes);
  };
  EXPECT_NEAR(depth({10, -1, -1}, {12, 1, 1}), 10, 1e-12);  // ahead, across the axis
  EXPECT_EQ(depth({-12, -1, -1}, {-10, 1, 1}), inf);        // behind
  EXPECT_EQ(depth({1, 20, -1}, {3, 22, 1}), inf);           // beside the view
  EXPECT_EQ(depth({-1, -1, -1}, {1, 1, 1}), 0);             // round the eye
  // A box 3 m below the eye, along the view: its nearest point is 3 m away, but the view reaches
  // down to its top only 12 m ahead (tan 14 deg = 0.25).
  EXPECT_NEAR(depth({0.5, -1, -20}, {30, 1, -3}), 12, 1e-9);

  // Boxes at random against a dense sampling of their faces: never deeper than a point seen, and
  // within the sampling's step of the nearest one.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-15, 15);
  int seen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const Eigen::Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    if ((lo.array() <= 0).all() && (hi.array() >= 0).all()) continue;  // round the eye: above
    double sampled = inf;
    constexpr int kSteps = 60;
    for (int axis = 0; axis < 3; ++axis) {
      for (double side : {lo[axis], hi[axis]}) {
        for (int i = 0; i <= kSteps; ++i) {
          for (int j = 0; j <= kSteps; ++j) {
            Eigen::Vector3d p;
            p[axis] = side;
            p[(axis + 1) % 3] = lo[(axis + 1) % 3] + (hi - lo)[(axis + 1) % 3] * i / kSteps;
            p[(axis + 2) % 3] = lo[(axis + 2) % 3] + (hi - lo)[(axis + 2) % 3] * j / kSteps;
            if (v.Sees(p)) sampled = std::min(sampled, (v.R_cam_world * p).z());
          }
        }
      }
    }
    const double d = depth(lo, hi);
    if (sampled == inf) {
      EXPECT_GT(d, 0) << trial;  // may still graze the view between samples
      continue;
    }
    ++seen;
    EXPECT_LE(d, sampled + 1e-9) << trial;
    EXPECT_GE(d, sampled - 2 * (hi - lo).maxCoeff() / kSteps) << trial;
  }
  EXPECT_GT(seen, 20);
}

}  // namespace
}  // namespace sylva::sim
