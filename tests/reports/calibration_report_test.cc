#include "reports/calibration_report.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interlock {
namespace {

// Records as a multi-target calibration stores them: one metric per target name.
EvaluationRecord Record(std::int64_t index, const std::string& phase, std::vector<double> x,
                        double a, double b) {
  EvaluationRecord r;
  r.index = index;
  r.phase = phase;
  r.point = std::move(x);
  ReplicateResult rep;
  rep.metrics = {{"a", a}, {"b", b}};
  r.replicates = {rep};
  r.objective = 0.0;
  return r;
}

StudySpec TwoTargetSpec() {
  StudySpec spec;
  spec.kind = StudyKind::kCalibrate;
  spec.design.variables = {VariableSpec{.name = "p", .lower = 0, .upper = 10},
                           VariableSpec{.name = "q", .lower = 0, .upper = 10}};
  spec.calibrate.targets = {CalibrationTargetSpec{.name = "a", .metric = "m", .value = 3,
                                                  .uncertainty = 0.1},
                            CalibrationTargetSpec{.name = "b", .metric = "m", .value = 1,
                                                  .uncertainty = 0.2}};
  return spec;
}

// a = p + q, b = p - q about (2, 1), p's step one-sided (its lower neighbour is missing).
TEST(CalibrationReport, JacobianFromTheStoredNeighboursGivesTheLinearCovariance) {
  const std::vector<EvaluationRecord> records = {
      Record(0, "search", {2, 1}, 3, 1), Record(1, "jacobian", {2.02, 1}, 3.02, 1.02),
      Record(2, "jacobian", {2, 0.99}, 2.99, 1.01), Record(3, "jacobian", {2, 1.01}, 3.01, 0.99)};
  const CalibrationAnalysis a = AnalyzeCalibration(TwoTargetSpec(), records, 0);
  ASSERT_TRUE(a.have_jacobian);
  EXPECT_FALSE(a.central[0]);
  EXPECT_TRUE(a.central[1]);
  EXPECT_NEAR(a.jacobian[0][0], 1.0, 1e-9);
  EXPECT_NEAR(a.jacobian[1][1], -1.0, 1e-9);
  EXPECT_NEAR(a.uncertainty.covariance[0][1], -0.0075, 1e-9);
  const std::string md = CalibrationReportMarkdown(TwoTargetSpec(), records, 0);
  EXPECT_NE(md.find("| p | 2 | 0.219 | one-sided | yes |"), std::string::npos) << md;
  EXPECT_NE(md.find("| p | 1.000 | -0.600 |"), std::string::npos) << md;
}

TEST(CalibrationReport, NamesParametersTheTargetsCannotDetermine) {
  // a = b = p + q: only the sum is seen.
  const std::vector<EvaluationRecord> records = {
      Record(0, "search", {2, 1}, 3, 3), Record(1, "jacobian", {2.02, 1}, 3.02, 3.02),
      Record(2, "jacobian", {2, 1.01}, 3.01, 3.01)};
  const std::string md = CalibrationReportMarkdown(TwoTargetSpec(), records, 0);
  EXPECT_NE(md.find("| q | 1 | — | one-sided | **no: the targets cannot determine it** |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("rank 1 of 2"), std::string::npos) << md;
}

}  // namespace
}  // namespace interlock
