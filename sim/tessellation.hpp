#pragma once
// Triangle meshes of the forest's primitives and terrain, for Embree. Vertices lie on the true
// surface, so the mesh is inscribed; the number of facets is chosen per primitive so that the
// largest gap to the true surface, r (1 - cos(pi / sides)), stays under `max_error_m`.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "scenes/forest.hpp"

namespace sylva::sim {

struct TessellationConfig {
  double max_error_m = 0.03;   // chord error bound: the VLP-32C's own accuracy (+-3 cm)
  int min_sides = 6;           // facets around the smallest primitives
  int max_sides = 32;          // facets around the largest
};

// Facets around a circle of radius r so that the chord error is at most config.max_error_m.
int SidesFor(double radius_m, const TessellationConfig& config);

struct TriangleMesh {
  std::vector<float> vertices;          // x y z per vertex (nv x 3), plus one float of padding
  std::vector<std::uint32_t> indices;   // three per triangle, counter-clockwise seen from outside
  std::vector<std::uint32_t> tri_part;  // per triangle: global part index (or 0 for terrain)

  std::size_t num_vertices() const { return vertices.size() / 3; }
  std::size_t num_triangles() const { return indices.size() / 3; }
};

// Appends a primitive's triangles tagged with `part_index`.
void TessellatePart(const scenes::Part& part, std::uint32_t part_index, const TessellationConfig& config,
                    TriangleMesh* mesh);

// All parts of all objects, in forest order (the part index counts parts across objects).
TriangleMesh TessellateObjects(const scenes::Forest& forest, const TessellationConfig& config);

// Two triangles per terrain cell, split along the (ix, iy)-(ix+1, iy+1) diagonal.
TriangleMesh TessellateTerrain(const scenes::Terrain& terrain);

// Finishes a mesh for Embree's shared buffers (pads the vertex array).
void FinishMesh(TriangleMesh* mesh);

}  // namespace sylva::sim
