#pragma once
// The terrain's meshes for the render model (render_model.hpp): the terrain cut into square tiles,
// each the grid's own vertices and its two triangles per cell as the LiDAR sees them
// (TessellateTerrain), closed into a solid.

#include <map>
#include <utility>
#include <vector>

#include "scenes/forest.hpp"
#include "sim/world/tessellation.hpp"

namespace sylva::sim {

// A tile's cells, a rectangle of the terrain grid: [lo, hi) cells in x and y.
struct TerrainTileCells {
  int x_lo = 1 << 30, x_hi = -1, y_lo = 1 << 30, y_hi = -1;
};

// The terrain's cells in `tile_m` squares (cells by their centre), by tile: (floor(x / tile_m),
// floor(y / tile_m)), in x-y order.
std::map<std::pair<long, long>, TerrainTileCells> TerrainTiles(const scenes::Terrain& t,
                                                               double tile_m);

// A tile's mesh, with a unit normal per vertex.
struct TerrainTileMesh {
  TriangleMesh mesh;
  std::vector<float> normals;  // x y z per vertex
};

// One tile's mesh: its cells' grid with the terrain's own normals (Terrain::Normal, so that
// shading runs on across tiles), closed by walls down to a base 1 m under its lowest point and a
// bottom, as MuJoCo's heightfield is: MuJoCo places a mesh by its volume, and a sheet has none.
// The walls stand under the neighbouring tiles' ground, so only those at the terrain's edge show.
TerrainTileMesh TessellateTerrainTile(const scenes::Terrain& t, const TerrainTileCells& c);

}  // namespace sylva::sim
