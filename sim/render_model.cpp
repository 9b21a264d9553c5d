#include "sim/render_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>
#include <iterator>

#include "scenes/mjcf.hpp"

namespace sylva::sim {
namespace {

// Decimal digits of n (no sign), appended.
void AppendUnsigned(unsigned long long n, std::string* out) {
  char buf[24];
  int len = 0;
  do {
    buf[len++] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n > 0);
  while (len > 0) out->push_back(buf[--len]);
}

// v in metres to 1 mm, as "-12.345" (the render model's text is tens of megabytes: fmt's float
// formatting would take seconds).
void AppendMillimetres(double v, std::string* out) {
  long long mm = std::llround(v * 1000.0);
  if (mm < 0) {
    out->push_back('-');
    mm = -mm;
  }
  AppendUnsigned(static_cast<unsigned long long>(mm / 1000), out);
  const int frac = static_cast<int>(mm % 1000);
  out->push_back('.');
  out->push_back(static_cast<char>('0' + frac / 100));
  out->push_back(static_cast<char>('0' + frac / 10 % 10));
  out->push_back(static_cast<char>('0' + frac % 10));
}

// MuJoCo's VFS holds at most 2000 files and a forest has more meshes, so they go inline, at 1 mm.
// No normals: MuJoCo computes them, keeping edges sharper than its angle threshold sharp.
void AppendInlineMesh(const std::string& name, const TriangleMesh& mesh, std::string* out) {
  *out += "    <mesh name=\"";
  *out += name;
  *out += "\" vertex=\"";
  for (std::size_t i = 0; i < 3 * mesh.num_vertices(); ++i) {
    if (i > 0) out->push_back(' ');
    AppendMillimetres(mesh.vertices[i], out);
  }
  // Triangles from the top down: seen from above (over the canopy) the crowns' tops are drawn
  // first and hide what is under them before it is shaded.
  *out += "\" face=\"";
  std::vector<std::pair<float, std::uint32_t>> order(mesh.num_triangles());
  for (std::uint32_t t = 0; t < order.size(); ++t) {
    float z = 0;
    for (int k = 0; k < 3; ++k) z += mesh.vertices[3 * mesh.indices[3 * t + k] + 2];
    order[t] = {-z, t};
  }
  std::stable_sort(order.begin(), order.end());
  bool first = true;
  for (const auto& [z, t] : order) {
    for (int k = 0; k < 3; ++k) {
      if (!first) out->push_back(' ');
      first = false;
      AppendUnsigned(mesh.indices[3 * t + k], out);
    }
  }
  *out += "\"/>\n";
}

void AppendMesh(const TriangleMesh& from, TriangleMesh* to) {
  const auto base = static_cast<std::uint32_t>(to->num_vertices());
  to->vertices.insert(to->vertices.end(), from.vertices.begin(), from.vertices.end());
  for (std::uint32_t i : from.indices) to->indices.push_back(base + i);
}

// Tessellates part `self` of `parts` (one object's) and drops the triangles no camera can see:
// those with all three corners inside another part by more than the level's chord error (whose
// own inscribed facets then still cover them), and those wholly under the terrain.
void TessellateVisible(const std::vector<scenes::Part>& parts, std::size_t self, const scenes::Terrain& terrain,
                       const TessellationConfig& level, TriangleMesh* out) {
  TriangleMesh mesh;
  TessellatePart(parts[self], 0, level, &mesh);
  struct Sphere {
    Eigen::Vector3d centre;
    double radius;
    std::size_t part;
  };
  std::vector<Sphere> others;
  const auto [slo, shi] = scenes::PartBounds(parts[self]);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == self) continue;
    const auto [lo, hi] = scenes::PartBounds(parts[i]);
    if ((lo.array() > shi.array()).any() || (hi.array() < slo.array()).any()) continue;  // cannot overlap
    others.push_back({0.5 * (lo + hi), 0.5 * (hi - lo).norm(), i});
  }
  const double margin = level.max_error_m;
  std::vector<char> hidden(mesh.num_vertices(), 0);  // 1: inside another part, 2: under the terrain
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
    if (p.z() < terrain.Height(p.x(), p.y()) - margin) {
      hidden[v] = 2;
      continue;
    }
    for (const Sphere& o : others) {
      if ((p - o.centre).squaredNorm() < o.radius * o.radius && PartDistance(parts[o.part], p) < -margin) {
        hidden[v] = 1;
        break;
      }
    }
  }
  const auto base = static_cast<std::uint32_t>(out->num_vertices());
  out->vertices.insert(out->vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const std::uint32_t* tri = &mesh.indices[3 * t];
    if (hidden[tri[0]] && hidden[tri[1]] && hidden[tri[2]]) continue;
    for (int k = 0; k < 3; ++k) out->indices.push_back(base + tri[k]);
  }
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

std::string RenderModelConfig::Validate() const {
  if (levels.empty() || levels.size() > 8) return "levels: 1 to 8 levels of detail";
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const TessellationConfig& l = levels[i];
    if (!(l.max_error_m > 0 && l.min_sides >= 3 && l.max_sides >= l.min_sides)) return "levels: chord error > 0 and 3 <= min_sides <= max_sides";
    if (i > 0 && !(l.max_error_m > levels[i - 1].max_error_m)) return "levels: finest first, each coarser than the one before";
  }
  if (!(tile_m >= 1 && tile_m <= 100)) return "tile_m: must be in [1, 100] m";
  return {};
}

RenderMjcf BuildRenderMjcf(const scenes::Forest& f, const std::string& extra_worldbody, const RenderModelConfig& config) {
  RenderMjcf r;
  scenes::MjcfOptions opt;
  opt.include_parts = false;
  RenderGeom terrain;
  terrain.material = f.terrain.material;
  r.geoms.push_back(terrain);  // geom 0: the terrain heightfield
  std::string geoms;
  auto add_geom = [&](const std::string& name, const TriangleMesh& mesh, std::uint16_t material, bool canopy, RenderGeom g) {
    if (mesh.num_triangles() == 0) return;  // wholly hidden (buried): nothing to draw, and MuJoCo wants faces
    r.triangles += mesh.num_triangles();
    AppendInlineMesh(name, mesh, &opt.extra_assets);
    // A Truth geom's colour is never seen (the Truth pass colours by segment id).
    const std::string rgba = material == kMixedMaterial ? "0.5 0.5 0.5 1" : scenes::MjcfRgba(f.materials.at(material));
    fmt::format_to(std::back_inserter(geoms),
                   "    <geom type=\"mesh\" mesh=\"{}\" material=\"{}\" rgba=\"{}\" group=\"{}\" contype=\"0\" "
                   "conaffinity=\"0\"/>\n",
                   name, scenes::kMatteMaterial, rgba, canopy ? 1 : 0);
    g.material = material;
    r.geoms.push_back(std::move(g));
  };
  if (std::string e = config.Validate(); !e.empty()) throw std::invalid_argument("render." + e);
  const std::vector<TessellationConfig>& levels = config.levels;
  const int n_levels = static_cast<int>(levels.size());

  // Tiles, in x-y order; each is a level-of-detail group whose bounds grow with what it holds.
  using Tile = std::pair<long, long>;
  std::map<Tile, std::pair<Eigen::Vector3d, Eigen::Vector3d>> tile_bounds;
  const auto tile_of = [&](const Eigen::Vector3d& p) {
    return Tile{static_cast<long>(std::floor(p.x() / config.tile_m)), static_cast<long>(std::floor(p.y() / config.tile_m))};
  };
  const auto grow = [&](const Tile& t, const scenes::Part& p) {
    const auto [lo, hi] = scenes::PartBounds(p);
    auto [it, fresh] = tile_bounds.try_emplace(t, lo, hi);
    if (!fresh) it->second = {it->second.first.cwiseMin(lo), it->second.second.cwiseMax(hi)};
  };
  // Colour geoms: (tile, material, lod) -> the surfaces of its objects, and whether all are canopy.
  std::map<std::tuple<Tile, std::uint16_t, int>, std::pair<TriangleMesh, bool>> colour;
  // Small objects: (tile, material) -> parts, in forest order.
  std::map<std::pair<Tile, std::uint16_t>, std::vector<TileMember>> small;
  struct Single {
    std::uint32_t object;
    Tile tile;
    std::uint16_t material;  // or kMixedMaterial
    bool canopy;
    std::vector<TriangleMesh> mesh;  // per level
  };
  std::vector<Single> singles;
  for (const scenes::Object& o : f.objects) {
    if (o.parts.empty()) continue;
    if (Tiled(o)) {
      for (const scenes::Part& p : o.parts) {
        const auto [lo, hi] = scenes::PartBounds(p);
        const Eigen::Vector3d c = 0.5 * (lo + hi);
        grow(tile_of(c), p);
        small[{tile_of(c), p.material}].push_back({o.id, p, c, 0.5 * (hi - lo).norm()});
      }
      continue;
    }
    // An object belongs to the tile of its bounds' centre (a tree's crown may reach beyond it).
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const scenes::Part& p : o.parts) {
      const auto [plo, phi] = scenes::PartBounds(p);
      lo = lo.cwiseMin(plo);
      hi = hi.cwiseMax(phi);
    }
    const Tile t = tile_of(0.5 * (lo + hi));
    for (const scenes::Part& p : o.parts) grow(t, p);
    Single single{o.id, t, o.parts.front().material, o.cls == scenes::SemanticClass::kCanopy,
                  std::vector<TriangleMesh>(levels.size())};
    std::vector<std::uint16_t> materials;  // in order of first appearance
    for (const scenes::Part& p : o.parts) {
      if (std::find(materials.begin(), materials.end(), p.material) == materials.end()) materials.push_back(p.material);
    }
    if (materials.size() > 1) single.material = kMixedMaterial;
    for (int level = 0; level < n_levels; ++level) {
      for (std::uint16_t material : materials) {
        TriangleMesh mesh;
        for (std::size_t p = 0; p < o.parts.size(); ++p) {
          if (o.parts[p].material == material) TessellateVisible(o.parts, p, f.terrain, levels[level], &mesh);
        }
        auto [it, fresh] = colour.try_emplace({t, material, level}, TriangleMesh{}, single.canopy);
        it->second.second = it->second.second && single.canopy;
        AppendMesh(mesh, &it->second.first);
        AppendMesh(mesh, &single.mesh[level]);
      }
    }
    singles.push_back(std::move(single));
  }
  std::map<Tile, int> group_of;
  for (const auto& [t, bounds] : tile_bounds) {
    group_of[t] = static_cast<int>(r.groups.size());
    r.groups.push_back({bounds.first, bounds.second});
  }

  // The meshes' text, reserved once: tens of megabytes that would otherwise be copied as it grows.
  std::size_t floats = 0, indices = 0;
  for (const Single& s : singles) {
    for (const TriangleMesh& m : s.mesh) floats += m.vertices.size(), indices += m.indices.size();
  }
  for (const auto& [key, mesh] : colour) floats += mesh.first.vertices.size(), indices += mesh.first.indices.size();
  opt.extra_assets.reserve(11 * (10 * floats + 7 * indices) / 10);  // and a tenth for the small objects
  for (const Single& s : singles) {
    for (int level = 0; level < n_levels; ++level) {
      RenderGeom g;
      g.object = s.object;
      g.lod = level;
      g.group = group_of.at(s.tile);
      g.passes = kTruthPass;
      add_geom(fmt::format("o{}l{}", s.object, level), s.mesh[level], s.material, s.canopy, g);
    }
  }
  for (const auto& [key, mesh] : colour) {
    const auto& [t, material, level] = key;
    RenderGeom g;
    g.object = kTileObject;
    g.lod = level;
    g.group = group_of.at(t);
    g.passes = kColourPass;
    add_geom(fmt::format("c{}_{}m{}l{}", t.first, t.second, material, level), mesh.first, material, mesh.second, g);
  }
  for (const auto& [key, members] : small) {
    const auto& [t, material] = key;
    for (int level = 0; level < n_levels; ++level) {
      TriangleMesh mesh;
      for (const TileMember& m : members) TessellatePart(m.part, 0, levels[level], &mesh);
      RenderGeom g;
      g.object = kTileObject;
      g.lod = level;
      g.group = group_of.at(t);
      g.passes = kBothPasses;
      g.members = members;
      add_geom(fmt::format("t{}_{}m{}l{}", t.first, t.second, material, level), mesh, material, false, g);
    }
  }
  opt.extra_worldbody = geoms + extra_worldbody;
  r.xml = scenes::ForestToMjcf(f, opt);
  r.files.emplace_back(opt.hfield_file, scenes::TerrainHfield(f.terrain));
  return r;
}

}  // namespace sylva::sim
