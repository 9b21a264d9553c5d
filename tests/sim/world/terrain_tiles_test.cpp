#include "sim/world/terrain_tiles.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace sylva::sim {
namespace {

// A flat terrain at height 2 m: 5 x 5 vertices 1 m apart from (0, 0), 4 x 4 cells.
scenes::Terrain FlatTerrain() {
  scenes::Terrain t;
  t.nx = t.ny = 5;
  t.heights.assign(25, 2.0);
  return t;
}

TEST(TerrainTiles, CellsGoToTheTileOfTheirCentre) {
  const auto tiles = TerrainTiles(FlatTerrain(), 2.0);
  ASSERT_EQ(tiles.size(), 4u);  // 4 m of terrain in 2 m tiles, each way
  const TerrainTileCells& c = tiles.at({1, 0});
  EXPECT_EQ(c.x_lo, 2);
  EXPECT_EQ(c.x_hi, 4);
  EXPECT_EQ(c.y_lo, 0);
  EXPECT_EQ(c.y_hi, 2);
}

TEST(TerrainTiles, ATileIsAClosedSolidDownToABaseUnderItsGround) {
  const scenes::Terrain t = FlatTerrain();
  const TerrainTileMesh tile = TessellateTerrainTile(t, TerrainTiles(t, 2.0).at({0, 0}));
  const TriangleMesh& m = tile.mesh;
  // 3 x 3 grid vertices, 4 walls of 3 top and 2 bottom corners, 4 bottom corners.
  EXPECT_EQ(m.num_vertices(), 9u + 4 * 5 + 4);
  // 2 per cell, a fan of 3 per wall, 2 for the bottom.
  EXPECT_EQ(m.num_triangles(), 8u + 4 * 3 + 2);
  ASSERT_EQ(tile.normals.size(), 3 * m.num_vertices());
  for (int v = 0; v < 9; ++v) {
    EXPECT_FLOAT_EQ(m.vertices[3 * v + 2], 2.0f);
    EXPECT_FLOAT_EQ(tile.normals[3 * v + 2], 1.0f);  // flat ground: up
  }
  // Faces outward (counter-clockwise seen from outside): a positive volume, the 2 x 2 m tile
  // down to its base 1 m under the ground.
  double volume = 0;
  const auto vertex = [&](std::uint32_t i) {
    return Eigen::Vector3d(m.vertices[3 * i], m.vertices[3 * i + 1], m.vertices[3 * i + 2]);
  };
  for (std::size_t f = 0; f < m.num_triangles(); ++f) {
    volume += vertex(m.indices[3 * f])
                  .dot(vertex(m.indices[3 * f + 1]).cross(vertex(m.indices[3 * f + 2]))) /
              6;
  }
  EXPECT_NEAR(volume, 4.0, 1e-9);
}

}  // namespace
}  // namespace sylva::sim
