#include "reports/cyclic_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "reports/cyclic_table.h"
#include "reports/plots/chart.h"
#include "reports/plots/specimen_render.h"
#include "reports/record_stats.h"
#include "reports/reference_designs.h"
#include "study/store/frame_file.h"
#include "study/store/sha256.h"

namespace interlock {

using plots::Chart;
using plots::PaletteColor;
using plots::Series;
using report_stats::FindSeries;

ReplicateBand BandOf(const EvaluationRecord& e, const std::string& series, double factor) {
  ReplicateBand band;
  std::vector<const TimeSeries*> curves;
  for (const ReplicateResult& r : e.replicates) {
    if (r.status != EvaluationStatus::kOk) continue;
    if (const TimeSeries* s = FindSeries(r, series); s && !s->x.empty()) curves.push_back(s);
  }
  if (curves.empty()) return band;
  band.replicates = static_cast<int>(curves.size());
  std::size_t n = curves.front()->x.size();
  for (const TimeSeries* s : curves) n = std::min({n, s->x.size(), s->y.size()});
  for (std::size_t k = 0; k < n; ++k) {
    double sum = 0.0, sum2 = 0.0;
    for (const TimeSeries* s : curves) sum += factor * s->y[k];
    const double m = sum / static_cast<double>(curves.size());
    for (const TimeSeries* s : curves) sum2 += std::pow(factor * s->y[k] - m, 2);
    const double c = static_cast<double>(curves.size());
    const double se = curves.size() > 1 ? std::sqrt(sum2 / (c - 1.0) / c) : 0.0;
    band.x.push_back(curves.front()->x[k]);
    band.mean.push_back(m);
    band.lo.push_back(m - se);
    band.hi.push_back(m + se);
  }
  return band;
}

std::string CaseLabel(const StudySpec& spec, const EvaluationRecord& e, bool best) {
  std::string reference = ReferenceNameOf(e);
  for (const ReferenceDesignSpec& r : spec.confirm.references) {
    if (reference.empty() && e.phase == "reference" && e.point == r.point) reference = r.name;
  }
  if (!reference.empty()) return reference;
  if (spec.design.variables.empty()) return fmt::format("evaluation {}", e.index);
  return (best ? "best: " : "") + DesignVariablesText(spec, e);
}

std::string FrameRunKey(const EvaluationRecord& e) {
  return e.resolved_parameters.empty() ? "" : Sha256Hex(e.resolved_parameters).substr(0, 12);
}

namespace {

// The best design, the references, then the best screened ones: at most 6, each once.
std::vector<NamedDesign> RutCases(const ResultStore& store, const StudySpec& spec) {
  std::vector<NamedDesign> cases;
  for (const NamedDesign& d : ReportedDesigns(store, spec)) {
    if (d.record->status == EvaluationStatus::kOk) cases.push_back(d);
  }
  std::vector<const EvaluationRecord*> rest;
  for (const EvaluationRecord& e : store.evaluations()) {
    if (e.status == EvaluationStatus::kOk && !IsConfirmationPhase(e.phase)) rest.push_back(&e);
  }
  const bool maximize = spec.objective && spec.objective->sense == ObjectiveSense::kMaximize;
  if (spec.objective) {
    std::stable_sort(rest.begin(), rest.end(), [&](auto* a, auto* b) {
      return maximize ? a->objective > b->objective : a->objective < b->objective;
    });
  }
  for (const EvaluationRecord* e : rest) {
    if (cases.size() >= 6) break;
    const bool listed = std::any_of(cases.begin(), cases.end(),
                                    [&](const NamedDesign& d) { return d.record == e; });
    if (!listed) cases.push_back({e, "", cases.empty()});
  }
  return cases;
}

void RutCurves(const ResultStore& store, const StudySpec& spec, const std::string& dir,
               ReportFiles& files) {
  const std::vector<NamedDesign> cases = RutCases(store, spec);
  Chart chart;
  chart.title = fmt::format("{}: rut against load cycles", spec.name);
  chart.x_label = "cycle";
  chart.y_label = "rut [mm]";
  chart.y_from_zero = true;
  chart.legend_below = true;  // the curves' names are the designs' variables: long
  double longest = 0.0;
  int colour = 0;
  std::vector<std::pair<const ThesisCyclicResult*, int>> theses;  // with its curve's colour
  for (const NamedDesign& d : cases) {
    std::string label = CaseLabel(spec, *d.record, d.best);
    if (!IsConfirmationPhase(d.record->phase) && spec.confirm.best > 0) label += ", screening";
    bool drawn = false;
    for (const auto& [name, dashed] : {std::pair{"rut_vs_cycle", false},
                                       std::pair{"rut_unstabilized_vs_cycle", true}}) {
      const ReplicateBand band = BandOf(*d.record, name, 1e3);
      if (band.x.empty()) continue;
      Series line(dashed ? "" : fmt::format("{} ({} replicate{})", label, band.replicates,
                                            band.replicates == 1 ? "" : "s"),
                  band.x, band.mean, PaletteColor(colour), true, false, dashed);
      if (band.replicates > 1) line.band_lo = band.lo, line.band_hi = band.hi;
      line.width = d.best ? 2.5 : 1.5;
      chart.series.push_back(std::move(line));
      longest = std::max(longest, band.x.back());
      drawn = true;
    }
    if (drawn) theses.emplace_back(ThesisCaseOf(spec, *d.record), colour++);
  }
  if (chart.series.empty()) return;
  // The thesis's 500-cycle ruts only where the curves come near 500 cycles: beside a
  // 10-cycle curve they would squeeze it into the axis.
  if (longest >= 250.0) {
    for (const auto& [thesis, c] : theses) {
      if (!thesis) continue;
      chart.series.push_back(Series(fmt::format("thesis {} at 500 (with / without)", thesis->name),
                                    {500.0, 500.0},
                                    {1e3 * thesis->rut_stabilized, 1e3 * thesis->rut_unstabilized},
                                    PaletteColor(c), false, true));
    }
  }
  chart.series.push_back(Series("dashed: without the geogrid", {}, {}, {0.3, 0.3, 0.3}, true, false, true));
  chart.series.push_back(Series("band: mean ± s.e. over the replicates", {}, {}, {0.6, 0.6, 0.6}, false));
  WriteChartFile(chart, dir + "/rut_vs_cycles.svg", files);
}

void PorosityProfile(const ResultStore& store, const StudySpec& spec, const std::string& dir,
                     ReportFiles& files) {
  if (store.best_index() < 0) return;
  const EvaluationRecord& best = store.evaluations().at(static_cast<std::size_t>(store.best_index()));
  const ReplicateResult* r = nullptr;
  for (const ReplicateResult& rep : best.replicates) {
    if (!r && rep.status == EvaluationStatus::kOk) r = &rep;
  }
  if (!r) return;
  Chart p;
  p.title = fmt::format("Porosity against height: best design (evaluation {}), seed {}", best.index,
                        r->seed);
  p.x_label = "porosity [-]";
  p.y_label = "height above the subgrade [mm]";
  p.width = 900.0;
  int c = 0;
  for (const char* name : {"porosity_profile_first", "porosity_profile_last"}) {
    const TimeSeries* s = FindSeries(*r, name);
    if (!s || s->x.size() < 2) continue;
    Series line(std::string(name) == "porosity_profile_first" ? "after cycle 1" : "after the last cycle",
                {}, {}, PaletteColor(c++), true, true);
    // Slabs reaching above the prepared layer's surface hold air above the rough surface, not
    // porosity; the top slab of the profile always does.
    const double slice = s->x[1] - s->x[0];
    const double surface = report_stats::Of(best, "surface_height").mean;
    for (std::size_t k = 0; k + 1 < s->x.size() && k < s->y.size(); ++k) {
      if (std::isfinite(surface) && s->x[k] + 0.5 * slice > surface) break;
      line.x.push_back(s->y[k]);
      line.y.push_back(1e3 * s->x[k]);
    }
    p.series.push_back(std::move(line));
  }
  if (p.series.empty()) return;
  // The geogrid lies on lift geogrid_lift of `lifts` equal lifts: its nominal level.
  const double thickness = report_stats::Number(spec, best, "/layer_thickness");
  const double lifts = report_stats::Number(spec, best, "/lifts");
  const double lift = report_stats::Number(spec, best, "/geogrid_lift");
  const bool stabilized = report_stats::Option(spec, best, "/stabilized") != nlohmann::json(false);
  if (stabilized && std::isfinite(thickness * lifts * lift) && lifts > 0) {
    const double level = 1e3 * thickness * lift / lifts;
    double lo = 1.0, hi = 0.0;
    for (const Series& s : p.series) {
      for (double x : s.x) lo = std::min(lo, x), hi = std::max(hi, x);
    }
    p.series.push_back(Series(fmt::format("geogrid (nominal, top of lift {:.0f}: {:.0f} mm)", lift, level),
                              {lo, hi}, {level, level}, {0.3, 0.3, 0.3}, true, false, true));
  }
  WriteChartFile(p, dir + "/porosity_profile.svg", files);
}

// frames-KEY-seedS-CASE.h5 -> KEY, S, CASE; false for another name.
bool ParseFrameName(const std::string& stem, std::string& key, std::string& seed, std::string& which) {
  if (stem.rfind("frames-", 0) != 0) return false;
  const std::size_t a = stem.find("-seed", 7);
  if (a == std::string::npos) return false;
  const std::size_t b = stem.find('-', a + 5);
  if (b == std::string::npos) return false;
  key = stem.substr(7, a - 7);
  seed = stem.substr(a + 5, b - a - 5);
  which = stem.substr(b + 1);
  return true;
}

void Renders(const ResultStore& store, const StudySpec& spec, const std::string& dir,
             ReportFiles& files) {
  namespace fs = std::filesystem;
  const fs::path specimens = fs::path(store.path()).parent_path() / "specimens";
  std::error_code ec;
  if (!fs::is_directory(specimens, ec)) return;
  std::map<std::string, const EvaluationRecord*> by_key;  // the latest record of each run key
  for (const EvaluationRecord& e : store.evaluations()) {
    if (const std::string key = FrameRunKey(e); !key.empty()) by_key[key] = &e;
  }
  struct Found {
    fs::path path;
    const EvaluationRecord* record;
    std::string seed, which;
  };
  std::vector<Found> found;
  for (const auto& entry : fs::directory_iterator(specimens, ec)) {
    std::string key, seed, which;
    if (entry.path().extension() != ".h5" || !ParseFrameName(entry.path().stem().string(), key, seed, which)) continue;
    const auto record = by_key.find(key);
    if (record != by_key.end()) found.push_back({entry.path(), record->second, seed, which});
  }
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    if ((a.which == "stabilized") != (b.which == "stabilized")) return a.which == "stabilized";
    return a.path < b.path;
  });
  if (found.size() > 4) found.resize(4);
  for (const Found& f : found) {
    std::vector<Frame> frames;
    try {
      frames = ReadFrames(f.path.string());
    } catch (const StoreError&) {
      continue;  // still being written, or not a frame file
    }
    if (frames.empty()) continue;
    const Frame& last = frames.back();
    const std::string title = fmt::format(
        "evaluation {} ({}), seed {}, {}, {}", f.record->index, CaseLabel(spec, *f.record, false),
        f.seed, last.label == 0 ? "before loading" : fmt::format("after cycle {}", last.label),
        f.which == "stabilized" ? "with the geogrid" : "without the geogrid");
    const std::string stem = fmt::format("evaluation-{}-seed{}-{}", f.record->index, f.seed, f.which);
    try {
      const std::string section = dir + "/" + stem + "-section.png";
      plots::RenderCrossSectionPng(last, title, section);
      files.files.push_back(section);
      const std::string grid = dir + "/" + stem + "-geogrid.png";
      if (plots::RenderGeogridPng(last, title + ": geogrid bonds", grid)) files.files.push_back(grid);
    } catch (const std::runtime_error& e) {
      throw StoreError(e.what());
    }
    const fs::path xdmf = fs::path(f.path).replace_extension(".xdmf");
    if (fs::exists(xdmf, ec)) files.files.push_back(xdmf.string());
  }
}

}  // namespace

void WriteCyclicPlots(const ResultStore& store, const StudySpec& spec, const std::string& directory,
                      ReportFiles& files) {
  RutCurves(store, spec, directory, files);
  PorosityProfile(store, spec, directory, files);
  Renders(store, spec, directory, files);
}

}  // namespace interlock
