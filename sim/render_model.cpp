#include "sim/render_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <iterator>

#include "scenes/mjcf.hpp"

namespace sylva::sim {
namespace {

// MuJoCo's VFS holds at most 2000 files and a forest has more meshes, so they go inline, at 1 mm.
// No normals: MuJoCo computes them, keeping edges sharper than its angle threshold sharp.
void AppendInlineMesh(const std::string& name, const TriangleMesh& mesh, std::string* out) {
  auto it = std::back_inserter(*out);
  fmt::format_to(it, "    <mesh name=\"{}\" vertex=\"", name);
  for (std::size_t i = 0; i < 3 * mesh.num_vertices(); ++i) fmt::format_to(it, "{:.3f} ", mesh.vertices[i]);
  out->back() = '"';
  *out += " face=\"";
  for (std::uint32_t v : mesh.indices) fmt::format_to(it, "{} ", v);
  out->back() = '"';
  *out += "/>\n";
}

bool Tiled(const scenes::Object& o) { return o.cls == scenes::SemanticClass::kFuel || o.cls == scenes::SemanticClass::kRock; }

}  // namespace

double PartDistance(const scenes::Part& part, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = part.quat.conjugate() * (p - part.pos);  // local frame
  switch (part.shape) {
    case scenes::Shape::kEllipsoid: {
      // First-order distance to the ellipsoid: (k0 - 1) k0 / k1 (exact on spheres).
      const double k0 = q.cwiseQuotient(part.size).norm();
      const double k1 = q.cwiseQuotient(part.size.cwiseProduct(part.size)).norm();
      return k1 > 0 ? k0 * (k0 - 1) / k1 : -part.size.minCoeff();
    }
    case scenes::Shape::kCapsule: {
      const double z = std::clamp(q.z(), -part.size[1], part.size[1]);
      return (q - Eigen::Vector3d(0, 0, z)).norm() - part.size[0];
    }
    case scenes::Shape::kCylinder: {
      const double radial = std::hypot(q.x(), q.y()) - part.size[0], axial = std::abs(q.z()) - part.size[1];
      return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) + std::min(std::max(radial, axial), 0.0);
    }
  }
  return 0;
}

std::uint32_t NearestMember(const std::vector<TileMember>& members, const Eigen::Vector3d& p) {
  // Parts whose bounding sphere (plus a margin for the coarse mesh) holds p, nearest surface wins;
  // when none does, the nearest bounding sphere.
  double best = std::numeric_limits<double>::infinity(), best_sphere = best;
  std::uint32_t object = members.front().object, sphere_object = object;
  for (const TileMember& m : members) {
    const double to_sphere = (p - m.centre).norm() - m.radius;
    if (to_sphere < best_sphere) {
      best_sphere = to_sphere;
      sphere_object = m.object;
    }
    if (to_sphere > 0.3) continue;
    const double d = std::abs(PartDistance(m.part, p));
    if (d < best) {
      best = d;
      object = m.object;
    }
  }
  return std::isfinite(best) ? object : sphere_object;
}

RenderMjcf BuildRenderMjcf(const scenes::Forest& f, const std::string& extra_worldbody, const RenderModelConfig& config) {
  RenderMjcf r;
  scenes::MjcfOptions opt;
  opt.include_parts = false;
  r.geom_object.push_back(0);  // geom 0: the terrain heightfield
  r.geom_material.push_back(f.terrain.material);
  r.geom_lod.push_back(Lod::kNone);
  std::string geoms;
  auto add_geom = [&](const std::string& name, const TriangleMesh& mesh, std::uint16_t material, bool canopy, std::uint32_t object,
                      Lod lod, std::vector<TileMember> members) {
    r.triangles += mesh.num_triangles();
    AppendInlineMesh(name, mesh, &opt.extra_assets);
    fmt::format_to(std::back_inserter(geoms),
                   "    <geom type=\"mesh\" mesh=\"{}\" rgba=\"{}\" group=\"{}\" contype=\"0\" conaffinity=\"0\"/>\n", name,
                   scenes::MjcfRgba(f.materials.at(material)), canopy ? 1 : 0);
    r.geom_object.push_back(object);
    r.geom_material.push_back(material);
    r.geom_lod.push_back(lod);
    r.geom_members.push_back(std::move(members));
  };
  r.geom_members.emplace_back();  // the terrain
  // Tiles of small objects: (tile x, tile y, material) -> parts, in forest order.
  std::map<std::tuple<long, long, std::uint16_t>, std::vector<TileMember>> tiles;
  for (const scenes::Object& o : f.objects) {
    if (Tiled(o)) {
      for (const scenes::Part& p : o.parts) {
        const auto [lo, hi] = scenes::PartBounds(p);
        const Eigen::Vector3d c = 0.5 * (lo + hi);
        const auto key = std::make_tuple(static_cast<long>(std::floor(c.x() / config.tile_m)),
                                         static_cast<long>(std::floor(c.y() / config.tile_m)), p.material);
        tiles[key].push_back({o.id, p, c, 0.5 * (hi - lo).norm()});
      }
      continue;
    }
    std::vector<std::uint16_t> materials;  // in order of first appearance
    for (const scenes::Part& p : o.parts) {
      if (std::find(materials.begin(), materials.end(), p.material) == materials.end()) materials.push_back(p.material);
    }
    for (std::uint16_t material : materials) {
      for (Lod lod : {Lod::kFine, Lod::kCoarse}) {
        TriangleMesh mesh;
        for (const scenes::Part& p : o.parts) {
          if (p.material == material) TessellatePart(p, 0, lod == Lod::kFine ? config.fine : config.coarse, &mesh);
        }
        add_geom(fmt::format("o{}m{}l{}", o.id, material, static_cast<int>(lod)), mesh, material,
                 o.cls == scenes::SemanticClass::kCanopy, o.id, lod, {});
      }
    }
  }
  for (const auto& [key, members] : tiles) {
    const auto& [tx, ty, material] = key;
    for (Lod lod : {Lod::kFine, Lod::kCoarse}) {
      TriangleMesh mesh;
      for (const TileMember& m : members) TessellatePart(m.part, 0, lod == Lod::kFine ? config.fine : config.coarse, &mesh);
      add_geom(fmt::format("t{}_{}m{}l{}", tx, ty, material, static_cast<int>(lod)), mesh, material, false, kTileObject, lod,
               members);
    }
  }
  opt.extra_worldbody = geoms + extra_worldbody;
  r.xml = scenes::ForestToMjcf(f, opt);
  r.files.emplace_back(opt.hfield_file, scenes::TerrainHfield(f.terrain));
  return r;
}

}  // namespace sylva::sim
