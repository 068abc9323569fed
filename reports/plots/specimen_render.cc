#include "reports/plots/specimen_render.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "reports/plots/chart.h"

namespace interlock::plots {
namespace {

struct Png {
  cairo_surface_t* surface;
  cairo_t* cr;
  Png(int width, int height)
      : surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)),
        cr(cairo_create(surface)) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Png() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  void Save(const std::string& path) {
    cairo_surface_flush(surface);
    if (cairo_surface_write_to_png(surface, path.c_str()) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("cannot write " + path);
    }
  }
  void Label(const std::string& text, double x, double y, double size = 14.0) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_font_size(cr, size);
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, text.c_str());
  }
};

// A scale bar of ScaleBarLength(width_m), drawn `scale` pixels per metre with its right end at
// (right, y), labelled in mm.
void ScaleBar(Png& png, double scale, double width_m, double right, double y) {
  const double bar = ScaleBarLength(width_m);
  const double left = right - bar * scale;
  cairo_set_source_rgb(png.cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(png.cr, 3.0);
  cairo_move_to(png.cr, left, y);
  cairo_line_to(png.cr, right, y);
  cairo_stroke(png.cr);
  cairo_set_line_width(png.cr, 1.5);
  for (const double x : {left, right}) {
    cairo_move_to(png.cr, x, y - 6);
    cairo_line_to(png.cr, x, y + 6);
    cairo_stroke(png.cr);
  }
  png.Label(fmt::format("{:.0f} mm", 1e3 * bar), left, y - 9, 12);
}

Rgb KindColor(std::int64_t kind) {
  switch (kind) {
    case 0: return {0.62, 0.55, 0.45};  // aggregate: stone
    case 1: return {0.90, 0.45, 0.05};  // geogrid: orange
    case 2: return {0.30, 0.33, 0.38};  // plate: steel
    default: return {0.6, 0.6, 0.6};
  }
}

// Diverging map: -1 blue, 0 white, +1 red.
Rgb Diverging(double t) {
  t = std::clamp(t, -1.0, 1.0);
  if (t >= 0) return {1.0, 1.0 - 0.85 * t, 1.0 - 0.85 * t};
  return {1.0 + 0.85 * t, 1.0 + 0.85 * t, 1.0};
}

}  // namespace

double ScaleBarLength(double width_m) {
  double bar = 0.01;
  for (const double candidate : {0.02, 0.05, 0.1, 0.2, 0.5}) {
    if (candidate <= 0.2 * width_m) bar = candidate;
  }
  return bar;
}

void RenderCrossSectionPng(const Frame& f, const std::string& title, const std::string& path) {
  const double y_plane = 0.5 * (f.lower[1] + f.upper[1]);
  double top = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.kind[i] <= 2) top = std::max(top, f.points[3 * i + 2] + f.radius[i]);
  }
  top = std::max(top, 1e-3);
  const double length = f.upper[0] - f.lower[0];
  const int width = 1000;
  const double scale = (width - 60.0) / length;
  const int height = static_cast<int>(top * scale + 90.0);
  Png png(width, height);
  auto px = [&](double x) { return 30.0 + (x - f.lower[0]) * scale; };
  auto pz = [&](double z) { return height - 40.0 - z * scale; };
  // Subgrade line.
  cairo_set_source_rgb(png.cr, 0.35, 0.25, 0.15);
  cairo_rectangle(png.cr, 30, pz(0.0), length * scale, 6);
  cairo_fill(png.cr);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double dy = f.points[3 * i + 1] - y_plane;
    const double r = f.radius[i];
    if (std::abs(dy) >= r) continue;
    const double cut = std::sqrt(r * r - dy * dy);  // radius of the section disc
    const double cx = px(f.points[3 * i]), cz = pz(f.points[3 * i + 2]), cr = cut * scale;
    const Rgb c = KindColor(f.kind[i]);
    // Shaded as if lit from the upper left: a radial gradient from a light spot to the rim.
    cairo_pattern_t* shade = cairo_pattern_create_radial(cx - 0.35 * cr, cz - 0.35 * cr, 0.1 * cr, cx, cz, cr);
    cairo_pattern_add_color_stop_rgb(shade, 0.0, std::min(1.0, c.r + 0.3), std::min(1.0, c.g + 0.3), std::min(1.0, c.b + 0.3));
    cairo_pattern_add_color_stop_rgb(shade, 1.0, 0.6 * c.r, 0.6 * c.g, 0.6 * c.b);
    cairo_set_source(png.cr, shade);
    cairo_arc(png.cr, cx, cz, std::max(cr, 0.8), 0, 2 * M_PI);
    cairo_fill(png.cr);
    cairo_pattern_destroy(shade);
  }
  png.Label(title, 30, 24);
  ScaleBar(png, scale, length, width - 30.0, 44.0);
  png.Label(fmt::format("vertical section y = {:.3f} m; box {:.3f} m wide; stone, geogrid (orange), "
                        "plate (grey); cycle {}", y_plane, length, f.label),
            30, height - 12, 12);
  png.Save(path);
}

bool RenderGeogridPng(const Frame& f, const std::string& title, const std::string& path) {
  if (f.bond_count() == 0) return false;
  const double lx = f.upper[0] - f.lower[0], ly = f.upper[1] - f.lower[1];
  const int width = 1000;
  const double scale = (width - 60.0) / lx;
  const int height = static_cast<int>(ly * scale + 110.0);
  Png png(width, height);
  auto px = [&](double x) { return 30.0 + (x - f.lower[0]) * scale; };
  auto py = [&](double y) { return 50.0 + (f.upper[1] - y) * scale; };
  double largest = 0.0;
  for (std::size_t k = 0; k < f.bond_count(); ++k) {
    if (!f.bond_broken[k]) largest = std::max(largest, std::abs(f.bond_normal_force[k]));
  }
  largest = std::max(largest, 1e-12);
  cairo_set_source_rgb(png.cr, 0.25, 0.25, 0.25);
  cairo_rectangle(png.cr, 30, 50, lx * scale, ly * scale);
  cairo_fill(png.cr);
  cairo_set_line_cap(png.cr, CAIRO_LINE_CAP_ROUND);
  for (std::size_t k = 0; k < f.bond_count(); ++k) {
    const std::int64_t a = f.bonds[2 * k], b = f.bonds[2 * k + 1];
    const Rgb c = f.bond_broken[k] ? Rgb{0.0, 0.0, 0.0} : Diverging(f.bond_normal_force[k] / largest);
    cairo_set_source_rgb(png.cr, c.r, c.g, c.b);
    cairo_set_line_width(png.cr, std::max(2.0, 2.0 * f.radius[static_cast<std::size_t>(a)] * scale));
    cairo_move_to(png.cr, px(f.points[3 * a]), py(f.points[3 * a + 1]));
    cairo_line_to(png.cr, px(f.points[3 * b]), py(f.points[3 * b + 1]));
    cairo_stroke(png.cr);
  }
  png.Label(title, 30, 24);
  ScaleBar(png, scale, lx, width - 30.0, height - 30.0);
  // Colour bar.
  for (int k = 0; k < 200; ++k) {
    const Rgb c = Diverging(k / 99.5 - 1.0);
    cairo_set_source_rgb(png.cr, c.r, c.g, c.b);
    cairo_rectangle(png.cr, 30 + k * 2, height - 40, 2, 12);
    cairo_fill(png.cr);
  }
  png.Label(fmt::format("bond normal force: compression {:.3g} N (blue) to tension {:.3g} N (red); "
                        "black: broken; seen from above, cycle {}", -largest, largest, f.label),
            30, height - 12, 12);
  png.Save(path);
  return true;
}

}  // namespace interlock::plots
