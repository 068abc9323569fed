#include "reports/plots/chart.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace interlock::plots {
namespace {

constexpr double kFontSize = 13.0;
constexpr double kTitleSize = 15.0;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

// An SVG surface and its drawing context; Finish() flushes the file and reports failure.
struct Canvas {
  Surface surface;
  Context cr;
  std::string path;
  Canvas(const std::string& file, double width, double height)
      : surface(cairo_svg_surface_create(file.c_str(), width, height)), path(file) {
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("cannot create " + file + ": " +
                               cairo_status_to_string(cairo_surface_status(surface.get())));
    }
    cr.reset(cairo_create(surface.get()));
    cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
  }
  void Finish() {
    cr.reset();
    cairo_surface_finish(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("writing " + path + " failed: " +
                               cairo_status_to_string(cairo_surface_status(surface.get())));
    }
  }
};

void SetColor(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

// Text anchored at (x, y): ax, ay in {0, 0.5, 1} pick left/centre/right and top/middle/bottom.
void Text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay,
          double size = kFontSize, double angle = 0.0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -ax * e.width - e.x_bearing, -ay * e.height - e.y_bearing);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

std::string TickText(double v, double step) {
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3) return fmt::format("{:.2g}", v);
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  return fmt::format("{:.{}f}", v, decimals);
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Fix() {
    if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
      const double pad = std::abs(hi) > 0 ? 0.1 * std::abs(hi) : 1.0;
      lo -= pad;
      hi += pad;
    }
  }
};

// A plot area with its data ranges: maps data to pixels and draws the axes.
struct PlotArea {
  double left, top, right, bottom;  // pixel box
  Range x, y;
  std::vector<double> x_ticks, y_ticks;
  bool x_log = false;  // x, x_ticks hold log10 of the data; Px takes the data itself
  double Px(double v) const {
    if (x_log) v = v > 0.0 ? std::log10(v) : -std::numeric_limits<double>::infinity();
    return left + (v - x.lo) / (x.hi - x.lo) * (right - left);
  }
  double Py(double v) const { return bottom - (v - y.lo) / (y.hi - y.lo) * (bottom - top); }

  void Prepare(bool y_fixed = false) {
    x.Fix();
    y.Fix();
    x_ticks = x_log ? LogTicks(x.lo, x.hi) : NiceTicks(x.lo, x.hi);
    y_ticks = NiceTicks(y.lo, y.hi);
    if (x_log) {
      // A log axis spans its data's decades' 1-2-5 ticks around the data, not whole decades.
      const double lo = x.lo, hi = x.hi;
      for (double t : x_ticks) {
        if (t <= lo) x.lo = t;
      }
      for (auto t = x_ticks.rbegin(); t != x_ticks.rend(); ++t) {
        if (*t >= hi) x.hi = *t;
      }
      std::erase_if(x_ticks, [&](double t) { return t < x.lo - 1e-9 || t > x.hi + 1e-9; });
    } else {
      x.lo = std::min(x.lo, x_ticks.front());
      x.hi = std::max(x.hi, x_ticks.back());
    }
    if (y_fixed) {
      std::erase_if(y_ticks, [&](double t) { return t < y.lo - 1e-9 || t > y.hi + 1e-9; });
      return;
    }
    y.lo = std::min(y.lo, y_ticks.front());
    y.hi = std::max(y.hi, y_ticks.back());
  }

  // log10 of the 1, 2, 5 × 10^k values over [lo, hi] (given as log10), one beyond each end.
  static std::vector<double> LogTicks(double lo, double hi) {
    std::vector<double> ticks;
    for (int d = static_cast<int>(std::floor(lo)) - 1; d <= static_cast<int>(std::ceil(hi)); ++d) {
      for (double m : {1.0, 2.0, 5.0}) ticks.push_back(std::log10(m) + d);
    }
    return ticks;
  }

  void DrawAxes(cairo_t* cr, const std::string& x_label, const std::string& y_label,
                double font = kFontSize) const {
    cairo_set_line_width(cr, 1.0);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    for (double t : x_ticks) {
      const double px = Px(x_log ? std::pow(10.0, t) : t);
      cairo_move_to(cr, px, top);
      cairo_line_to(cr, px, bottom);
    }
    for (double t : y_ticks) {
      cairo_move_to(cr, left, Py(t));
      cairo_line_to(cr, right, Py(t));
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_rectangle(cr, left, top, right - left, bottom - top);
    cairo_stroke(cr);
    const double xs = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
    const double ys = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
    for (double t : x_ticks) {
      const double v = x_log ? std::pow(10.0, t) : t;
      const std::string label = x_log ? fmt::format("{:g}", v) : TickText(t, xs);
      Text(cr, label, Px(v), bottom + 5, 0.5, 0.0, font);
    }
    for (double t : y_ticks) Text(cr, TickText(t, ys), left - 6, Py(t), 1.0, 0.5, font);
    if (!x_label.empty()) Text(cr, x_label, 0.5 * (left + right), bottom + 8 + 2 * font, 0.5, 0.0, font);
    if (!y_label.empty()) {
      Text(cr, y_label, left - 14 - 3.2 * font, 0.5 * (top + bottom), 0.5, 0.5, font, -M_PI / 2);
    }
  }
};

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  auto nice = [](double v, bool round) {
    const double e = std::floor(std::log10(v));
    const double f = v / std::pow(10.0, e);
    double n;
    if (round) n = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    else n = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
    return n * std::pow(10.0, e);
  };
  if (!(hi > lo)) hi = lo + 1.0;
  const double range = nice(hi - lo, false);
  const double step = nice(range / std::max(1, target_count - 1), true);
  std::vector<double> ticks;
  for (double t = std::floor(lo / step) * step; t <= std::ceil(hi / step) * step + 0.5 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

Rgb PaletteColor(int i) {
  static constexpr Rgb kOkabeIto[] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000},
                                      {0.000, 0.620, 0.451}, {0.800, 0.475, 0.655},
                                      {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914},
                                      {0.941, 0.894, 0.259}, {0.0, 0.0, 0.0}};
  return kOkabeIto[static_cast<std::size_t>(i) % 8];
}

Rgb Viridis(double t) {
  static constexpr Rgb kStops[] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458},
                                   {0.254, 0.265, 0.530}, {0.207, 0.372, 0.553},
                                   {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                                   {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441},
                                   {0.478, 0.821, 0.318}, {0.741, 0.873, 0.150},
                                   {0.993, 0.906, 0.144}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 10.0;
  const int i = std::min(9, static_cast<int>(t));
  const double f = t - i;
  const Rgb& a = kStops[i];
  const Rgb& b = kStops[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

namespace {

// An × of 8 px centred on (px, py), in the current colour.
void DrawCross(cairo_t* cr, double px, double py, double line_width) {
  cairo_set_line_width(cr, line_width);
  cairo_move_to(cr, px - 4, py - 4);
  cairo_line_to(cr, px + 4, py + 4);
  cairo_move_to(cr, px - 4, py + 4);
  cairo_line_to(cr, px + 4, py - 4);
  cairo_stroke(cr);
}

void DrawMarker(cairo_t* cr, const Series& s, double px, double py) {
  if (s.cross) {
    DrawCross(cr, px, py, 1.8);
    return;
  }
  cairo_new_sub_path(cr);
  cairo_arc(cr, px, py, 3.5, 0, 2 * M_PI);
  if (s.hollow) {
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

void DrawSeries(cairo_t* cr, const PlotArea& f, const Series& s) {
  const double dash[] = {6.0, 4.0};
  const std::size_t n = std::min(s.x.size(), s.y.size());
  // The band first, under every line: lower edge forward, upper edge back.
  if (s.band_lo.size() == s.x.size() && s.band_hi.size() == s.x.size() && !s.x.empty()) {
    cairo_set_source_rgba(cr, s.color.r, s.color.g, s.color.b, 0.18);
    bool any = false;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.band_lo[k])) continue;
      if (any) cairo_line_to(cr, f.Px(s.x[k]), f.Py(s.band_lo[k]));
      else cairo_move_to(cr, f.Px(s.x[k]), f.Py(s.band_lo[k]));
      any = true;
    }
    for (std::size_t k = s.x.size(); k-- > 0;) {
      if (std::isfinite(s.band_hi[k])) cairo_line_to(cr, f.Px(s.x[k]), f.Py(s.band_hi[k]));
    }
    if (any) cairo_close_path(cr);
    cairo_fill(cr);
  }
  SetColor(cr, s.color);
  cairo_set_line_width(cr, s.width);
  cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0.0);
  if (s.line) {
    bool started = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        started = false;
        continue;
      }
      if (started) cairo_line_to(cr, f.Px(s.x[k]), f.Py(s.y[k]));
      else cairo_move_to(cr, f.Px(s.x[k]), f.Py(s.y[k]));
      started = true;
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, dash, 0, 0.0);
  if (s.markers) {
    for (std::size_t k = 0; k < n; ++k) {
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) DrawMarker(cr, s, f.Px(s.x[k]), f.Py(s.y[k]));
    }
  }
}

}  // namespace

void WriteSvg(const Chart& chart, const std::string& path) {
  int entries = 0;
  for (const Series& s : chart.series) entries += !s.label.empty();
  const bool legend = entries > 0 && chart.legend_width > 0;
  const bool below = legend && chart.legend_below;
  const double right_margin = legend && !below ? chart.legend_width : 30.0;
  const double legend_height = below ? 18.0 * entries + 10.0 : 0.0;
  Canvas canvas(path, chart.width, chart.height + legend_height);
  cairo_t* cr = canvas.cr.get();
  PlotArea f{80.0, 40.0, chart.width - right_margin, chart.height - 60.0, {}, {}, {}, {}};
  f.x_log = chart.x_log;
  auto add_x = [&](double v) {
    if (!chart.x_log) f.x.Add(v);
    else if (v > 0.0) f.x.Add(std::log10(v));
  };
  for (const Series& s : chart.series) {
    for (double v : s.x) add_x(v);
    for (double v : s.y) f.y.Add(v);
    for (double v : s.band_lo) f.y.Add(v);
    for (double v : s.band_hi) f.y.Add(v);
  }
  for (const VerticalLine& v : chart.vertical_lines) add_x(v.x);
  if (chart.y_from_zero) f.y.Add(0.0);
  const bool y_fixed = std::isfinite(chart.y_min) && std::isfinite(chart.y_max);
  if (y_fixed) f.y.lo = chart.y_min, f.y.hi = chart.y_max;
  f.Prepare(y_fixed);
  SetColor(cr, {0.1, 0.1, 0.1});
  Text(cr, chart.title, 0.5 * chart.width, 12, 0.5, 0.0, kTitleSize);
  f.DrawAxes(cr, chart.x_label, chart.y_label);
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.right - f.left, f.bottom - f.top);
  cairo_clip(cr);
  for (const Series& s : chart.series) DrawSeries(cr, f, s);
  const double dash[] = {5.0, 4.0};
  for (std::size_t k = 0; k < chart.vertical_lines.size(); ++k) {
    const VerticalLine& v = chart.vertical_lines[k];
    SetColor(cr, v.color);
    cairo_set_line_width(cr, 1.2);
    cairo_set_dash(cr, dash, v.dashed ? 2 : 0, 0.0);
    cairo_move_to(cr, f.Px(v.x), f.top);
    cairo_line_to(cr, f.Px(v.x), f.bottom);
    cairo_stroke(cr);
    cairo_set_dash(cr, dash, 0, 0.0);
    // Labels staggered down the line so that two close lines' labels do not overlap.
    Text(cr, v.label, f.Px(v.x) + 4, f.top + 6 + 16 * static_cast<double>(k), 0.0, 0.0, 11.0);
  }
  SetColor(cr, {0.1, 0.1, 0.1});
  for (const PointLabel& l : chart.point_labels) {
    if (std::isfinite(l.x) && std::isfinite(l.y)) Text(cr, l.text, f.Px(l.x) + 6, f.Py(l.y) - 4, 0.0, 1.0, 10.0);
  }
  cairo_restore(cr);
  // Legend to the right of the plot, or under it (its entries from the plot's left edge).
  double ly = below ? f.bottom + 56 : f.top + 4;
  const double lx = below ? f.left - 12 : f.right;
  for (const Series& s : chart.series) {
    if (s.label.empty() || !legend) continue;
    if (!s.band_lo.empty()) {
      cairo_set_source_rgba(cr, s.color.r, s.color.g, s.color.b, 0.18);
      cairo_rectangle(cr, lx + 12, ly, 24, 12);
      cairo_fill(cr);
    }
    SetColor(cr, s.color);
    cairo_set_line_width(cr, s.width);
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0.0);
    if (s.line) {
      cairo_move_to(cr, lx + 12, ly + 6);
      cairo_line_to(cr, lx + 36, ly + 6);
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, dash, 0, 0.0);
    if (s.markers) DrawMarker(cr, s, lx + 24, ly + 6);
    SetColor(cr, {0.1, 0.1, 0.1});
    Text(cr, s.label, lx + 42, ly + 6, 0.0, 0.5, 11.0);
    ly += 18;
  }
  canvas.Finish();
}

void WriteScatterMatrixSvg(const std::vector<std::string>& names,
                           const std::vector<std::vector<double>>& points,
                           const std::vector<double>& values, const std::string& value_label,
                           const std::string& title, const std::string& path,
                           const std::vector<ScatterMark>& marks) {
  const std::size_t d = names.size();
  const std::size_t pairs = d < 2 ? 1 : d * (d - 1) / 2;
  const std::size_t columns = std::min<std::size_t>(pairs, 3);
  const std::size_t rows = (pairs + columns - 1) / columns;
  const double panel = 300.0, margin_left = 20.0, margin_top = 40.0, bar = 90.0;
  const double width = margin_left + columns * panel + bar, height = margin_top + rows * panel + 10;
  Canvas canvas(path, width, height);
  cairo_t* cr = canvas.cr.get();
  SetColor(cr, {0.1, 0.1, 0.1});
  Text(cr, title, 0.5 * width, 12, 0.5, 0.0, kTitleSize);
  Range v;
  for (double x : values) v.Add(x);
  v.Fix();
  std::size_t panel_index = 0;
  for (std::size_t i = 0; i < d; ++i) {
    for (std::size_t j = i + 1; j < d || (d == 1 && j == 1); ++j) {
      const std::size_t r = panel_index / columns, c = panel_index % columns;
      ++panel_index;
      const double x0 = margin_left + c * panel, y0 = margin_top + r * panel;
      PlotArea f{x0 + 70, y0 + 10, x0 + panel - 15, y0 + panel - 60, {}, {}, {}, {}};
      const std::size_t yi = d == 1 ? 0 : j;
      for (const std::vector<double>& p : points) {
        f.x.Add(p[i]);
        f.y.Add(d == 1 ? 0.0 : p[yi]);
      }
      for (const ScatterMark& m : marks) {
        if (m.point.size() != d) continue;
        f.x.Add(m.point[i]);
        f.y.Add(d == 1 ? 0.0 : m.point[yi]);
      }
      f.Prepare();
      SetColor(cr, {0.1, 0.1, 0.1});
      f.DrawAxes(cr, names[i], d == 1 ? "" : names[yi], 10.0);
      for (std::size_t k = 0; k < points.size(); ++k) {
        const double px = f.Px(points[k][i]), py = f.Py(d == 1 ? 0.0 : points[k][yi]);
        if (k < values.size() && std::isfinite(values[k])) {
          SetColor(cr, Viridis((values[k] - v.lo) / (v.hi - v.lo)));
          cairo_arc(cr, px, py, 5.0, 0, 2 * M_PI);
          cairo_fill(cr);
        } else {
          cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
          DrawCross(cr, px, py, 1.5);
        }
      }
      for (const ScatterMark& m : marks) {
        if (m.point.size() != d) continue;
        const double px = f.Px(m.point[i]), py = f.Py(d == 1 ? 0.0 : m.point[yi]);
        cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
        cairo_set_line_width(cr, 1.8);
        cairo_new_sub_path(cr);
        cairo_arc(cr, px, py, 8.0, 0, 2 * M_PI);
        cairo_stroke(cr);
        Text(cr, m.label, px + 10, py - 6, 0.0, 1.0, 10.0);
      }
      if (d == 1) break;
    }
    if (d == 1) break;
  }
  // Colour bar.
  const double bx = width - bar + 15, by0 = margin_top + 20, by1 = margin_top + std::min(260.0, rows * panel) - 40;
  for (int k = 0; k < 100; ++k) {
    SetColor(cr, Viridis(1.0 - k / 99.0));
    cairo_rectangle(cr, bx, by0 + k * (by1 - by0) / 100.0, 16, (by1 - by0) / 100.0 + 0.5);
    cairo_fill(cr);
  }
  SetColor(cr, {0.1, 0.1, 0.1});
  Text(cr, fmt::format("{:.3g}", v.hi), bx + 20, by0, 0.0, 0.5, 10.0);
  Text(cr, fmt::format("{:.3g}", v.lo), bx + 20, by1, 0.0, 0.5, 10.0);
  Text(cr, value_label, bx + 8, by1 + 14, 0.5, 0.0, 10.0);
  canvas.Finish();
}

}  // namespace interlock::plots
