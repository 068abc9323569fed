// The targets of a multi-target calibration ("calibrate": {"targets": [...]}): several measured
// values, each a metric of a named virtual test at its own parameters, fitted together by
// weighted least squares (study/runner/multi_target_calibration.h; docs/calibration.md).
//
// What can be said from the document alone is checked here: every uncertainty is a positive
// standard deviation, names are unique, and no two targets are the same measurement (same test,
// parameters and metric: a duplicate would count one measurement twice, halving its variance).
// What needs the test (it exists, reports the metric, accepts the parameters) is checked by
// CheckBeforeRun (study_runner.h), where the tests can be made.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/config/config_error.h"
#include "study/config/study_spec.h"

namespace interlock {

// Reads /calibrate/targets (schema-valid) of a study whose own test is `study_test`.
std::vector<CalibrationTargetSpec> ParseCalibrationTargets(const nlohmann::json& targets,
                                                           const TestSpec& study_test,
                                                           std::vector<ConfigIssue>& issues);

// A target's parameters before the design variables: the study's test parameters when the
// target runs the study's test, with the target's own merged over them (RFC 7386).
nlohmann::json TargetBaseParameters(const CalibrationTargetSpec& target,
                                    const TestSpec& study_test);

}  // namespace interlock
