#include "reports/calibration_report.h"

#include <fmt/format.h>

#include <cmath>

namespace interlock {
namespace {

double Mean(const EvaluationRecord& r, const std::string& metric, double* std_error) {
  double sum = 0.0, sq = 0.0;
  int n = 0;
  for (const ReplicateResult& rep : r.replicates) {
    if (rep.status != EvaluationStatus::kOk || rep.metrics.count(metric) == 0) continue;
    sum += rep.metrics.at(metric);
    ++n;
  }
  if (n == 0) return NAN;
  const double mean = sum / n;
  for (const ReplicateResult& rep : r.replicates) {
    if (rep.status != EvaluationStatus::kOk || rep.metrics.count(metric) == 0) continue;
    sq += (rep.metrics.at(metric) - mean) * (rep.metrics.at(metric) - mean);
  }
  if (std_error) *std_error = n > 1 ? std::sqrt(sq / (n - 1) / n) : 0.0;
  return mean;
}

// The ok "jacobian" evaluation that differs from `best` in variable j alone, on side `sign`.
const EvaluationRecord* Neighbour(const std::vector<EvaluationRecord>& evaluations,
                                  const std::vector<double>& best, std::size_t j, int sign) {
  for (const EvaluationRecord& r : evaluations) {
    if (r.phase != "jacobian" || r.status != EvaluationStatus::kOk) continue;
    if (r.point.size() != best.size()) continue;
    bool other = true;
    for (std::size_t k = 0; k < best.size(); ++k) {
      if (k != j && r.point[k] != best[k]) other = false;
    }
    if (other && (r.point[j] - best[j]) * sign > 0) return &r;
  }
  return nullptr;
}

}  // namespace

CalibrationAnalysis AnalyzeCalibration(const StudySpec& spec,
                                       const std::vector<EvaluationRecord>& evaluations,
                                       std::int64_t best_index) {
  CalibrationAnalysis a;
  if (best_index < 0 || best_index >= static_cast<std::int64_t>(evaluations.size())) return a;
  const EvaluationRecord& best = evaluations[static_cast<std::size_t>(best_index)];
  if (best.status != EvaluationStatus::kOk) return a;
  a.have_best = true;
  a.point = best.point;
  a.misfit = best.objective;
  const std::vector<CalibrationTargetSpec>& targets = spec.calibrate.targets;
  for (const CalibrationTargetSpec& t : targets) {
    TargetFit f{t.name, t.value, t.uncertainty};
    f.simulated = Mean(best, t.name, &f.std_error);
    f.residual = (f.simulated - t.value) / t.uncertainty;
    f.residual_std_error = f.std_error / t.uncertainty;
    a.targets.push_back(f);
  }
  const std::size_t n = best.point.size();
  a.jacobian.assign(targets.size(), std::vector<double>(n, 0.0));
  a.central.assign(n, false);
  a.have_jacobian = n > 0;
  std::vector<double> scales(n, 1.0), weights;
  for (std::size_t j = 0; j < n; ++j) {
    const EvaluationRecord* lo = Neighbour(evaluations, best.point, j, -1);
    const EvaluationRecord* hi = Neighbour(evaluations, best.point, j, +1);
    a.central[j] = lo && hi;
    const EvaluationRecord* left = lo ? lo : &best;
    const EvaluationRecord* right = hi ? hi : &best;
    if (left == right) {
      a.have_jacobian = false;
      continue;
    }
    const double dx = right->point[j] - left->point[j];
    scales[j] = std::abs(dx);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      a.jacobian[i][j] = (Mean(*right, targets[i].name, nullptr) -
                          Mean(*left, targets[i].name, nullptr)) / dx;
    }
  }
  for (const CalibrationTargetSpec& t : targets) {
    weights.push_back(1.0 / (t.uncertainty * t.uncertainty));
  }
  if (a.have_jacobian) a.uncertainty = optimizers::AnalyzeLeastSquares(a.jacobian, weights, scales);
  return a;
}

std::string CalibrationReportMarkdown(const StudySpec& spec,
                                      const std::vector<EvaluationRecord>& evaluations,
                                      std::int64_t best_index) {
  const CalibrationAnalysis a = AnalyzeCalibration(spec, evaluations, best_index);
  std::string md = "\n## Calibration to several targets\n\n";
  if (!a.have_best) return md + "No successful evaluation yet.\n";
  md += fmt::format("Misfit (sum of squared residuals) {:.4g} over {} targets.\n\n"
                    "| target | measured | ± (1 sd) | simulated | ± (s.e.) | residual r | ± (s.e.) |\n"
                    "|---|---|---|---|---|---|---|\n",
                    a.misfit, a.targets.size());
  for (const TargetFit& f : a.targets) {
    md += fmt::format("| {} | {:.6g} | {:.3g} | {:.6g} | {:.3g} | {:.3f} | {:.3f} |\n", f.name,
                      f.value, f.uncertainty, f.simulated, f.std_error, f.residual,
                      f.residual_std_error);
  }
  if (!a.have_jacobian) {
    return md + "\nNo interval: the Jacobian evaluations about the best point did not all run.\n";
  }
  const auto& u = a.uncertainty;
  md += "\n| parameter | value | 95 % interval (±) | difference | determined |\n"
        "|---|---|---|---|---|\n";
  for (std::size_t j = 0; j < a.point.size(); ++j) {
    const std::string name = spec.design.variables[j].name;
    md += fmt::format("| {} | {:.6g} | {} | {} | {} |\n", name, a.point[j],
                      u.determined[j] ? fmt::format("{:.3g}", u.half_width[j]) : "—",
                      a.central[j] ? "central" : "one-sided",
                      u.determined[j] ? "yes" : "**no: the targets cannot determine it**");
  }
  md += fmt::format("\nJ^T W J (scaled by the steps) has rank {} of {}; eigenvalues:", u.rank,
                    a.point.size());
  for (double e : u.eigenvalues) md += fmt::format(" {:.3g}", e);
  md += ".\n\nCorrelation of the determined parameters:\n\n|   |";
  for (const VariableSpec& v : spec.design.variables) md += " " + v.name + " |";
  md += "\n|---|";
  for (std::size_t j = 0; j < a.point.size(); ++j) md += "---|";
  md += "\n";
  for (std::size_t j = 0; j < a.point.size(); ++j) {
    md += "| " + spec.design.variables[j].name + " |";
    for (std::size_t k = 0; k < a.point.size(); ++k) {
      const double c = u.correlation[j][k];
      md += std::isnan(c) ? " — |" : fmt::format(" {:.3f} |", c);
    }
    md += "\n";
  }
  return md;
}

}  // namespace interlock
