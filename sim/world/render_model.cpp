#include "sim/world/render_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>

#include "scenes/mjcf.hpp"
#include "sim/world/terrain_tiles.hpp"

namespace sylva::sim {
namespace {

using Texcoord = std::array<float, 2>;

template <typename T>
void AppendBytes(const T* data, std::size_t n, std::string* out) {
  out->append(reinterpret_cast<const char*>(data), n * sizeof(T));
}

// A mesh asset in MuJoCo's binary MSH format, whose file (name.msh) joins the model's files:
// int32 nvertex, nnormal, ntexcoord, nface; float32 vertices (3 each), normals (3), texcoords
// (2); int32 faces (3). Binary, not the XML's text: the render model's meshes are a hundred
// megabytes as text, and MuJoCo takes seconds to parse them. Without `normals` (per vertex,
// unit), MuJoCo computes them, keeping edges sharper than its angle threshold sharp. Each
// vertex's texture coordinates are its surface's texel centre (`texcoords`: per surface).
void AddMeshAsset(const std::string& name, const TriangleMesh& mesh,
                  const std::vector<std::uint32_t>& vertex_surface,
                  const std::vector<Texcoord>& texcoords, std::string* assets, RenderMjcf* r,
                  const std::vector<float>& normals = {}) {
  const auto nv = static_cast<std::int32_t>(mesh.num_vertices()),
             nf = static_cast<std::int32_t>(mesh.num_triangles());
  const std::int32_t header[4] = {nv, normals.empty() ? 0 : nv, nv, nf};
  std::string bytes;
  bytes.reserve(sizeof(header) +
                4 * (8 * static_cast<std::size_t>(nv) + 3 * static_cast<std::size_t>(nf)));
  AppendBytes(header, 4, &bytes);
  AppendBytes(mesh.vertices.data(), 3 * static_cast<std::size_t>(nv), &bytes);
  AppendBytes(normals.data(), normals.size(), &bytes);
  for (std::int32_t v = 0; v < nv; ++v) AppendBytes(texcoords[vertex_surface[v]].data(), 2, &bytes);
  // Triangles from the top down: seen from above (over the canopy) the crowns' tops are drawn
  // first and hide what is under them before it is shaded.
  std::vector<std::pair<float, std::uint32_t>> order(mesh.num_triangles());
  for (std::uint32_t t = 0; t < order.size(); ++t) {
    float z = 0;
    for (int k = 0; k < 3; ++k) z += mesh.vertices[3 * mesh.indices[3 * t + k] + 2];
    order[t] = {-z, t};
  }
  std::stable_sort(order.begin(), order.end());
  for (const auto& [z, t] : order) AppendBytes(&mesh.indices[3 * t], 3, &bytes);
  const std::string file = name + ".msh";
  fmt::format_to(std::back_inserter(*assets), "    <mesh name=\"{}\" file=\"{}\"/>\n", name, file);
  r->files.emplace_back(file, std::move(bytes));
}

void AppendMesh(const TriangleMesh& from, TriangleMesh* to) {
  const auto base = static_cast<std::uint32_t>(to->num_vertices());
  to->vertices.insert(to->vertices.end(), from.vertices.begin(), from.vertices.end());
  for (std::uint32_t i : from.indices) to->indices.push_back(base + i);
}

// Whether level `l` leaves the part out (RenderModelConfig::detail_fraction). Never the finest,
// which the camera also draws nearer than its error budget allows.
bool TooThin(const scenes::Part& p, const std::vector<TessellationConfig>& levels, int l,
             double detail_fraction) {
  const double diameter =
      2 * (p.shape == scenes::Shape::kEllipsoid ? p.size.maxCoeff() : p.size[0]);
  return l > 0 && diameter <= detail_fraction * levels[l].max_error_m;
}

// Tessellates part `self` of `parts` (one object's) and drops the triangles no camera can see:
// those with all three corners inside another part the level draws, by more than the level's
// chord error (whose own inscribed facets then still cover them), and those wholly under the
// terrain.
void TessellateVisible(const std::vector<scenes::Part>& parts, std::size_t self,
                       const scenes::Terrain& terrain,
                       const std::vector<TessellationConfig>& levels, int l, double detail_fraction,
                       TriangleMesh* out) {
  const TessellationConfig& level = levels[l];
  TriangleMesh mesh;
  TessellatePart(parts[self], level, &mesh);
  struct Sphere {
    Eigen::Vector3d centre;
    double radius;
    std::size_t part;
  };
  std::vector<Sphere> others;
  const auto [slo, shi] = scenes::PartBounds(parts[self]);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == self || TooThin(parts[i], levels, l, detail_fraction)) continue;
    const auto [lo, hi] = scenes::PartBounds(parts[i]);
    if ((lo.array() > shi.array()).any() || (hi.array() < slo.array()).any())
      continue;  // cannot overlap
    others.push_back({0.5 * (lo + hi), 0.5 * (hi - lo).norm(), i});
  }
  const double margin = level.max_error_m;
  std::vector<char> hidden(mesh.num_vertices(), 0);  // 1: inside another part, 2: under the terrain
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p(mesh.vertices[3 * v], mesh.vertices[3 * v + 1],
                            mesh.vertices[3 * v + 2]);
    if (p.z() < terrain.Height(p.x(), p.y()) - margin) {
      hidden[v] = 2;
      continue;
    }
    for (const Sphere& o : others) {
      if ((p - o.centre).squaredNorm() < o.radius * o.radius &&
          PartDistance(parts[o.part], p) < -margin) {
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
      const double radial = std::hypot(q.x(), q.y()) - part.size[0],
                   axial = std::abs(q.z()) - part.size[1];
      return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0)) +
             std::min(std::max(radial, axial), 0.0);
    }
  }
  return 0;
}

double LodGroup::NearestDepthInView(const Eigen::Vector3d& eye, const Eigen::Matrix3d& R_cam_world,
                                    const std::array<Eigen::Vector3d, 4>& planes) const {
  if ((eye.array() >= lo.array()).all() && (eye.array() <= hi.array()).all()) return 0;
  // The box's part in view is a convex polytope, so its least depth is at one of its vertices:
  // all lie on the box's faces clipped by the planes (the eye, the only other, is outside).
  Eigen::Vector3d corner[8];
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
    corner[i] = R_cam_world * (p - eye);
  }
  static constexpr int kFaces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& face : kFaces) {
    // Sutherland-Hodgman: each plane adds at most one vertex to the quad.
    std::array<Eigen::Vector3d, 8> poly, clipped;
    int n = 4;
    for (int k = 0; k < 4; ++k) poly[k] = corner[face[k]];
    for (const Eigen::Vector3d& normal : planes) {
      int m = 0;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& a = poly[i];
        const Eigen::Vector3d& b = poly[(i + 1) % n];
        const double da = normal.dot(a), db = normal.dot(b);
        if (da >= 0) clipped[m++] = a;
        if ((da >= 0) != (db >= 0)) clipped[m++] = a + (da / (da - db)) * (b - a);
      }
      poly.swap(clipped);
      n = m;
      if (n == 0) break;
    }
    for (int i = 0; i < n; ++i) best = std::min(best, poly[i].z());
  }
  return best;
}

std::array<std::uint8_t, 3> EncodeSurface(std::size_t index) {
  const std::size_t v = index + 1;
  return {static_cast<std::uint8_t>(v % 255), static_cast<std::uint8_t>(v / 255 % 255),
          static_cast<std::uint8_t>(v / 65025 % 255)};
}

std::int64_t DecodeSurface(const std::uint8_t* rgb) {
  if (rgb[0] == 255 || rgb[1] == 255 || rgb[2] == 255) return -1;
  return static_cast<std::int64_t>(rgb[0]) + 255 * rgb[1] +
         65025 * static_cast<std::int64_t>(rgb[2]) - 1;
}

std::string RenderModelConfig::Validate() const {
  if (levels.empty() || levels.size() > 8) return "levels: 1 to 8 levels of detail";
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const TessellationConfig& l = levels[i];
    if (!(l.max_error_m > 0 && l.min_sides >= 3 && l.max_sides >= l.min_sides))
      return "levels: chord error > 0 and 3 <= min_sides <= max_sides";
    if (i > 0 && !(l.max_error_m > levels[i - 1].max_error_m))
      return "levels: finest first, each coarser than the one before";
  }
  if (!(detail_fraction >= 0 && detail_fraction <= 1)) return "detail_fraction: must be in [0, 1]";
  if (!(tile_m >= 1 && tile_m <= 100)) return "tile_m: must be in [1, 100] m";
  if (!(terrain_tile_m >= 1 && terrain_tile_m <= 1000))
    return "terrain_tile_m: must be in [1, 1000] m";
  return {};
}

namespace {

// MuJoCo's custom texture file: int32 width and height, then RGB bytes, row by row.
std::string TextureFile(int width, int height,
                        const std::vector<std::array<std::uint8_t, 3>>& texels) {
  const std::int32_t header[2] = {width, height};
  std::string bytes(sizeof(header) + 3 * static_cast<std::size_t>(width) * height, '\0');
  std::memcpy(bytes.data(), header, sizeof(header));
  for (std::size_t i = 0; i < texels.size(); ++i)
    std::memcpy(&bytes[sizeof(header) + 3 * i], texels[i].data(), 3);
  return bytes;
}

std::uint8_t Unit8(double v) {
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
}

// The terrain as mesh geoms of `tile_m` squares (terrain_tiles.hpp), drawn at every distance
// (each a level-of-detail group of one level, for its box), on the surface `ground`.
void AppendTerrainTiles(const scenes::Terrain& t, double tile_m, std::uint32_t ground,
                        const std::vector<Texcoord>& texcoords, std::string* assets,
                        std::string* geoms, RenderMjcf* r) {
  for (const auto& [tile, c] : TerrainTiles(t, tile_m)) {
    const TerrainTileMesh tile_mesh = TessellateTerrainTile(t, c);
    const TriangleMesh& mesh = tile_mesh.mesh;
    const std::string name = fmt::format("ground{}_{}", tile.first, tile.second);
    AddMeshAsset(name, mesh, std::vector<std::uint32_t>(mesh.num_vertices(), ground), texcoords,
                 assets, r, tile_mesh.normals);
    fmt::format_to(std::back_inserter(*geoms),
                   "    <geom type=\"mesh\" mesh=\"{}\" material=\"surfaces\" group=\"0\" "
                   "contype=\"0\" conaffinity=\"0\"/>\n",
                   name);
    // Every distance; a group of its own, whose box culls the tile.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                    hi = -lo;
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector3d p(mesh.vertices[3 * v], mesh.vertices[3 * v + 1],
                              mesh.vertices[3 * v + 2]);
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    r->geoms.push_back({-1, static_cast<int>(r->groups.size())});
    r->groups.push_back({lo, hi});
    r->triangles += mesh.num_triangles();
  }
}

// The forest's tiles, in x-y order; each is a level-of-detail group whose bounds grow with what it
// holds.
using Tile = std::pair<long, long>;
struct TileMesh {
  std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds;
  std::vector<TriangleMesh> mesh;                   // per level
  std::vector<std::vector<std::uint32_t>> surface;  // per level, per vertex: its surface
};
using TileMeshes = std::map<Tile, TileMesh>;

Tile TileOf(const Eigen::Vector3d& p, double tile_m) {
  return Tile{static_cast<long>(std::floor(p.x() / tile_m)),
              static_cast<long>(std::floor(p.y() / tile_m))};
}

// Tile `t` of `tiles`, made with `levels` levels or its bounds grown, to hold part `p`.
TileMesh& TileFor(const Tile& t, const scenes::Part& p, std::size_t levels, TileMeshes* tiles) {
  const auto [lo, hi] = scenes::PartBounds(p);
  auto [it, fresh] = tiles->try_emplace(t);
  TileMesh& m = it->second;
  if (fresh) {
    m.bounds = {lo, hi};
    m.mesh.resize(levels);
    m.surface.resize(levels);
  } else {
    m.bounds = {m.bounds.first.cwiseMin(lo), m.bounds.second.cwiseMax(hi)};
  }
  return m;
}

// Appends `mesh` to level `level` of tile `m`, its vertices on surface `surface`.
void AppendToLevel(TileMesh* m, int level, const TriangleMesh& mesh, std::uint32_t surface) {
  AppendMesh(mesh, &m->mesh[level]);
  m->surface[level].insert(m->surface[level].end(), mesh.num_vertices(), surface);
}

// The surface of (object, material), numbered in order of first appearance in r->surfaces.
class SurfaceNumbers {
 public:
  explicit SurfaceNumbers(RenderMjcf* r) : r_(r) {}
  std::uint32_t operator()(std::uint32_t object, std::uint16_t material) {
    auto [it, fresh] =
        index_.try_emplace({object, material}, static_cast<std::uint32_t>(r_->surfaces.size()));
    if (fresh) r_->surfaces.push_back({object, material});
    return it->second;
  }

 private:
  RenderMjcf* r_;
  std::map<std::pair<std::uint32_t, std::uint16_t>, std::uint32_t> index_;
};

// Tessellates object `o` of forest `f` at every level into its tiles.
void TessellateObject(const scenes::Forest& f, const scenes::Object& o,
                      const RenderModelConfig& config, SurfaceNumbers* surface, TileMeshes* tiles) {
  const std::vector<TessellationConfig>& levels = config.levels;
  const int n_levels = static_cast<int>(levels.size());
  if (o.parts.empty()) return;
  if (o.cls == scenes::SemanticClass::kFuel || o.cls == scenes::SemanticClass::kRock) {
    // Small objects (shrubs, grass, logs, rocks): many, so their parts go to the tile of each
    // part's own centre, tessellated as they are.
    for (const scenes::Part& p : o.parts) {
      const auto [lo, hi] = scenes::PartBounds(p);
      TileMesh& m = TileFor(TileOf(0.5 * (lo + hi), config.tile_m), p, levels.size(), tiles);
      const std::uint32_t s = (*surface)(o.id, p.material);
      for (int level = 0; level < n_levels; ++level) {
        if (TooThin(p, levels, level, config.detail_fraction)) continue;
        TriangleMesh mesh;
        TessellatePart(p, levels[level], &mesh);
        AppendToLevel(&m, level, mesh, s);
      }
    }
    return;
  }
  // An object belongs to the tile of its bounds' centre (a tree's crown may reach beyond it),
  // without the triangles hidden inside its own other parts.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const scenes::Part& p : o.parts) {
    const auto [plo, phi] = scenes::PartBounds(p);
    lo = lo.cwiseMin(plo);
    hi = hi.cwiseMax(phi);
  }
  const Tile t = TileOf(0.5 * (lo + hi), config.tile_m);
  TileMesh* m = nullptr;
  for (const scenes::Part& p : o.parts) m = &TileFor(t, p, levels.size(), tiles);
  for (std::size_t p = 0; p < o.parts.size(); ++p) {
    const std::uint32_t s = (*surface)(o.id, o.parts[p].material);
    for (int level = 0; level < n_levels; ++level) {
      if (TooThin(o.parts[p], levels, level, config.detail_fraction)) continue;
      TriangleMesh mesh;
      TessellateVisible(o.parts, p, f.terrain, levels, level, config.detail_fraction, &mesh);
      AppendToLevel(m, level, mesh, s);
    }
  }
}

// The three surface textures, one texel per surface, and the plain one, as r's files and assets;
// returns each surface's texture coordinates. At least 2 texels wide, so that kPlainTexture (the
// fourth) is the one 1 texel wide.
std::vector<Texcoord> AddSurfaceTextures(const scenes::Forest& f, RenderMjcf* r,
                                         std::string* assets) {
  const std::size_t n = std::max<std::size_t>(r->surfaces.size(), 1);
  r->texture_width = std::max(2, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))));
  const int height = static_cast<int>((n + r->texture_width - 1) / r->texture_width);
  double brightest = 0;
  for (const scenes::Material& mat : f.materials) {
    brightest = std::max({brightest, mat.rgb[0], mat.rgb[1], mat.rgb[2], mat.nir});
  }
  r->albedo_scale = std::clamp(brightest, 1.0 / 64, 1.0);
  const std::size_t texels = static_cast<std::size_t>(r->texture_width) * height;
  std::vector<std::array<std::uint8_t, 3>> rgb(texels, {0, 0, 0}), rgn(texels, {0, 0, 0}),
      id(texels, {0, 0, 0});
  std::vector<Texcoord> texcoords(r->surfaces.size());
  for (std::size_t i = 0; i < r->surfaces.size(); ++i) {
    const scenes::Material& mat = f.materials.at(r->surfaces[i].material);
    const double k = 1.0 / r->albedo_scale;
    rgb[i] = {Unit8(k * mat.rgb[0]), Unit8(k * mat.rgb[1]), Unit8(k * mat.rgb[2])};
    rgn[i] = {Unit8(k * mat.rgb[0]), Unit8(k * mat.rgb[1]), Unit8(k * mat.nir)};
    id[i] = EncodeSurface(i);
    const int col = static_cast<int>(i % r->texture_width),
              row = static_cast<int>(i / r->texture_width);
    texcoords[i] = {static_cast<float>((col + 0.5) / r->texture_width),
                    static_cast<float>((row + 0.5) / height)};
  }
  const std::string grey =
      fmt::format("{:.9g} {:.9g} {:.9g} 1", r->albedo_scale, r->albedo_scale, r->albedo_scale);
  for (const char* name : {kColourTexture, kRgnTexture, kTruthTexture}) {
    fmt::format_to(std::back_inserter(*assets),
                   "    <texture name=\"{}\" type=\"2d\" file=\"{}.tex\"/>\n", name, name);
  }
  // Matte as the terrain's material; its rgba, not the geom's, sets the tiles' colour.
  fmt::format_to(std::back_inserter(*assets),
                 "    <material name=\"surfaces\" texture=\"{}\" rgba=\"{}\" specular=\"0.05\" "
                 "shininess=\"0.1\"/>\n",
                 kColourTexture, grey);
  r->files.emplace_back(std::string(kColourTexture) + ".tex",
                        TextureFile(r->texture_width, height, rgb));
  r->files.emplace_back(std::string(kRgnTexture) + ".tex",
                        TextureFile(r->texture_width, height, rgn));
  r->files.emplace_back(std::string(kTruthTexture) + ".tex",
                        TextureFile(r->texture_width, height, id));
  fmt::format_to(std::back_inserter(*assets),
                 "    <texture name=\"{}\" type=\"2d\" file=\"{}.tex\"/>\n", kPlainTexture,
                 kPlainTexture);
  r->files.emplace_back(std::string(kPlainTexture) + ".tex", TextureFile(1, 1, {{255, 255, 255}}));
  return texcoords;
}

// The forest's tiles as mesh geoms, one per level that has triangles, each tile a group.
void AppendForestTiles(const TileMeshes& tiles, const std::vector<Texcoord>& texcoords,
                       std::string* assets, std::string* geoms, RenderMjcf* r) {
  for (const auto& [t, m] : tiles) {
    const int group = static_cast<int>(r->groups.size());
    r->groups.push_back({m.bounds.first, m.bounds.second});
    for (int level = 0; level < static_cast<int>(m.mesh.size()); ++level) {
      const TriangleMesh& mesh = m.mesh[level];
      if (mesh.num_triangles() == 0)
        continue;  // wholly hidden (buried): nothing to draw, and MuJoCo wants faces
      r->triangles += mesh.num_triangles();
      const std::string name = fmt::format("t{}_{}l{}", t.first, t.second, level);
      AddMeshAsset(name, mesh, m.surface[level], texcoords, assets, r);
      fmt::format_to(std::back_inserter(*geoms),
                     "    <geom type=\"mesh\" mesh=\"{}\" material=\"surfaces\" group=\"0\" "
                     "contype=\"0\" conaffinity=\"0\"/>\n",
                     name);
      r->geoms.push_back({level, group});
    }
  }
}

}  // namespace

RenderMjcf BuildRenderMjcf(const scenes::Forest& f, const std::string& extra_worldbody,
                           const RenderModelConfig& config) {
  if (std::string e = config.Validate(); !e.empty()) throw std::invalid_argument("render." + e);
  RenderMjcf r;
  TileMeshes tiles;
  SurfaceNumbers surface(&r);
  const std::uint32_t ground = surface(0, f.terrain.material);  // the terrain: instance 0
  for (const scenes::Object& o : f.objects) TessellateObject(f, o, config, &surface, &tiles);

  scenes::MjcfOptions opt;
  opt.include_parts = false;
  opt.include_terrain = false;
  const std::vector<Texcoord> texcoords = AddSurfaceTextures(f, &r, &opt.extra_assets);
  std::string geoms;
  AppendForestTiles(tiles, texcoords, &opt.extra_assets, &geoms, &r);
  AppendTerrainTiles(f.terrain, config.terrain_tile_m, ground, texcoords, &opt.extra_assets, &geoms,
                     &r);
  opt.extra_worldbody = geoms + extra_worldbody;
  r.xml = scenes::ForestToMjcf(f, opt);
  return r;
}

}  // namespace sylva::sim
