// The optimization study's report (DIR/report/optimization.md and optimization.csv), from the
// result store alone:
//  - the best design — the best confirmed one when the study has a confirmation stage — with
//    its objective's standard error over the replicates, and, for a cyclic plate study, the
//    gradation in millimetres, the rut with and without the geogrid, and the Giroud & Han
//    (2004) design method's rut for the same layer beside the DEM's;
//  - the fidelities: which parameters and replicate counts produced which figures (screening
//    vs confirmation);
//  - the confirmed designs and the reference designs (the thesis's BM50 and BM70 with their
//    published ruts);
//  - every screened design ranked (skipped ones with the constraint they broke); a cyclic design
//    whose run was still in shakedown range C (incremental collapse) at its last cycle is
//    flagged there, among the confirmed ones and at the best design;
//  - the sensitivity of the objective to each variable around the optimum: a local linear
//    least-squares fit over the screened designs nearest the best one (no extra runs), with the
//    slopes' standard errors.
#pragma once

#include <string>

#include "reports/tables.h"
#include "study/config/study_spec.h"

namespace interlock {

// Local sensitivity of the objective around a point, from evaluated designs.
struct Sensitivity {
  std::string variable;
  double slope = 0.0;        // d objective / d variable, in their units
  double slope_error = 0.0;  // standard error of the slope (NaN when the fit has no residual dof)
  double range_effect = 0.0; // slope × 10 % of the variable's range
};
struct SensitivityFit {
  bool ok = false;
  int designs_used = 0;
  std::string note;  // why there is no fit
  std::vector<Sensitivity> variables;
};

// Fits objective ≈ b0 + Σ b_i (x_i − x*_i) over the `designs_used` evaluated points nearest x*
// (distances in each variable's range): at least d + 2 of them, 2d + 2 when there are enough.
SensitivityFit LocalSensitivity(const StudySpec& spec, const std::vector<EvaluationRecord>& records,
                                const std::vector<double>& at);

// Writes the files when the study is an optimize study; lists them in `files`.
void WriteOptimizationReport(const ResultStore& store, const StudySpec& spec,
                             const std::string& directory, ReportFiles& files);

// One line for a terminal: the best design's variables, objective ± standard error, its
// fidelity and, for a cyclic study, the gradation in millimetres. "" when there is none.
std::string BestDesignLine(const ResultStore& store, const StudySpec& spec);

}  // namespace interlock
