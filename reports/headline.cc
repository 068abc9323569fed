#include "reports/headline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "reports/cyclic_table.h"
#include "reports/gradation_curves.h"
#include "reports/html_table.h"
#include "reports/record_stats.h"
#include "reports/reference_designs.h"

namespace interlock {

namespace {

using html::Escape;
using html::Significant;
using report_stats::Of;
using report_stats::Stat;

template <typename... Args>
void Add(std::string& text, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(std::back_inserter(text), format, std::forward<Args>(args)...);
}

// "34.4 ± 3.4" from a value and its standard error in the same unit: the error to 2
// significant digits and the value to the same decimal place (no digits the scatter does not
// support; at most 4 significant ones); "—" when missing; no error for one replicate (0) or
// one lost in rounding (a spread of 1e-14 between identical replicates).
std::string WithError(double value, double error) {
  if (!std::isfinite(value)) return "—";
  if (!std::isfinite(error) || error <= 1e-9 * std::abs(value)) return Significant(value);
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(error))));
  const int value_digits =
      value == 0.0 ? 1 : 1 + static_cast<int>(std::floor(std::log10(std::abs(value))));
  if (value_digits + decimals > 4) return fmt::format("{} ± {}", Significant(value), Significant(error, 2));
  return fmt::format("{:.{}f} ± {:.{}f}", value, decimals, error, decimals);
}
std::string MmText(const Stat& s) { return WithError(1e3 * s.mean, 1e3 * s.std_error); }
std::string PercentText(const Stat& s) { return WithError(100 * s.mean, 100 * s.std_error); }

std::string StatusHtml(const ResultStore& store) {
  int failed = 0, skipped = 0;
  for (const EvaluationRecord& e : store.evaluations()) {
    failed += e.status == EvaluationStatus::kFailed;
    skipped += e.status == EvaluationStatus::kSkipped;
  }
  return fmt::format(
      "<p class=\"status\" data-status=\"{0}\">Status: <b>{0}</b>; {1} evaluations, {2} failed, "
      "{3} skipped{4}.</p>\n",
      store.finished() ? "finished" : "running or interrupted", store.evaluations().size(), failed,
      skipped, failed > 0 ? " (their reasons: summary.md and evaluations.csv)" : "");
}

std::string GradationText(const StudySpec& spec, const EvaluationRecord& e) {
  const std::optional<DesignGradation> g = GradationOf(spec, e);
  if (!g) return DesignVariablesText(spec, e);
  if (g->sieve) return fmt::format("sieve gradation, {} sizes", g->sizes.size());
  return fmt::format("Dmax {} mm, Dmin {} mm, fines {} %", Significant(1e3 * g->dmax, 3),
                     Significant(1e3 * g->dmin, 3), Significant(100 * g->fines, 3));
}

// The extrapolated rut [mm] of `prefix` ("rut", "rut_unstabilized") at extrapolate_to, or "—"
// with footnote 1 when the fit does not hold there.
std::string ExtrapolatedText(const StudySpec& spec, const EvaluationRecord& e,
                             const std::string& prefix, bool& footnote) {
  const Stat x = Of(e, prefix + "_power_extrapolated");
  const Stat r2 = Of(e, prefix + "_power_r2");
  if (!std::isfinite(x.mean)) return "—";
  if (!ExtrapolationShown(x.mean, r2.mean, report_stats::Number(spec, e, "/layer_thickness"))) {
    footnote = true;
    return "—¹";
  }
  return MmText(x);
}

std::string CyclicOptimizeHtml(const ResultStore& store, const StudySpec& spec) {
  const std::vector<NamedDesign> designs = ReportedDesigns(store, spec);
  if (designs.empty()) return "<p>No design has succeeded yet.</p>\n";
  const EvaluationRecord& best = *designs.front().record;
  std::string out;
  Add(out, "<p class=\"answer\">Best gradation: <b>{}</b> ({}).</p>\n",
      Escape(GradationText(spec, best)), Escape(DesignVariablesText(spec, best)));
  // The cycles the best design's runs made (a store's older records lack their options).
  double cycles = Of(best, "cycles_run").mean;
  if (!std::isfinite(cycles)) cycles = report_stats::Number(spec, best, "/cycles");
  const double to = report_stats::Number(spec, best, "/extrapolate_to");
  std::vector<std::vector<std::string>> rows;
  bool footnote = false;
  for (const NamedDesign& d : designs) {
    const EvaluationRecord& e = *d.record;
    const ThesisCyclicResult* thesis = ThesisCaseOf(spec, e);
    const bool ok = e.status == EvaluationStatus::kOk;
    std::vector<std::string> row = {
        d.best ? "best design" : d.label, GradationText(spec, e), MmText(Of(e, "rut")),
        MmText(Of(e, "rut_unstabilized")), PercentText(Of(e, "geogrid_benefit")),
        fmt::format("{} / {}", MmText(Of(e, "giroud_han_rut")),
                    MmText(Of(e, "giroud_han_rut_unstabilized"))),
        thesis ? fmt::format("{} / {}", Significant(1e3 * thesis->rut_stabilized, 3),
                             Significant(1e3 * thesis->rut_unstabilized, 3))
               : "—",
        fmt::format("{} / {}", ExtrapolatedText(spec, e, "rut", footnote),
                    ExtrapolatedText(spec, e, "rut_unstabilized", footnote)),
        ok ? (BeyondShakedownB(e) ? "ok (shakedown range C)" : "ok") : e.message};
    rows.push_back(std::move(row));
  }
  const std::string at = std::isfinite(cycles) ? fmt::format(" at {} cycles", cycles) : "";
  out += html::Table({"design", "gradation", "rut with geogrid [mm]" + at,
                      "rut without geogrid [mm]", "benefit [%]",
                      "Giroud & Han with / without [mm]", "thesis with / without [mm] (500 cycles)",
                      std::isfinite(to) ? fmt::format("extrapolated to {} cycles, with / without [mm]", to)
                                        : "extrapolated with / without [mm]",
                      "status"},
                     rows);
  Add(out, "<p class=\"note\">Mean ± standard error over the replicates, at the {} fidelity. "
      "Giroud &amp; Han (2004): the continuum method for this layer and load (blind to the "
      "gradation). Thesis: Peralta (2016) §5.3.3. Extrapolated: a power-law fit a·N^b of the "
      "run's own rut curve, an extrapolation, not a run.{}</p>\n",
      IsConfirmationPhase(best.phase) ? "confirmation" : "screening",
      footnote ? fmt::format(" ¹ {}.", kExtrapolationFootnote) : "");
  return out;
}

std::string GenericOptimizeHtml(const ResultStore& store, const StudySpec& spec) {
  const std::vector<NamedDesign> designs = ReportedDesigns(store, spec);
  if (designs.empty()) return "<p>No design has succeeded yet.</p>\n";
  const std::string metric = spec.objective ? spec.objective->metric : "objective";
  std::vector<std::vector<std::string>> rows;
  for (const NamedDesign& d : designs) {
    rows.push_back({d.label, DesignVariablesText(spec, *d.record),
                    WithError(d.record->objective, d.record->std_error)});
  }
  return html::Table({"design", "variables", metric + " (mean ± s.e.)"}, rows);
}

std::string CalibrateHtml(const ResultStore& store, const StudySpec& spec) {
  const std::int64_t best = store.best_index();
  if (best < 0) return "<p>No evaluation has succeeded yet.</p>\n";
  const EvaluationRecord& e = store.evaluations().at(static_cast<std::size_t>(best));
  if (!spec.calibrate.targets.empty()) {
    // Several targets: no tolerance to meet; the residuals and intervals are in summary.md.
    return html::Table({"targets", "misfit (sum of squared residuals)", "parameters found"},
                       {{std::to_string(spec.calibrate.targets.size()), Significant(e.objective),
                         DesignVariablesText(spec, e)}}) +
           "<p class=\"note\">Each target's residual and the parameters' 95 % intervals: "
           "summary.md, \"Calibration to several targets\".</p>\n";
  }
  const double target = spec.calibrate.target;
  const double error = target != 0.0 ? (e.objective - target) / std::abs(target) : std::nan("");
  const bool met = std::abs(error) <= spec.calibrate.tolerance_rel;
  std::string out = html::Table(
      {"metric", "target", "achieved", "relative error", "tolerance", "parameters found"},
      {{spec.calibrate.metric, Significant(target), WithError(e.objective, e.std_error),
        fmt::format("{} %", Significant(100 * error, 3)),
        fmt::format("{} %", Significant(100 * spec.calibrate.tolerance_rel, 3)),
        DesignVariablesText(spec, e)}});
  Add(out, "<p class=\"answer\">The target is <b>{}</b> (evaluation {}).</p>\n",
      met ? "met" : "not met", e.index);
  return out;
}

std::string SweepHtml(const ResultStore& store, const StudySpec& spec) {
  const std::string metric = spec.objective ? spec.objective->metric : "value";
  std::vector<std::string> header;
  for (const VariableSpec& v : spec.design.variables) header.push_back(v.name);
  header.push_back(metric + " (mean ± s.e.)");
  header.push_back("status");
  std::vector<std::vector<std::string>> rows;
  constexpr std::size_t kMaxRows = 12;  // the first screen; the full sweep is in evaluations.csv
  for (const EvaluationRecord& e : store.evaluations()) {
    if (rows.size() == kMaxRows) break;
    std::vector<std::string> row;
    for (std::size_t i = 0; i < spec.design.variables.size(); ++i) {
      row.push_back(i < e.labels.size() && !e.labels[i].empty()
                        ? e.labels[i]
                        : (i < e.point.size() ? Significant(e.point[i]) : "—"));
    }
    const bool ok = e.status == EvaluationStatus::kOk;
    row.push_back(ok ? WithError(e.objective, e.std_error) : "—");
    row.push_back(ok ? "ok" : e.message);
    rows.push_back(std::move(row));
  }
  std::string out = html::Table(header, rows);
  if (store.evaluations().size() > kMaxRows) {
    Add(out, "<p class=\"note\">The first {} of {} points; every one in evaluations.csv.</p>\n",
        kMaxRows, store.evaluations().size());
  }
  return out;
}

}  // namespace

std::string HeadlineHtml(const ResultStore& store, const StudySpec* spec) {
  std::string out = "<section id=\"headline\">\n";
  out += StatusHtml(store);
  if (spec) {
    switch (spec->kind) {
      case StudyKind::kOptimize:
        out += spec->test.name == "cyclic_plate" ? CyclicOptimizeHtml(store, *spec)
                                                 : GenericOptimizeHtml(store, *spec);
        break;
      case StudyKind::kCalibrate: out += CalibrateHtml(store, *spec); break;
      case StudyKind::kSweep: out += SweepHtml(store, *spec); break;
      default: break;
    }
  }
  return out + "</section>\n";
}

}  // namespace interlock
