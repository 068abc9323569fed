// Multi-target calibration ("calibrate": {"targets": [...]}, docs/calibration.md): the design
// variables are shared, each target is a metric of a virtual test at its own parameters, and
// the search minimizes the weighted sum of squared residuals
//   S(x) = sum_i r_i^2,  r_i = (sim_i(x) - value_i) / uncertainty_i
// (the nonlinear least squares of Dakota's calibration with several responses). One evaluation
// runs each distinct (test, parameters) pair once per replicate, shared by every target that
// reads it, all as one batch for the task runner (--jobs, MPI ranks); replicate r has seed
// base_seed + r at every point (common random numbers, required). Its record keeps each
// target's simulated value as a metric named after the target, and S as the objective.
//
// After the search, the Jacobian of the simulated values at the best point is taken by central
// differences (one-sided at a bound) with steps of calibrate/jacobian_step × |x_j| (× the
// bounds' span where x_j = 0); those runs are stored with phase "jacobian", from which the
// report derives the parameters' intervals and correlation (reports/calibration_report.h).
#pragma once

#include <vector>

#include "study/config/config_error.h"
#include "study/config/study_spec.h"
#include "study/runner/progress.h"
#include "study/runner/study_runner.h"
#include "study/runner/task_runner.h"
#include "study/store/result_store.h"

namespace interlock {

// Every issue of the targets that needs the tests: an unknown test, a metric the test does not
// report, parameters (with the design variables written in) the test's Check() refuses.
std::vector<ConfigIssue> CheckCalibrationTargets(const StudySpec& spec);

// Runs the search and the Jacobian evaluations; fills outcome's best, termination, counts.
void RunMultiTargetCalibration(const StudySpec& spec, TaskRunner& runner, ResultStore& store,
                               Progress& progress, StudyOutcome& outcome);

}  // namespace interlock
