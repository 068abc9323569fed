// The result of a multi-target calibration (study/runner/multi_target_calibration.h), derived
// from its store: each target's simulated value against its measurement (residual ± its
// standard error over the replicates), and how well the parameters are determined — the
// Jacobian of the simulated values at the best point by the differences of the "jacobian"
// evaluations (central where both neighbours ran, one-sided at a bound), fed to
// optimizers::AnalyzeLeastSquares: each parameter ± an approximate 95 % interval, the
// correlation matrix, and the parameters the targets cannot determine, named as such.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "optimizers/least_squares_uncertainty.h"
#include "study/config/study_spec.h"
#include "study/store/evaluation_record.h"

namespace interlock {

struct TargetFit {
  std::string name;
  double value = 0.0;        // measured
  double uncertainty = 0.0;  // its standard deviation
  double simulated = 0.0;    // mean over the best evaluation's replicates
  double std_error = 0.0;    // of that mean (0 with one replicate)
  double residual = 0.0;     // (simulated - value) / uncertainty
  double residual_std_error = 0.0;  // std_error / uncertainty
};

struct CalibrationAnalysis {
  bool have_best = false;
  std::vector<double> point;  // best
  double misfit = 0.0;        // sum of squared residuals
  std::vector<TargetFit> targets;
  bool have_jacobian = false;                    // every variable had a neighbour that ran
  std::vector<std::vector<double>> jacobian;     // d simulated_i / d x_j
  std::vector<bool> central;                     // per variable: central (else one-sided)
  optimizers::LeastSquaresUncertainty uncertainty;
};

CalibrationAnalysis AnalyzeCalibration(const StudySpec& spec,
                                       const std::vector<EvaluationRecord>& evaluations,
                                       std::int64_t best_index);

// "## Calibration" section of summary.md.
std::string CalibrationReportMarkdown(const StudySpec& spec,
                                      const std::vector<EvaluationRecord>& evaluations,
                                      std::int64_t best_index);

}  // namespace interlock
