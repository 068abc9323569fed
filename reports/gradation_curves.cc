#include "reports/gradation_curves.h"

#include <fmt/format.h>

#include <cmath>

#include "reports/plots/chart.h"
#include "reports/record_stats.h"
#include "reports/reference_designs.h"
#include "study/lab/geogrid/product_table.h"

namespace interlock {

GridOpening GridOpeningOf(const StudySpec& spec, const EvaluationRecord& e) {
  GridOpening g;
  g.product = report_stats::Text(spec, e, "/geogrid/product");
  if (g.product.empty()) return g;
  try {
    const geogrid::GeogridProduct& p = geogrid::FindProduct(g.product);
    g.rib_length = p.rib_length;
    // An equilateral triangle of side a holds a circle of diameter a/√3; the ribs' own width
    // takes half of it from each side (0 where the thesis gives none).
    g.aperture = p.rib_length / std::sqrt(3.0) - p.rib_width;
  } catch (const std::exception&) {
    // An unknown product (a store of another build): no opening to draw.
  }
  return g;
}

std::optional<DesignGradation> GradationOf(const StudySpec& spec, const EvaluationRecord& e) {
  if (spec.test.name != "cyclic_plate") return std::nullopt;
  DesignGradation g;
  const nlohmann::json sieve = report_stats::Option(spec, e, "/sieve");
  if (sieve.is_object() && sieve.contains("sizes") && sieve.contains("percent_passing")) {
    g.sieve = true;
    for (const auto& s : sieve.at("sizes")) g.sizes.push_back(s.get<double>());
    for (const auto& p : sieve.at("percent_passing")) g.passing.push_back(p.get<double>());
    return g.sizes.empty() ? std::nullopt : std::optional(g);
  }
  const double ratio = report_stats::Number(spec, e, "/dmax_over_rib");
  const double size_ratio = report_stats::Number(spec, e, "/size_ratio");
  g.fines = report_stats::Number(spec, e, "/fines_mass_fraction");
  const GridOpening grid = GridOpeningOf(spec, e);
  g.dmax = ratio * grid.rib_length;
  g.dmin = g.dmax / size_ratio;
  if (!std::isfinite(g.dmax) || !std::isfinite(g.dmin) || !std::isfinite(g.fines)) {
    return std::nullopt;
  }
  return g;
}

void GradationCurve(const DesignGradation& g, std::vector<double>& size_mm,
                    std::vector<double>& passing) {
  size_mm.clear();
  passing.clear();
  if (g.sieve) {
    for (std::size_t k = 0; k < g.sizes.size() && k < g.passing.size(); ++k) {
      size_mm.push_back(1e3 * g.sizes[k]);
      passing.push_back(g.passing[k]);
    }
    return;
  }
  const double lo = 1e3 * g.dmin, hi = 1e3 * g.dmax, f = 100.0 * g.fines;
  size_mm = {0.5 * lo, lo, lo, hi, hi, 2.0 * hi};
  passing = {0.0, 0.0, f, f, 100.0, 100.0};
}

void WriteGradationCurves(const ResultStore& store, const StudySpec& spec,
                          const std::string& directory, ReportFiles& files) {
  const std::vector<NamedDesign> designs = ReportedDesigns(store, spec);
  if (designs.empty()) return;
  plots::Chart chart;
  chart.title = "Gradation of the best design and the references";
  chart.x_label = "sieve size [mm] (log scale)";
  chart.y_label = "passing [% by mass]";
  chart.y_min = 0.0;
  chart.y_max = 100.0;
  chart.height = 420.0;
  int colour = 0;
  for (const NamedDesign& d : designs) {
    const std::optional<DesignGradation> g = GradationOf(spec, *d.record);
    if (!g) continue;
    plots::Series s;
    s.label = d.label;
    GradationCurve(*g, s.x, s.y);
    s.color = plots::PaletteColor(colour++);
    s.width = d.best ? 2.5 : 1.5;
    s.dashed = !d.best;
    s.markers = g->sieve;
    chart.series.push_back(std::move(s));
  }
  if (chart.series.empty()) return;
  const GridOpening grid = GridOpeningOf(spec, *designs.front().record);
  if (std::isfinite(grid.aperture)) {
    chart.vertical_lines.push_back(
        {1e3 * grid.aperture, fmt::format("{} aperture {:.1f} mm", grid.product, 1e3 * grid.aperture),
         {0.35, 0.35, 0.35}, true});
    chart.vertical_lines.push_back(
        {1e3 * grid.rib_length, fmt::format("rib length {:.1f} mm", 1e3 * grid.rib_length),
         {0.35, 0.35, 0.35}, false});
  }
  WriteChartFile(chart, directory + "/gradation_curves.svg", files);
}

}  // namespace interlock
