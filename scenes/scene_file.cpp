#include "scenes/scene_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace sylva::scenes {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "sylva.scene";
constexpr int kVersion = 1;

json PartToJson(const Part& p) {
  return json::array({ShapeName(p.shape), p.material, p.pos.x(), p.pos.y(), p.pos.z(), p.quat.w(),
                      p.quat.x(), p.quat.y(), p.quat.z(), p.size.x(), p.size.y(), p.size.z()});
}

Eigen::Vector3d Vec3(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

Part PartFromJson(const json& j) {
  Part p;
  const auto shape = ParseShape(j.at(0).get<std::string>());
  if (!shape) throw std::invalid_argument("unknown shape '" + j.at(0).get<std::string>() + "'");
  if (j.size() != 12) throw std::invalid_argument("a part has 12 fields");
  p.shape = *shape;
  p.material = j.at(1).get<std::uint16_t>();
  p.pos = {j.at(2).get<double>(), j.at(3).get<double>(), j.at(4).get<double>()};
  p.quat = Eigen::Quaterniond(j.at(5).get<double>(), j.at(6).get<double>(), j.at(7).get<double>(),
                              j.at(8).get<double>());
  p.size = {j.at(9).get<double>(), j.at(10).get<double>(), j.at(11).get<double>()};
  return p;
}

// Reads `key` of `j`, naming the JSON path in the error.
const json& At(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_object() || !j.contains(key))
    throw std::invalid_argument("missing key '" + path + key + "'");
  return j.at(key);
}

// Semantic checks after parsing: what a consumer (MJCF, Embree, pictures) relies on.
void CheckForest(const Forest& f) {
  auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  if (!(f.size_x >= 10 && f.size_y >= 10 && f.size_x <= 2000 && f.size_y <= 2000))
    throw std::invalid_argument("'size_m' must be in [10, 2000] m per side");
  const Terrain& t = f.terrain;
  if (!(t.dx > 0 && t.dy > 0 && std::isfinite(t.x0) && std::isfinite(t.y0)))
    throw std::invalid_argument("'terrain': dx and dy must be > 0 and x0, y0 finite");
  if (std::abs(t.size_x() - f.size_x) > 1e-6 * f.size_x ||
      std::abs(t.size_y() - f.size_y) > 1e-6 * f.size_y)
    throw std::invalid_argument("'terrain' does not span 'size_m' ((nx - 1) dx and (ny - 1) dy)");
  for (double h : t.heights) {
    if (!std::isfinite(h)) throw std::invalid_argument("'terrain.heights' must be finite");
  }
  if (t.material >= f.materials.size())
    throw std::invalid_argument("'terrain.material' index out of range");
  for (const Tree& tr : f.trees) {
    if (!(tr.dbh_m > 0 && tr.height_m > 0 && finite(tr.base)))
      throw std::invalid_argument("a tree needs dbh_m > 0, height_m > 0 and a finite base");
    if (!f.FindObject(tr.trunk_id))
      throw std::invalid_argument("a tree's trunk_id " + std::to_string(tr.trunk_id) +
                                  " is no object");
  }
  for (std::size_t i = 0; i < f.objects.size(); ++i) {
    const Object& o = f.objects[i];
    const std::string where =
        " (objects[" + std::to_string(i) + "], id " + std::to_string(o.id) + ")";
    if (o.parts.empty()) throw std::invalid_argument("an object needs at least one part" + where);
    if (o.tree >= static_cast<std::int32_t>(f.trees.size()) || o.tree < -1)
      throw std::invalid_argument("'tree' index out of range" + where);
    for (const Part& p : o.parts) {
      const double qn = p.quat.norm();
      if (!(std::abs(qn - 1.0) < 1e-6))
        throw std::invalid_argument("a part's quaternion is not unit length" + where);
      if (!finite(p.pos) || !finite(p.size))
        throw std::invalid_argument("a part's position and size must be finite" + where);
      const int n = p.shape == Shape::kEllipsoid ? 3 : 2;
      for (int k = 0; k < n; ++k) {
        if (!(p.size[k] > 0)) throw std::invalid_argument("a part's size must be > 0" + where);
      }
    }
  }
}

}  // namespace

std::string SceneToJson(const Forest& f) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["stand"] = f.stand;
  j["seed"] = f.seed;
  j["size_m"] = {f.size_x, f.size_y};
  json mats = json::array();
  for (const auto& m : f.materials) {
    mats.push_back({{"name", m.name}, {"rgb", m.rgb}, {"nir", m.nir}, {"lidar_903", m.lidar_903}});
  }
  j["materials"] = mats;
  const Terrain& t = f.terrain;
  j["terrain"] = {{"nx", t.nx},
                  {"ny", t.ny},
                  {"x0", t.x0},
                  {"y0", t.y0},
                  {"dx", t.dx},
                  {"dy", t.dy},
                  {"material", t.material},
                  {"heights", t.heights}};
  json trees = json::array();
  for (const auto& tr : f.trees) {
    trees.push_back({{"trunk_id", tr.trunk_id},
                     {"crown_id", tr.crown_id},
                     {"species", tr.species},
                     {"base", {tr.base.x(), tr.base.y(), tr.base.z()}},
                     {"dbh_m", tr.dbh_m},
                     {"height_m", tr.height_m},
                     {"crown_base_m", tr.crown_base_m},
                     {"crown_radius_m", tr.crown_radius_m},
                     {"dead", tr.dead}});
  }
  j["trees"] = trees;
  json objects = json::array();
  for (const auto& o : f.objects) {
    json parts = json::array();
    for (const auto& p : o.parts) parts.push_back(PartToJson(p));
    objects.push_back({{"id", o.id},
                       {"class", ClassName(o.cls)},
                       {"kind", o.kind},
                       {"tree", o.tree},
                       {"parts", parts}});
  }
  j["objects"] = objects;
  return j.dump() + "\n";
}

namespace {

Terrain TerrainFromJson(const json& t) {
  Terrain terrain;
  terrain.nx = At(t, "nx", "terrain.").get<int>();
  terrain.ny = At(t, "ny", "terrain.").get<int>();
  terrain.x0 = At(t, "x0", "terrain.").get<double>();
  terrain.y0 = At(t, "y0", "terrain.").get<double>();
  terrain.dx = At(t, "dx", "terrain.").get<double>();
  terrain.dy = At(t, "dy", "terrain.").get<double>();
  terrain.material = At(t, "material", "terrain.").get<std::uint16_t>();
  terrain.heights = At(t, "heights", "terrain.").get<std::vector<double>>();
  if (terrain.nx < 2 || terrain.ny < 2 ||
      terrain.heights.size() != static_cast<std::size_t>(terrain.nx) * terrain.ny)
    throw std::invalid_argument("'terrain.heights' must hold nx * ny >= 4 values");
  return terrain;
}

Tree TreeFromJson(const json& tr) {
  Tree rec;
  rec.trunk_id = At(tr, "trunk_id", "trees[].").get<std::uint32_t>();
  rec.crown_id = At(tr, "crown_id", "trees[].").get<std::uint32_t>();
  rec.species = At(tr, "species", "trees[].").get<std::string>();
  rec.base = Vec3(At(tr, "base", "trees[]."));
  rec.dbh_m = At(tr, "dbh_m", "trees[].").get<double>();
  rec.height_m = At(tr, "height_m", "trees[].").get<double>();
  rec.crown_base_m = At(tr, "crown_base_m", "trees[].").get<double>();
  rec.crown_radius_m = At(tr, "crown_radius_m", "trees[].").get<double>();
  rec.dead = At(tr, "dead", "trees[].").get<bool>();
  return rec;
}

// The objects, ids increasing; `where` names the one being read, for the error message.
std::vector<Object> ObjectsFromJson(const json& objects, std::size_t materials,
                                    std::string* where) {
  std::vector<Object> out;
  std::uint32_t last_id = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    *where = " (objects[" + std::to_string(i) + "])";
    const json& o = objects[i];
    Object obj;
    obj.id = At(o, "id", "objects[].").get<std::uint32_t>();
    if (obj.id <= last_id) throw std::invalid_argument("object ids must be increasing and > 0");
    last_id = obj.id;
    const std::string cls = At(o, "class", "objects[].").get<std::string>();
    const auto parsed = ParseClass(cls);
    if (!parsed) throw std::invalid_argument("unknown class '" + cls + "'");
    obj.cls = *parsed;
    obj.kind = At(o, "kind", "objects[].").get<std::string>();
    obj.tree = At(o, "tree", "objects[].").get<std::int32_t>();
    for (const auto& p : At(o, "parts", "objects[].")) {
      obj.parts.push_back(PartFromJson(p));
      if (obj.parts.back().material >= materials)
        throw std::invalid_argument("part material index out of range");
    }
    out.push_back(std::move(obj));
  }
  return out;
}

}  // namespace

Forest SceneFromJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw SceneFileError(source + ": not valid JSON at byte " + std::to_string(e.byte) + ": " +
                         e.what());
  }
  std::string where;
  try {
    if (At(j, "format", "") != kFormat)
      throw std::invalid_argument("'format' is not \"sylva.scene\"");
    if (At(j, "version", "").get<int>() != kVersion)
      throw std::invalid_argument("'version' " + j["version"].dump() +
                                  " is not supported (expected 1)");
    Forest f;
    f.stand = At(j, "stand", "").get<std::string>();
    f.seed = At(j, "seed", "").get<std::uint64_t>();
    f.size_x = At(j, "size_m", "").at(0).get<double>();
    f.size_y = j["size_m"].at(1).get<double>();
    for (const auto& m : At(j, "materials", "")) {
      Material mat;
      mat.name = At(m, "name", "materials[].").get<std::string>();
      mat.rgb = At(m, "rgb", "materials[].").get<std::array<double, 3>>();
      mat.nir = At(m, "nir", "materials[].").get<double>();
      mat.lidar_903 = At(m, "lidar_903", "materials[].").get<double>();
      f.materials.push_back(mat);
    }
    f.terrain = TerrainFromJson(At(j, "terrain", ""));
    for (const auto& tr : At(j, "trees", "")) f.trees.push_back(TreeFromJson(tr));
    f.objects = ObjectsFromJson(At(j, "objects", ""), f.materials.size(), &where);
    where.clear();
    CheckForest(f);
    return f;
  } catch (const std::exception& e) {  // nlohmann type errors and our own schema errors
    throw SceneFileError(source + ": " + e.what() + where);
  }
}

void SaveScene(const Forest& forest, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << SceneToJson(forest);
  if (!out) throw std::runtime_error("failed writing " + path);
}

Forest LoadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneFileError(path + ": cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return SceneFromJson(ss.str(), path);
}

}  // namespace sylva::scenes
