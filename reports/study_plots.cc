#include "reports/study_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "reports/cyclic_plots.h"
#include "reports/gradation_curves.h"
#include "reports/plots/chart.h"
#include "reports/record_stats.h"
#include "reports/reference_designs.h"

namespace interlock {
namespace {

using report_stats::FindSeries;

using plots::Chart;
using plots::PaletteColor;
using plots::Series;

// The first succeeded replicate of an evaluation, or nullptr.
const ReplicateResult* FirstOk(const EvaluationRecord& e) {
  for (const ReplicateResult& r : e.replicates) {
    if (r.status == EvaluationStatus::kOk) return &r;
  }
  return nullptr;
}

std::string ShortPoint(const StudySpec& spec, const EvaluationRecord& e) {
  std::string text = fmt::format("#{}", e.index);
  for (std::size_t i = 0; i < e.point.size() && i < spec.design.variables.size(); ++i) {
    text += fmt::format(" {:.2g}", e.point[i]);
  }
  return text;
}

std::string MetricOf(const StudySpec& spec) {
  if (spec.kind == StudyKind::kCalibrate) return spec.calibrate.metric;
  return spec.objective ? spec.objective->metric : "";
}

// The label of a confirmation-phase evaluation beside its marker: the reference's name, or
// "candidate".
std::string ConfirmationName(const StudySpec& spec, const EvaluationRecord& e) {
  const std::string name = CaseLabel(spec, e, false);
  return ReferenceNameOf(e).empty() && e.phase != "reference" ? "candidate " + std::to_string(e.index) : name;
}

void Convergence(const ResultStore& store, const StudySpec& spec, const std::string& dir,
                 ReportFiles& files) {
  const std::string metric = MetricOf(spec);
  if (metric.empty() || spec.kind == StudyKind::kSingle) return;
  const bool maximize = spec.objective && spec.objective->sense == ObjectiveSense::kMaximize &&
                        spec.kind != StudyKind::kCalibrate;
  const report_stats::ShownUnit unit = report_stats::ShownUnitOf(report_stats::MetricUnit(spec, metric));
  Series all("each evaluation", {}, {}, PaletteColor(0), false, true);
  Series best(spec.kind == StudyKind::kCalibrate ? "closest to the target so far" : "best so far",
              {}, {}, PaletteColor(1), true, false);
  Series confirmed("confirmation fidelity", {}, {}, PaletteColor(2), false, true);
  Series failed("failed (drawn on the axis)", {}, {}, {0.8, 0.1, 0.1}, false, true);
  Series skipped("skipped: a constraint (not run)", {}, {}, {0.55, 0.55, 0.55}, false, true);
  failed.cross = true;
  skipped.hollow = true;
  // Higher is better: the value itself, its negative, or (calibration) minus the miss.
  const auto score = [&](double v) {
    if (spec.kind == StudyKind::kCalibrate) return -std::abs(v - spec.calibrate.target);
    return maximize ? v : -v;
  };
  Chart chart;
  double best_value = std::numeric_limits<double>::quiet_NaN();
  for (const EvaluationRecord& e : store.evaluations()) {
    const auto x = static_cast<double>(e.index);
    if (e.status != EvaluationStatus::kOk) {
      (e.status == EvaluationStatus::kSkipped ? skipped : failed).x.push_back(x);
      continue;
    }
    const double v = unit.factor * report_stats::Of(e, metric).mean;
    if (IsConfirmationPhase(e.phase)) {
      confirmed.x.push_back(x);
      confirmed.y.push_back(unit.factor * e.objective);
      chart.point_labels.push_back({x, unit.factor * e.objective, ConfirmationName(spec, e)});
      continue;
    }
    all.x.push_back(x);
    all.y.push_back(v);
    if (std::isnan(best_value) || score(v) > score(best_value)) best_value = v;
    best.x.push_back(x);
    best.y.push_back(best_value);
  }
  if (all.x.empty()) return;
  // Failed and skipped evaluations have no value: markers along the bottom of the plotted range.
  double floor = all.y.front();
  for (double v : all.y) floor = std::min(floor, v);
  for (double v : confirmed.y) floor = std::min(floor, v);
  for (Series* s : {&failed, &skipped}) s->y.assign(s->x.size(), floor);
  chart.title = fmt::format("{}: {} against evaluation", spec.name, metric);
  chart.x_label = "evaluation (store index)";
  chart.y_label = unit.Label(metric);
  chart.series = {all, best};
  for (Series* s : {&confirmed, &failed, &skipped}) {
    if (!s->x.empty()) chart.series.push_back(*s);
  }
  if (spec.kind == StudyKind::kCalibrate && best.x.size() > 0) {
    const double target = unit.factor * spec.calibrate.target;
    chart.series.push_back(Series("target", {best.x.front(), best.x.back()}, {target, target},
                                  PaletteColor(7), true, false, true));
  }
  WriteChartFile(chart, dir + "/convergence.svg", files);
}

void DesignPoints(const ResultStore& store, const StudySpec& spec, const std::string& dir,
                  ReportFiles& files) {
  const std::string metric = MetricOf(spec);
  if (spec.design.variables.size() < 2 || metric.empty()) return;
  std::vector<std::string> names;
  for (const VariableSpec& v : spec.design.variables) names.push_back(v.name);
  const report_stats::ShownUnit unit = report_stats::ShownUnitOf(report_stats::MetricUnit(spec, metric));
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  for (const EvaluationRecord& e : store.evaluations()) {
    if (IsConfirmationPhase(e.phase) || e.point.size() != names.size()) continue;
    points.push_back(e.point);
    values.push_back(e.status == EvaluationStatus::kOk
                         ? unit.factor * report_stats::Of(e, metric).mean
                         : std::numeric_limits<double>::quiet_NaN());
  }
  if (points.empty()) return;
  // The best design and the references, ringed and named in every panel.
  std::vector<plots::ScatterMark> marks;
  for (const NamedDesign& d : ReportedDesigns(store, spec)) {
    marks.push_back({d.record->point, d.best ? "best" : d.label});
  }
  const std::string path = dir + "/design_points.svg";
  try {
    plots::WriteScatterMatrixSvg(names, points, values, unit.Label(metric),
                                 fmt::format("{}: design points coloured by {}", spec.name, metric),
                                 path, marks);
  } catch (const std::runtime_error& e) {
    throw StoreError(e.what());
  }
  files.files.push_back(path);
}

void RibPlots(const ResultStore& store, const StudySpec& spec, const std::string& dir,
              ReportFiles& files) {
  Chart chart;
  chart.title = fmt::format("{}: single-rib tensile test", spec.name);
  chart.x_label = "extension [mm]";
  chart.y_label = "force [N]";
  int colour = 0;
  double max_extension = 0.0;
  for (const EvaluationRecord& e : store.evaluations()) {
    const ReplicateResult* r = FirstOk(e);
    if (!r || colour >= 8) continue;
    const TimeSeries* s = FindSeries(*r, "force_vs_extension");
    if (!s) continue;
    Series line{ShortPoint(spec, e), {}, s->y, PaletteColor(colour++), true, false};
    for (double x : s->x) {
      line.x.push_back(1e3 * x);
      max_extension = std::max(max_extension, x);
    }
    chart.series.push_back(line);
  }
  if (chart.series.empty()) return;
  if (spec.kind == StudyKind::kCalibrate && spec.calibrate.metric == "stiffness") {
    // The target stiffness as a line through the origin: F = k · extension.
    chart.series.push_back({"target stiffness", {0.0, 1e3 * max_extension},
                            {0.0, spec.calibrate.target * max_extension}, PaletteColor(7), true,
                            false, true});
  }
  WriteChartFile(chart, dir + "/force_extension.svg", files);
}

void ReposePlots(const ResultStore& store, const StudySpec& spec, const std::string& dir,
                 ReportFiles& files) {
  const EvaluationRecord* best =
      store.best_index() >= 0 ? &store.evaluations().at(static_cast<std::size_t>(store.best_index())) : nullptr;
  if (!best) return;
  const ReplicateResult* r = FirstOk(*best);
  if (!r) return;
  const TimeSeries* s = FindSeries(*r, "surface_profile");
  if (!s || s->x.empty()) return;
  Chart chart;
  chart.title = fmt::format("{}: heap surface, evaluation {}", spec.name, best->index);
  chart.x_label = "radius [m]";
  chart.y_label = "height [m]";
  chart.series.push_back({"surface profile", s->x, s->y, PaletteColor(0), true, true});
  const auto angle = r->metrics.find("angle_of_repose_deg");
  if (angle != r->metrics.end()) {
    // The fitted slope drawn through the profile's centroid.
    double cx = 0.0, cy = 0.0;
    for (std::size_t k = 0; k < s->x.size(); ++k) cx += s->x[k], cy += s->y[k];
    cx /= s->x.size();
    cy /= s->y.size();
    const double slope = -std::tan(angle->second * M_PI / 180.0);
    const double x0 = *std::min_element(s->x.begin(), s->x.end());
    const double x1 = *std::max_element(s->x.begin(), s->x.end());
    chart.series.push_back({fmt::format("fitted slope {:.1f}°", angle->second), {x0, x1},
                            {cy + slope * (x0 - cx), cy + slope * (x1 - cx)}, PaletteColor(1),
                            true, false, true});
  }
  WriteChartFile(chart, dir + "/heap_profile.svg", files);
}

}  // namespace

void WriteStudyPlots(const ResultStore& store, const StudySpec& spec, const std::string& directory,
                     ReportFiles& files) {
  Convergence(store, spec, directory, files);
  DesignPoints(store, spec, directory, files);
  if (spec.test.name == "cyclic_plate") {
    WriteGradationCurves(store, spec, directory, files);
    WriteCyclicPlots(store, spec, directory, files);
  }
  if (spec.test.name == "rib_tensile") RibPlots(store, spec, directory, files);
  if (spec.test.name == "angle_of_repose") ReposePlots(store, spec, directory, files);
}

}  // namespace interlock
