#pragma once
// Triangle meshes of the forest's primitives (the cameras' render model, at its levels of detail)
// and of the terrain (the cameras' and Embree's). Vertices lie on the true surface, so the mesh is
// inscribed; the number of facets is chosen per primitive so that the largest gap to the true
// surface, r (1 - cos(pi / sides)), stays under `max_error_m`.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "scenes/forest.hpp"

namespace sylva::sim {

struct TessellationConfig {
  double max_error_m = 0.03;  // chord error bound (m)
  int min_sides = 6;          // facets around the smallest primitives
  int max_sides = 32;         // facets around the largest
};

// Facets around a circle of radius r so that the chord error is at most config.max_error_m.
int SidesFor(double radius_m, const TessellationConfig& config);

struct TriangleMesh {
  std::vector<float> vertices;         // x y z per vertex (nv x 3), plus one float of padding
  std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise seen from outside

  std::size_t num_vertices() const { return vertices.size() / 3; }
  std::size_t num_triangles() const { return indices.size() / 3; }
};

// Appends a primitive's triangles.
void TessellatePart(const scenes::Part& part, const TessellationConfig& config, TriangleMesh* mesh);

// Two triangles per terrain cell, split along the (ix, iy)-(ix+1, iy+1) diagonal.
TriangleMesh TessellateTerrain(const scenes::Terrain& terrain);

// Finishes a mesh for Embree's shared buffers (pads the vertex array).
void FinishMesh(TriangleMesh* mesh);

}  // namespace sylva::sim
