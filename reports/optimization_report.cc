#include "reports/optimization_report.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

#include "reports/cyclic_table.h"
#include "reports/record_stats.h"
#include "reports/surrogate_report.h"

namespace interlock {
namespace {

using report_stats::Mm;
using report_stats::Of;
using report_stats::Percent;
using report_stats::Stat;

template <typename... Args>
void Add(std::string& text, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(std::back_inserter(text), format, std::forward<Args>(args)...);
}

bool IsCyclic(const StudySpec& spec) { return spec.test.name == "cyclic_plate"; }

std::string PointText(const StudySpec& spec, const std::vector<double>& point) {
  std::string text;
  for (std::size_t i = 0; i < point.size() && i < spec.design.variables.size(); ++i) {
    text += fmt::format("{}{} = {:.4g}", i ? ", " : "", spec.design.variables[i].name, point[i]);
  }
  return text;
}

// The test parameters of a fidelity: the study's, with the confirmation's merged in.
nlohmann::json FidelityParameters(const StudySpec& spec, bool confirmation) {
  nlohmann::json p = spec.test.parameters;
  if (confirmation) p.merge_patch(spec.confirm.parameters);
  return p;
}

// The cycles of a fidelity as its runs used them: the first of its evaluations that recorded
// its options; else what the study gave (a store written before they were kept); "-" when
// neither says.
std::string FidelityCycles(const ResultStore& store, const StudySpec& spec, bool confirmation) {
  for (const EvaluationRecord& e : store.evaluations()) {
    if (IsConfirmationPhase(e.phase) != confirmation || e.resolved_parameters.empty()) continue;
    const double cycles = report_stats::Number(spec, e, "/cycles");
    if (std::isfinite(cycles)) return fmt::format("{}", cycles);
  }
  const nlohmann::json p = FidelityParameters(spec, confirmation);
  return p.contains("cycles") && p.at("cycles").is_number() ? p.at("cycles").dump() : "-";
}

std::string FidelityText(const ResultStore& store, const StudySpec& spec, bool confirmation) {
  const int replicates = confirmation && spec.confirm.replicates > 0 ? spec.confirm.replicates
                                                                     : spec.replicates.count;
  std::string text = confirmation ? "confirmation" : "screening";
  if (IsCyclic(spec)) text += fmt::format(" ({} cycles", FidelityCycles(store, spec, confirmation));
  else text += " (";
  text += fmt::format("{}{} replicate(s))", IsCyclic(spec) ? ", " : "", replicates);
  return text;
}

const std::string& ObjectiveMetric(const StudySpec& spec, bool confirmation) {
  static const std::string none;
  if (confirmation && !spec.confirm.metric.empty()) return spec.confirm.metric;
  return spec.objective ? spec.objective->metric : none;
}

// The objective as a person reads it: a length in mm, a pressure in kPa (record_stats.h); the
// CSV keeps SI.
report_stats::ShownUnit ObjectiveUnit(const StudySpec& spec, bool confirmation) {
  return report_stats::ShownUnitOf(report_stats::MetricUnit(spec, ObjectiveMetric(spec, confirmation)));
}
std::string ObjectiveHeader(const StudySpec& spec, bool confirmation) {
  return ObjectiveUnit(spec, confirmation).Label(ObjectiveMetric(spec, confirmation));
}

// Gradation in millimetres from the design point (cyclic studies): "Dmax 30.0 / Dmin 14.3 mm,
// 40 % fines".
std::string GradationText(const StudySpec& spec, const EvaluationRecord& e) {
  if (!IsCyclic(spec)) return "";
  const Stat dmax = Of(e, "coarse_diameter"), dmin = Of(e, "fine_diameter");
  const double fines = report_stats::Number(spec, e, "/fines_mass_fraction");
  if (!std::isfinite(dmax.mean)) return "";
  return fmt::format("Dmax {:.1f} mm, Dmin {:.1f} mm, {} % fines by mass", 1e3 * dmax.mean,
                     1e3 * dmin.mean,
                     std::isfinite(fines) ? fmt::format("{:.0f}", 100 * fines) : "-");
}

const ThesisCyclicResult* ThesisOf(const StudySpec& spec, const EvaluationRecord& e) {
  if (!IsCyclic(spec)) return nullptr;
  return ThesisCaseOf(spec, e);
}

std::string ReferenceName(const StudySpec& spec, const EvaluationRecord& e) {
  for (const ReferenceDesignSpec& r : spec.confirm.references) {
    if (r.point == e.point) return r.name;
  }
  return "";
}

// A cyclic design whose run was still in incremental collapse (shakedown range C) at its last
// cycle: its rut is no settled figure, whatever its rank (cyclic_table.h).
std::string ShakedownFlag(const EvaluationRecord& e) {
  return BeyondShakedownB(e) ? "range C" : "";
}

double Minimized(const StudySpec& spec, const EvaluationRecord& e) {
  const bool maximize = spec.objective && spec.objective->sense == ObjectiveSense::kMaximize;
  return maximize ? -e.objective : e.objective;
}

}  // namespace

SensitivityFit LocalSensitivity(const StudySpec& spec, const std::vector<EvaluationRecord>& records,
                                const std::vector<double>& at) {
  SensitivityFit fit;
  const std::size_t d = spec.design.variables.size();
  std::vector<const EvaluationRecord*> usable;
  for (const EvaluationRecord& r : records) {
    if (r.status == EvaluationStatus::kOk && !IsConfirmationPhase(r.phase) &&
        std::isfinite(r.objective) && r.point.size() == d) {
      usable.push_back(&r);
    }
  }
  auto range = [&](std::size_t i) {
    const VariableSpec& v = spec.design.variables[i];
    return v.upper > v.lower ? v.upper - v.lower : 1.0;
  };
  auto distance = [&](const EvaluationRecord* r) {
    double s = 0.0;
    for (std::size_t i = 0; i < d; ++i) s += std::pow((r->point[i] - at[i]) / range(i), 2);
    return s;
  };
  std::stable_sort(usable.begin(), usable.end(), [&](auto* a, auto* b) { return distance(a) < distance(b); });
  // Distinct points only: a revisited point adds no information on the slope.
  std::vector<const EvaluationRecord*> chosen;
  for (const EvaluationRecord* r : usable) {
    bool repeat = false;
    for (const EvaluationRecord* c : chosen) repeat = repeat || c->point == r->point;
    if (!repeat) chosen.push_back(r);
  }
  const std::size_t wanted = 2 * d + 2;
  if (chosen.size() < d + 2) {
    fit.note = fmt::format("{} distinct successful screened designs; a local linear fit in {} "
                           "variables needs at least {}",
                           chosen.size(), d, d + 2);
    return fit;
  }
  if (chosen.size() > wanted) chosen.resize(wanted);
  const auto n = static_cast<Eigen::Index>(chosen.size());
  Eigen::MatrixXd A(n, static_cast<Eigen::Index>(d + 1));
  Eigen::VectorXd y(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    A(k, 0) = 1.0;
    for (std::size_t i = 0; i < d; ++i) {
      A(k, static_cast<Eigen::Index>(i + 1)) = (chosen[k]->point[i] - at[i]) / range(i);
    }
    y(k) = chosen[k]->objective;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < static_cast<Eigen::Index>(d + 1)) {
    fit.note = "the nearest designs do not span every variable (a degenerate fit)";
    return fit;
  }
  const Eigen::VectorXd b = qr.solve(y);
  const Eigen::VectorXd residual = y - A * b;
  const double dof = static_cast<double>(n) - static_cast<double>(d + 1);
  const double sigma2 = dof > 0 ? residual.squaredNorm() / dof : std::nan("");
  const Eigen::MatrixXd covariance = (A.transpose() * A).inverse() * sigma2;
  fit.ok = true;
  fit.designs_used = static_cast<int>(n);
  for (std::size_t i = 0; i < d; ++i) {
    const auto j = static_cast<Eigen::Index>(i + 1);
    Sensitivity s;
    s.variable = spec.design.variables[i].name;
    s.slope = b(j) / range(i);
    s.slope_error = std::sqrt(covariance(j, j)) / range(i);
    s.range_effect = 0.1 * b(j);
    fit.variables.push_back(s);
  }
  return fit;
}

std::string BestDesignLine(const ResultStore& store, const StudySpec& spec) {
  const std::int64_t best = store.best_index();
  if (best < 0) return "";
  const EvaluationRecord& e = store.evaluations().at(static_cast<std::size_t>(best));
  const bool confirmed = IsConfirmationPhase(e.phase);
  const report_stats::ShownUnit unit = ObjectiveUnit(spec, confirmed);
  std::string line = fmt::format("{} -> {} = {:.4g} ± {:.2g}{} ({})", PointText(spec, e.point),
                                 ObjectiveMetric(spec, confirmed), unit.factor * e.objective,
                                 unit.factor * e.std_error, unit.unit.empty() ? "" : " " + unit.unit,
                                 FidelityText(store, spec, confirmed));
  if (const std::string g = GradationText(spec, e); !g.empty()) line += "; " + g;
  return line;
}

namespace {

void AddHeader(std::string& md, const ResultStore& store, const StudySpec& spec) {
  Add(md, "# Optimization: {}\n\n", spec.name);
  if (!store.finished()) Add(md, "**The study is still running or was interrupted: what follows is what is finished.**\n\n");
  Add(md, "Objective: {} {} (screening){}.\n\n",
      spec.objective && spec.objective->sense == ObjectiveSense::kMaximize ? "maximize" : "minimize",
      ObjectiveMetric(spec, false),
      spec.confirm.best > 0 ? fmt::format("; {} at the confirmation", ObjectiveMetric(spec, true)) : "");
  Add(md, "## Fidelities\n\n| fidelity | where its figures appear |\n|---|---|\n");
  Add(md, "| {} | the ranking and the sensitivity below (phases design, search) |\n", FidelityText(store, spec, false));
  if (spec.confirm.best > 0 || !spec.confirm.references.empty()) {
    Add(md, "| {} | the best design and the confirmed and reference designs (phases confirm, reference) |\n",
        FidelityText(store, spec, true));
  }
}

void AddBest(std::string& md, const ResultStore& store, const StudySpec& spec,
             const EvaluationRecord* best) {
  const bool cyclic = IsCyclic(spec);
  Add(md, "\n## Best design\n\n");
  if (!best) {
    Add(md, "No design has succeeded yet.\n");
  } else {
    const bool confirmed = IsConfirmationPhase(best->phase);
    Add(md, "Evaluation {} ({}): {}\n\n", best->index, FidelityText(store, spec, confirmed), PointText(spec, best->point));
    const report_stats::ShownUnit unit = ObjectiveUnit(spec, confirmed);
    Add(md, "- {} = {:.4g} ± {:.2g}{} (standard error over {} replicate(s))\n",
        ObjectiveMetric(spec, confirmed), unit.factor * best->objective,
        unit.factor * best->std_error, unit.unit.empty() ? "" : " " + unit.unit,
        best->replicates.size());
    if (cyclic) {
      Add(md, "- gradation: {}\n", GradationText(spec, *best));
      Add(md, "- rut with the geogrid: {} mm; without (same gradation, same lower lifts): {} mm; "
          "benefit {} %\n",
          Mm(Of(*best, "rut")), Mm(Of(*best, "rut_unstabilized")), Percent(Of(*best, "geogrid_benefit")));
      Add(md, "- Giroud & Han (2004) for this layer and load: {} mm with the geogrid, {} mm without "
          "(at the same number of cycles; continuum method, blind to the gradation)\n",
          Mm(Of(*best, "giroud_han_rut")), Mm(Of(*best, "giroud_han_rut_unstabilized")));
      if (BeyondShakedownB(*best)) {
        Add(md, "- **flag: shakedown range C** (incremental collapse: the rut's rate had not "
            "decayed by the last cycle; study/lab/metrics/shakedown.h): its rut is not a settled "
            "one\n");
      }
    }
  }
}

void AddConfirmed(std::string& md, const ResultStore& store, const StudySpec& spec,
                  const EvaluationRecord* best) {
  const std::vector<EvaluationRecord>& all = store.evaluations();
  const bool cyclic = IsCyclic(spec);
  std::vector<const EvaluationRecord*> confirmed;
  for (const EvaluationRecord& r : all) {
    if (IsConfirmationPhase(r.phase)) confirmed.push_back(&r);
  }
  if (!confirmed.empty()) {
    Add(md, "\n## Confirmed and reference designs ({})\n\n", FidelityText(store, spec, true));
    const report_stats::ShownUnit unit = ObjectiveUnit(spec, true);
    Add(md, "| evaluation | design | point | {} | status |{}\n|---|---|---|---|---|{}\n",
        ObjectiveHeader(spec, true),
        cyclic ? " rut [mm] | rut without geogrid [mm] | thesis with / without [mm] | Giroud-Han with / without [mm] | flag |" : "",
        cyclic ? "---|---|---|---|---|" : "");
    for (const EvaluationRecord* r : confirmed) {
      std::string name = ReferenceName(spec, *r);
      if (r->phase == "confirm") name = name.empty() ? "candidate" : "candidate, " + name;
      Add(md, "| {} | {} | {} | {:.4g} ± {:.2g} | {} |", r->index, name.empty() ? r->phase : name,
          PointText(spec, r->point), unit.factor * r->objective, unit.factor * r->std_error,
          r->status == EvaluationStatus::kOk ? "ok" : r->message);
      if (cyclic) {
        const ThesisCyclicResult* t = ThesisOf(spec, *r);
        Add(md, " {} | {} | {} | {} / {} |", Mm(Of(*r, "rut")), Mm(Of(*r, "rut_unstabilized")),
            t ? fmt::format("{} {:.1f} / {:.1f}", t->name, 1e3 * t->rut_stabilized, 1e3 * t->rut_unstabilized) : "-",
            Mm(Of(*r, "giroud_han_rut")), Mm(Of(*r, "giroud_han_rut_unstabilized")));
        Add(md, " {} |", ShakedownFlag(*r));
      }
      Add(md, "\n");
    }
    if (cyclic) {
      Add(md, "\nThe thesis's figures are Peralta (2016) §5.3.3 after 500 cycles (PFC3D, 300 mm "
          "plate, 566 kPa); compare them with the DEM's at the same cycle count only.\n");
    }
    // A reference that beats the best candidate at the confirmation fidelity: the screening's
    // ranking did not hold there, which the "best design" above does not say by itself.
    if (best && IsConfirmationPhase(best->phase)) {
      for (const EvaluationRecord* r : confirmed) {
        if (r->phase != "reference" || r->status != EvaluationStatus::kOk) continue;
        if (!(Minimized(spec, *r) < Minimized(spec, *best))) continue;
        const double se = std::hypot(r->std_error, best->std_error);
        const std::string name = ReferenceName(spec, *r);
        Add(md, "\n**Reference {} (evaluation {}) did better than the best candidate at the "
            "confirmation fidelity**: {:.5g} ± {:.2g} against {:.5g} ± {:.2g} ({}). The "
            "screening's ranking did not hold for it: screen with more cycles or replicates, or "
            "confirm more designs.\n",
            name.empty() ? "design" : name, r->index, unit.factor * r->objective,
            unit.factor * r->std_error, unit.factor * best->objective, unit.factor * best->std_error,
            se > 0.0 ? fmt::format("a difference of {:.1f} standard errors{}",
                                   std::abs(r->objective - best->objective) / se,
                                   std::abs(r->objective - best->objective) < 2.0 * se
                                       ? ", within the replicates' scatter"
                                       : "")
                     : "no replicate scatter");
      }
    }
  }
}

void AddScreened(std::string& md, const ResultStore& store, const StudySpec& spec) {
  const std::vector<EvaluationRecord>& all = store.evaluations();
  const bool cyclic = IsCyclic(spec);
  std::vector<const EvaluationRecord*> screened;
  for (const EvaluationRecord& r : all) {
    if (!IsConfirmationPhase(r.phase)) screened.push_back(&r);
  }
  std::stable_sort(screened.begin(), screened.end(), [&](auto* a, auto* b) {
    const bool ao = a->status == EvaluationStatus::kOk, bo = b->status == EvaluationStatus::kOk;
    if (ao != bo) return ao;
    return ao && Minimized(spec, *a) < Minimized(spec, *b);
  });
  Add(md, "\n## Screened designs, best first ({})\n\n", FidelityText(store, spec, false));
  const report_stats::ShownUnit unit = ObjectiveUnit(spec, false);
  Add(md, "| rank | evaluation | phase | point | {} | status |{}\n|---|---|---|---|---|---|{}\n",
      ObjectiveHeader(spec, false), cyclic ? " rut [mm] | rut without [mm] | particles | flag |" : "",
      cyclic ? "---|---|---|---|" : "");
  int rank = 0;
  for (const EvaluationRecord* r : screened) {
    const bool ok = r->status == EvaluationStatus::kOk;
    Add(md, "| {} | {} | {} | {} | {} | {} |", ok ? std::to_string(++rank) : "-", r->index, r->phase,
        PointText(spec, r->point),
        ok ? fmt::format("{:.4g} ± {:.2g}", unit.factor * r->objective, unit.factor * r->std_error) : "-",
        ok ? "ok" : (r->status == EvaluationStatus::kSkipped ? "skipped: " : "failed: ") + r->message);
    if (cyclic) {
      const Stat coarse = Of(*r, "coarse_count"), fine = Of(*r, "fine_count");
      Add(md, " {} | {} | {} |", Mm(Of(*r, "rut")), Mm(Of(*r, "rut_unstabilized")),
          std::isfinite(coarse.mean) ? fmt::format("{:.0f}", coarse.mean + fine.mean) : "-");
      Add(md, " {} |", ShakedownFlag(*r));
    }
    Add(md, "\n");
  }
}

void AddSensitivity(std::string& md, const ResultStore& store, const StudySpec& spec,
                    const EvaluationRecord* best) {
  const std::vector<EvaluationRecord>& all = store.evaluations();
  Add(md, "\n## Sensitivity around the optimum ({})\n\n", FidelityText(store, spec, false));
  if (best) {
    const SensitivityFit fit = LocalSensitivity(spec, all, best->point);
    if (!fit.ok) {
      Add(md, "No fit: {}.\n", fit.note);
    } else {
      const report_stats::ShownUnit unit = ObjectiveUnit(spec, false);
      const std::string in = unit.unit.empty() ? "" : " [" + unit.unit + "]";
      Add(md, "A linear least-squares fit of {0} over the {1} screened designs nearest the best one "
          "(no extra runs; distances in each variable's range). A slope within about twice its "
          "standard error of zero is not resolved by these designs.\n\n"
          "| variable | d objective / d variable{2} | standard error{2} | effect of 10 % of the "
          "range{2} |\n|---|---|---|---|\n",
          ObjectiveMetric(spec, false), fit.designs_used, in);
      for (const Sensitivity& s : fit.variables) {
        Add(md, "| {} | {:.4g} | {:.2g} | {:.4g} |\n", s.variable, unit.factor * s.slope,
            unit.factor * s.slope_error, unit.factor * s.range_effect);
      }
    }
  }
}

// The Giroud & Han (2004) baseline, with the layer and the method's inputs the best design ran
// with (its resolved options).
void AddContinuumBaseline(std::string& md, const StudySpec& spec, const EvaluationRecord* best) {
  if (!best) return;
  const auto figure = [&](const std::string& pointer) {
    const double x = report_stats::Number(spec, *best, pointer);
    return std::isfinite(x) ? fmt::format("{}", x) : std::string("-");
  };
  const nlohmann::json given = spec.test.parameters.value("giroud_han", nlohmann::json::object());
  Add(md, "\n## Continuum baseline\n\nGiroud & Han (2004), the thickness equation inverted for the "
      "rut of this layer ({} m) under the plate's stop force on its radius, subgrade CBR {}, "
      "base CBR {}, aperture stability modulus J = {} m·N/° ({}), N_c = 5.71 with the geogrid "
      "and 3.14 without. The method sees the layer, the load and the geogrid's J, not the "
      "gradation: where the DEM's ruts differ between gradations, the method cannot follow.\n",
      figure("/layer_thickness"), figure("/giroud_han/subgrade_cbr"),
      figure("/giroud_han/base_cbr"), figure("/giroud_han/aperture_stability_modulus"),
      given.contains("aperture_stability_modulus")
          ? "as configured"
          : "BX1100's, G&H's calibration; none is published for TriAx");
}

void WriteOptimizationCsv(const ResultStore& store, const StudySpec& spec,
                          const std::string& csv_path, ReportFiles& files) {
  const std::vector<EvaluationRecord>& all = store.evaluations();
  const bool cyclic = IsCyclic(spec);
  std::ofstream csv(csv_path);
  csv << "index,phase,fidelity,status";
  for (const VariableSpec& v : spec.design.variables) csv << "," << v.name;
  csv << ",objective,std_error,replicates";
  if (cyclic) csv << ",rut_m,rut_unstabilized_m,geogrid_benefit,giroud_han_rut_m,giroud_han_rut_unstabilized_m";
  csv << "\n";
  for (const EvaluationRecord& r : all) {
    const bool c = IsConfirmationPhase(r.phase);
    csv << r.index << "," << r.phase << "," << (c ? "confirmation" : "screening") << ","
        << (r.status == EvaluationStatus::kOk ? "ok" : r.status == EvaluationStatus::kSkipped ? "skipped" : "failed");
    for (double x : r.point) csv << "," << fmt::format("{:.10g}", x);
    csv << "," << fmt::format("{:.10g},{:.10g},{}", r.objective, r.std_error, r.replicates.size());
    if (cyclic) {
      for (const char* m : {"rut", "rut_unstabilized", "geogrid_benefit", "giroud_han_rut",
                            "giroud_han_rut_unstabilized"}) {
        const Stat s = Of(r, m);
        csv << "," << (std::isfinite(s.mean) ? fmt::format("{:.10g}", s.mean) : "");
      }
    }
    csv << "\n";
  }
  if (!csv) throw StoreError("cannot write " + csv_path);
  files.files.push_back(csv_path);
}

}  // namespace

void WriteOptimizationReport(const ResultStore& store, const StudySpec& spec,
                             const std::string& directory, ReportFiles& files) {
  if (spec.kind != StudyKind::kOptimize) return;
  const std::vector<EvaluationRecord>& all = store.evaluations();
  const std::string md_path = directory + "/optimization.md";
  std::string md;
  AddHeader(md, store, spec);
  const std::int64_t best_index = store.best_index();
  const EvaluationRecord* best =
      best_index >= 0 ? &all.at(static_cast<std::size_t>(best_index)) : nullptr;
  AddBest(md, store, spec, best);
  AddConfirmed(md, store, spec, best);
  AddScreened(md, store, spec);
  AddSensitivity(md, store, spec, best);
  if (IsCyclic(spec)) AddContinuumBaseline(md, spec, best);
  std::ofstream md_file(md_path);
  md_file << md;
  if (!md_file) throw StoreError("cannot write " + md_path);
  files.files.push_back(md_path);
  WriteOptimizationCsv(store, spec, directory + "/optimization.csv", files);
  WriteSurrogateReport(store, spec, directory, files);  // gp_ei studies only
}

}  // namespace interlock
