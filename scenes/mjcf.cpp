#include "scenes/mjcf.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sylva::scenes {
namespace {

double ElevationRange(const Terrain& t) { return std::max(t.MaxHeight() - t.MinHeight(), 1e-3); }

void AppendHfield(const Terrain& t, const std::string& file, std::string* out) {
  *out += fmt::format(R"(    <hfield name="terrain" file="{}" size="{:.9g} {:.9g} {:.9g} 1"/>)",
                      file, 0.5 * t.size_x(), 0.5 * t.size_y(), ElevationRange(t));
  *out += "\n";
}

}  // namespace

std::string MjcfRgba(const Material& m) {
  return fmt::format("{:.3g} {:.3g} {:.3g} 1", m.rgb[0], m.rgb[1], m.rgb[2]);
}

std::string TerrainHfield(const Terrain& t) {
  const std::int32_t header[2] = {t.ny, t.nx};
  std::string bytes(sizeof(header) + sizeof(float) * t.heights.size(), '\0');
  std::memcpy(bytes.data(), header, sizeof(header));
  const double lo = t.MinHeight(), range = ElevationRange(t);
  for (std::size_t i = 0; i < t.heights.size(); ++i) {
    const float v = static_cast<float>((t.heights[i] - lo) / range);
    std::memcpy(bytes.data() + sizeof(header) + sizeof(float) * i, &v, sizeof(float));
  }
  return bytes;
}

void WriteMjcf(const Forest& forest, const std::string& dir, const MjcfOptions& options) {
  const std::filesystem::path d(dir);
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"scene.xml", ForestToMjcf(forest, options)},
        {options.hfield_file, TerrainHfield(forest.terrain)}}) {
    std::ofstream out(d / name, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + (d / name).string());
  }
}

std::string ForestToMjcf(const Forest& f, const MjcfOptions& opt) {
  const Terrain& t = f.terrain;
  const double extent = std::max(f.size_x, f.size_y);
  std::string out;
  out.reserve(200 * f.PartCount() + 16 * t.heights.size() + opt.extra_assets.size() +
              opt.extra_worldbody.size() + 4096);
  out += fmt::format("<mujoco model=\"{}\">\n", opt.model_name);
  out += "  <compiler angle=\"radian\"/>\n";
  out += "  <option timestep=\"0.001\"><flag contact=\"disable\"/></option>\n";
  out += fmt::format(
      "  <visual>\n    <global offwidth=\"{}\" offheight=\"{}\"/>\n"
      "    <map znear=\"0.05\" zfar=\"{:.6g}\"/>\n    <quality shadowsize=\"4096\" "
      "offsamples=\"0\" numslices=\"12\" numstacks=\"6\"/>\n"
      "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.4 0.4 0.4\"/>\n  </visual>\n",
      opt.offscreen_width, opt.offscreen_height, 4 * extent);
  out += "  <asset>\n";
  out += fmt::format(
      "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"{} {} {}\" rgb2=\"{} "
      "{} {}\" width=\"256\" "
      "height=\"256\"/>\n",
      kSkyZenithRgb[0], kSkyZenithRgb[1], kSkyZenithRgb[2], kSkyHorizonRgb[0], kSkyHorizonRgb[1],
      kSkyHorizonRgb[2]);
  // Bark, leaves, litter, soil and rock are nearly matte (MuJoCo's default specular, 0.5, is a
  // plastic's).
  out += fmt::format("    <material name=\"{}\" specular=\"0.05\" shininess=\"0.1\"/>\n",
                     kMatteMaterial);
  if (opt.include_terrain) AppendHfield(t, opt.hfield_file, &out);
  out += opt.extra_assets;
  out += "  </asset>\n  <worldbody>\n";
  out += fmt::format(
      "    <light name=\"sun\" directional=\"true\" pos=\"0 0 {:.6g}\" dir=\"-0.3 -0.2 -1\" "
      "diffuse=\"0.7 0.7 0.65\"/>\n",
      t.MaxHeight() + 100);
  if (opt.include_terrain) {
    out += fmt::format(
        "    <geom name=\"terrain\" type=\"hfield\" hfield=\"terrain\" pos=\"{:.9g} {:.9g} "
        "{:.9g}\" "
        "material=\"{}\" rgba=\"{}\" group=\"0\"/>\n",
        t.x0 + 0.5 * t.size_x(), t.y0 + 0.5 * t.size_y(), t.MinHeight(), kMatteMaterial,
        MjcfRgba(f.materials.at(t.material)));
  }
  for (const Object& o : opt.include_parts ? f.objects : std::vector<Object>{}) {
    for (const Part& p : o.parts) {
      out += fmt::format(
          "    <geom type=\"{}\" pos=\"{:.9g} {:.9g} {:.9g}\" quat=\"{:.9g} {:.9g} {:.9g} "
          "{:.9g}\" ",
          ShapeName(p.shape), p.pos.x(), p.pos.y(), p.pos.z(), p.quat.w(), p.quat.x(), p.quat.y(),
          p.quat.z());
      if (p.shape == Shape::kEllipsoid) {
        out += fmt::format("size=\"{:.7g} {:.7g} {:.7g}\"", p.size.x(), p.size.y(), p.size.z());
      } else {
        out += fmt::format("size=\"{:.7g} {:.7g}\"", p.size.x(), p.size.y());
      }
      out += fmt::format(
          " material=\"{}\" rgba=\"{}\" group=\"{}\" contype=\"0\" conaffinity=\"0\"/>\n",
          kMatteMaterial, MjcfRgba(f.materials.at(p.material)),
          o.cls == SemanticClass::kCanopy ? 1 : 0);
    }
  }
  out += opt.extra_worldbody;
  out += "  </worldbody>\n</mujoco>\n";
  return out;
}

}  // namespace sylva::scenes
