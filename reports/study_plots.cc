#include "reports/study_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "reports/cyclic_table.h"
#include "reports/gradation_curves.h"
#include "reports/plots/chart.h"
#include "reports/plots/specimen_render.h"
#include "study/store/frame_file.h"
#include "reports/record_stats.h"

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

void Write(const Chart& chart, const std::string& path, ReportFiles& files) {
  try {
    plots::WriteSvg(chart, path);
  } catch (const std::runtime_error& e) {
    throw StoreError(e.what());
  }
  files.files.push_back(path);
}

std::string MetricOf(const StudySpec& spec) {
  if (spec.kind == StudyKind::kCalibrate) return spec.calibrate.metric;
  return spec.objective ? spec.objective->metric : "";
}

void Convergence(const ResultStore& store, const StudySpec& spec, const std::string& dir,
                 ReportFiles& files) {
  const std::string metric = MetricOf(spec);
  if (metric.empty() || spec.kind == StudyKind::kSingle) return;
  const bool maximize = spec.objective && spec.objective->sense == ObjectiveSense::kMaximize &&
                        spec.kind != StudyKind::kCalibrate;
  Series all{"each evaluation", {}, {}, PaletteColor(0), false, true};
  Series best{spec.kind == StudyKind::kCalibrate ? "closest to the target so far" : "best so far",
              {}, {}, PaletteColor(1), true, false};
  Series confirmed{"confirmation fidelity", {}, {}, PaletteColor(2), false, true};
  // Higher is better: the value itself, its negative, or (calibration) minus the miss.
  const auto score = [&](double v) {
    if (spec.kind == StudyKind::kCalibrate) return -std::abs(v - spec.calibrate.target);
    return maximize ? v : -v;
  };
  double best_value = std::numeric_limits<double>::quiet_NaN();
  for (const EvaluationRecord& e : store.evaluations()) {
    if (e.status != EvaluationStatus::kOk) continue;
    const double v = report_stats::Of(e, metric).mean;
    if (IsConfirmationPhase(e.phase)) {
      confirmed.x.push_back(static_cast<double>(e.index));
      confirmed.y.push_back(e.objective);
      continue;
    }
    all.x.push_back(static_cast<double>(e.index));
    all.y.push_back(v);
    if (std::isnan(best_value) || score(v) > score(best_value)) best_value = v;
    best.x.push_back(static_cast<double>(e.index));
    best.y.push_back(best_value);
  }
  if (all.x.empty()) return;
  Chart chart;
  chart.title = fmt::format("{}: {} against evaluation", spec.name, metric);
  chart.x_label = "evaluation (store index)";
  chart.y_label = metric + " (SI units)";
  chart.series = {all, best};
  if (!confirmed.x.empty()) chart.series.push_back(confirmed);
  if (spec.kind == StudyKind::kCalibrate && best.x.size() > 0) {
    chart.series.push_back({"target", {best.x.front(), best.x.back()},
                            {spec.calibrate.target, spec.calibrate.target}, PaletteColor(7), true,
                            false, true});
  }
  Write(chart, dir + "/convergence.svg", files);
}

void DesignPoints(const ResultStore& store, const StudySpec& spec, const std::string& dir,
                  ReportFiles& files) {
  const std::string metric = MetricOf(spec);
  if (spec.design.variables.size() < 2 || metric.empty()) return;
  std::vector<std::string> names;
  for (const VariableSpec& v : spec.design.variables) names.push_back(v.name);
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  for (const EvaluationRecord& e : store.evaluations()) {
    if (IsConfirmationPhase(e.phase) || e.point.size() != names.size()) continue;
    points.push_back(e.point);
    values.push_back(e.status == EvaluationStatus::kOk ? report_stats::Of(e, metric).mean
                                                        : std::numeric_limits<double>::quiet_NaN());
  }
  if (points.empty()) return;
  const std::string path = dir + "/design_points.svg";
  try {
    plots::WriteScatterMatrixSvg(names, points, values, metric,
                                 fmt::format("{}: design points coloured by {}", spec.name, metric),
                                 path);
  } catch (const std::runtime_error& e) {
    throw StoreError(e.what());
  }
  files.files.push_back(path);
}

void CyclicPlots(const ResultStore& store, const StudySpec& spec, const std::string& dir,
                 ReportFiles& files) {
  // Best first, at most 8 cases, so that the chart stays legible.
  std::vector<const EvaluationRecord*> ok;
  for (const EvaluationRecord& e : store.evaluations()) {
    if (e.status == EvaluationStatus::kOk && FirstOk(e)) ok.push_back(&e);
  }
  if (ok.empty()) return;
  const bool maximize = spec.objective && spec.objective->sense == ObjectiveSense::kMaximize;
  if (spec.objective) {
    std::stable_sort(ok.begin(), ok.end(), [&](auto* a, auto* b) {
      return maximize ? a->objective > b->objective : a->objective < b->objective;
    });
  }
  if (ok.size() > 8) ok.resize(8);
  // The thesis's 500-cycle ruts only where the curves come near 500 cycles: beside a
  // 10-cycle curve they would squeeze it into the axis.
  double longest = 0.0;
  for (const EvaluationRecord* e : ok) {
    if (const TimeSeries* s = FindSeries(*FirstOk(*e), "rut_vs_cycle"); s && !s->x.empty()) {
      longest = std::max(longest, s->x.back());
    }
  }
  const bool show_thesis = longest >= 250.0;
  Chart chart;
  chart.title = fmt::format("{}: rut against load cycles (first replicate)", spec.name);
  chart.x_label = "cycle";
  chart.y_label = "rut [mm]";
  chart.y_from_zero = true;
  int colour = 0;
  for (const EvaluationRecord* e : ok) {
    const ReplicateResult* r = FirstOk(*e);
    const std::string label = ShortPoint(spec, *e) + (IsConfirmationPhase(e->phase) ? " confirm" : "");
    for (const auto& [name, dashed] : {std::pair{"rut_vs_cycle", false},
                                       std::pair{"rut_unstabilized_vs_cycle", true}}) {
      const TimeSeries* s = FindSeries(*r, name);
      if (!s) continue;
      Series line{dashed ? "" : label, s->x, {}, PaletteColor(colour), true, false, dashed};
      for (double y : s->y) line.y.push_back(1e3 * y);
      chart.series.push_back(line);
    }
    const ThesisCyclicResult* t = ThesisCaseOf(spec, *e);
    if (t && show_thesis) {
      chart.series.push_back({fmt::format("thesis {} at 500 (with / without)", t->name),
                              {500.0, 500.0}, {1e3 * t->rut_stabilized, 1e3 * t->rut_unstabilized},
                              PaletteColor(colour), false, true});
    }
    ++colour;
  }
  chart.series.push_back({"dashed: unstabilized twin", {}, {}, {0.3, 0.3, 0.3}, true, false, true});
  Write(chart, dir + "/rut_vs_cycles.svg", files);

  // Porosity profile of the best evaluation.
  const EvaluationRecord* best =
      store.best_index() >= 0 ? &store.evaluations().at(static_cast<std::size_t>(store.best_index())) : ok.front();
  if (const ReplicateResult* r = FirstOk(*best)) {
    Chart p;
    p.title = fmt::format("{}: porosity against height, evaluation {}", spec.name, best->index);
    p.x_label = "porosity [-]";
    p.y_label = "height above the subgrade [m]";
    int c = 0;
    for (const char* name : {"porosity_profile_first", "porosity_profile_last"}) {
      if (const TimeSeries* s = FindSeries(*r, name)) {
        p.series.push_back({std::string(name) == "porosity_profile_first" ? "after cycle 1" : "after the last cycle",
                            s->y, s->x, PaletteColor(c++), true, true});
      }
    }
    if (!p.series.empty()) Write(p, dir + "/porosity_profile.svg", files);
  }
}

// Still renders of the latest frame of each run that exported frames (DIR/specimens/frames-*.h5,
// beside the store), at most four runs, stabilized ones first.
void Renders(const ResultStore& store, const std::string& dir, ReportFiles& files) {
  namespace fs = std::filesystem;
  const fs::path specimens = fs::path(store.path()).parent_path() / "specimens";
  std::error_code ec;
  if (!fs::is_directory(specimens, ec)) return;
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(specimens, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("frames-", 0) == 0 && entry.path().extension() == ".h5") found.push_back(entry.path());
  }
  std::sort(found.begin(), found.end(), [](const fs::path& a, const fs::path& b) {
    const bool sa = a.string().find("-stabilized") != std::string::npos;
    const bool sb = b.string().find("-stabilized") != std::string::npos;
    return sa != sb ? sa : a < b;
  });
  if (found.size() > 4) found.resize(4);
  for (const fs::path& h5 : found) {
    std::vector<Frame> frames;
    try {
      frames = ReadFrames(h5.string());
    } catch (const StoreError&) {
      continue;  // still being written, or not a frame file
    }
    if (frames.empty()) continue;
    const Frame& last = frames.back();
    const std::string stem = h5.stem().string();
    try {
      const std::string section = dir + "/" + stem + "-section.png";
      plots::RenderCrossSectionPng(last, stem, section);
      files.files.push_back(section);
      const std::string grid = dir + "/" + stem + "-geogrid.png";
      if (plots::RenderGeogridPng(last, stem + ": geogrid bonds", grid)) files.files.push_back(grid);
    } catch (const std::runtime_error& e) {
      throw StoreError(e.what());
    }
    const fs::path xdmf = fs::path(h5).replace_extension(".xdmf");
    if (fs::exists(xdmf, ec)) files.files.push_back(xdmf.string());
  }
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
  Write(chart, dir + "/force_extension.svg", files);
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
  Write(chart, dir + "/heap_profile.svg", files);
}

}  // namespace

void WriteStudyPlots(const ResultStore& store, const StudySpec& spec, const std::string& directory,
                     ReportFiles& files) {
  Convergence(store, spec, directory, files);
  DesignPoints(store, spec, directory, files);
  if (spec.test.name == "cyclic_plate") {
    WriteGradationCurves(store, spec, directory, files);
    CyclicPlots(store, spec, directory, files);
    Renders(store, directory, files);
  }
  if (spec.test.name == "rib_tensile") RibPlots(store, spec, directory, files);
  if (spec.test.name == "angle_of_repose") ReposePlots(store, spec, directory, files);
}

}  // namespace interlock
