#include "scenes/topdown.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace sylva::scenes {
namespace {

constexpr int kMargin = 40;
constexpr int kLegendWidth = 190;
constexpr int kTitleHeight = 30;

struct View {
  double scale, x_min, y_max;
  double Px(double x) const { return kMargin + (x - x_min) * scale; }
  double Py(double y) const { return kTitleHeight + kMargin + (y_max - y) * scale; }
};

void SetColour(cairo_t* cr, const Eigen::Vector3d& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.x(), c.y(), c.z(), alpha);
}

// Hillshaded terrain in the ground material's colour, one cell per terrain cell.
void DrawTerrain(cairo_t* cr, const Forest& f, const View& v) {
  const Terrain& t = f.terrain;
  const auto& rgb = f.materials.at(t.material).rgb;
  const Eigen::Vector3d base = Eigen::Vector3d(rgb[0], rgb[1], rgb[2]).cwiseSqrt();  // to ~sRGB
  const Eigen::Vector3d sun = Eigen::Vector3d(-1, 1, 1.5).normalized();
  for (int iy = 0; iy + 1 < t.ny; ++iy) {
    for (int ix = 0; ix + 1 < t.nx; ++ix) {
      const double x = t.x0 + (ix + 0.5) * t.dx, y = t.y0 + (iy + 0.5) * t.dy;
      const double shade = 0.55 + 0.45 * std::max(0.0, t.Normal(x, y).dot(sun));
      SetColour(cr, (base * shade * 1.3).cwiseMin(1.0));
      cairo_rectangle(cr, v.Px(x - 0.5 * t.dx), v.Py(y + 0.5 * t.dy), t.dx * v.scale + 0.6,
                      t.dy * v.scale + 0.6);
      cairo_fill(cr);
    }
  }
}

void DrawPart(cairo_t* cr, const Part& p, const View& v, double min_px) {
  const Eigen::Matrix3d R = p.quat.toRotationMatrix();
  if (p.shape == Shape::kEllipsoid) {
    const Eigen::Vector3d ax = R.col(0);
    cairo_save(cr);
    cairo_translate(cr, v.Px(p.pos.x()), v.Py(p.pos.y()));
    cairo_rotate(cr, -std::atan2(ax.y(), ax.x()));
    cairo_scale(cr, std::max(p.size.x() * v.scale, min_px), std::max(p.size.y() * v.scale, min_px));
    cairo_arc(cr, 0, 0, 1, 0, 2 * M_PI);
    cairo_restore(cr);
    cairo_fill(cr);
    return;
  }
  const Eigen::Vector3d a = p.pos - R.col(2) * p.size.y(), b = p.pos + R.col(2) * p.size.y();
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, std::max(2 * p.size.x() * v.scale, 2 * min_px));
  cairo_move_to(cr, v.Px(a.x()), v.Py(a.y()));
  cairo_line_to(cr, v.Px(b.x()), v.Py(b.y()));
  cairo_stroke(cr);
}

void DrawObjects(cairo_t* cr, const Forest& f, const View& v) {
  // Painter's order: ground cover, rocks, logs and shrubs, then canopy (translucent), then
  // trunks on top so that stems stay visible under the crowns.
  const SemanticClass order[] = {SemanticClass::kFuel, SemanticClass::kRock, SemanticClass::kOther,
                                 SemanticClass::kCanopy, SemanticClass::kTrunk};
  for (SemanticClass cls : order) {
    const double alpha = cls == SemanticClass::kCanopy ? 0.45 : 1.0;
    SetColour(cr, ClassColour(cls), alpha);
    for (const Object& o : f.objects) {
      if (o.cls != cls) continue;
      if (cls == SemanticClass::kTrunk) {
        DrawPart(cr, o.parts.front(), v, 1.2);  // the butt section marks the stem
      } else {
        for (const Part& p : o.parts) DrawPart(cr, p, v, 0.5);
      }
    }
  }
}

void DrawPath(cairo_t* cr, const TopdownOptions& opt, const View& v) {
  if (opt.path.size() < 2) return;
  cairo_set_source_rgb(cr, 0.85, 0.05, 0.05);
  cairo_set_line_width(cr, 2.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_move_to(cr, v.Px(opt.path.front().x()), v.Py(opt.path.front().y()));
  for (const auto& p : opt.path) cairo_line_to(cr, v.Px(p.x()), v.Py(p.y()));
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.8, 0.1);
  cairo_arc(cr, v.Px(opt.path.front().x()), v.Py(opt.path.front().y()), 6, 0, 2 * M_PI);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.85, 0.05, 0.05);
  cairo_rectangle(cr, v.Px(opt.path.back().x()) - 5, v.Py(opt.path.back().y()) - 5, 10, 10);
  cairo_fill(cr);
}

void DrawLegend(cairo_t* cr, const TopdownOptions& opt, double x0, double y0) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  double y = y0;
  for (int i = 0; i < kNumSemanticClasses; ++i) {
    const auto cls = static_cast<SemanticClass>(i);
    SetColour(cr, ClassColour(cls));
    cairo_rectangle(cr, x0, y, 18, 18);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x0 + 26, y + 14);
    cairo_show_text(cr, std::string(ClassName(cls)).c_str());
    y += 26;
  }
  if (opt.path.size() >= 2) {
    cairo_set_source_rgb(cr, 0.85, 0.05, 0.05);
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, x0, y + 9);
    cairo_line_to(cr, x0 + 18, y + 9);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x0 + 26, y + 14);
    cairo_show_text(cr, opt.path_label.c_str());
  }
}

void DrawScaleBar(cairo_t* cr, const View& v, double x0, double y0) {
  // The largest of 1-2-5 x 10^k metres that fits in 150 px.
  double len = 1;
  for (double cand : {1., 2., 5., 10., 20., 50., 100., 200., 500., 1000.}) {
    if (cand * v.scale <= 150) len = cand;
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, x0, y0, len * v.scale, 6);
  cairo_fill(cr);
  cairo_set_font_size(cr, 14);
  cairo_move_to(cr, x0, y0 - 6);
  cairo_show_text(cr, fmt::format("{} m", len).c_str());
}

}  // namespace

Eigen::Vector3d ClassColour(SemanticClass c) {
  switch (c) {
    case SemanticClass::kGround:
      return {0.80, 0.70, 0.55};
    case SemanticClass::kTrunk:
      return {0.45, 0.23, 0.07};
    case SemanticClass::kCanopy:
      return {0.13, 0.55, 0.13};
    case SemanticClass::kFuel:
      return {0.90, 0.62, 0.00};
    case SemanticClass::kRock:
      return {0.50, 0.50, 0.50};
    case SemanticClass::kOther:
      return {0.80, 0.47, 0.65};
  }
  return {0, 0, 0};
}

void WriteTopdownPng(const Forest& f, const TopdownOptions& opt, const std::string& png_path) {
  const double scale =
      opt.pixels_per_m > 0 ? opt.pixels_per_m : opt.max_side_px / std::max(f.size_x, f.size_y);
  const View v{scale, -0.5 * f.size_x, 0.5 * f.size_y};
  const int width = static_cast<int>(std::ceil(f.size_x * scale)) + 2 * kMargin + kLegendWidth;
  const int height = static_cast<int>(std::ceil(f.size_y * scale)) + 2 * kMargin + kTitleHeight;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());

  cairo_save(cr.get());
  cairo_rectangle(cr.get(), v.Px(v.x_min), v.Py(v.y_max), f.size_x * scale, f.size_y * scale);
  cairo_clip(cr.get());
  DrawTerrain(cr.get(), f, v);
  DrawObjects(cr.get(), f, v);
  DrawPath(cr.get(), opt, v);
  cairo_restore(cr.get());

  cairo_set_source_rgb(cr.get(), 0, 0, 0);
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr.get(), 16);
  cairo_move_to(cr.get(), kMargin, 24);
  const std::string title =
      !opt.title.empty()
          ? opt.title
          : fmt::format("{}  {:g} m x {:g} m  seed {}  ({} trees, {} objects)", f.stand, f.size_x,
                        f.size_y, f.seed, f.trees.size(), f.objects.size());
  cairo_show_text(cr.get(), title.c_str());
  const double legend_x = v.Px(-v.x_min) + 20;
  DrawLegend(cr.get(), opt, legend_x, kTitleHeight + kMargin);
  DrawScaleBar(cr.get(), v, legend_x, height - kMargin - 10);

  if (cairo_surface_write_to_png(surface.get(), png_path.c_str()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + png_path);
  }
}

}  // namespace sylva::scenes
