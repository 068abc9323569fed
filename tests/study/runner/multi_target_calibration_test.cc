#include "study/runner/multi_target_calibration.h"

#include <gtest/gtest.h>

#include <string>

#include "reports/calibration_report.h"
#include "study/config/study_parser.h"
#include "study/runner/study_runner.h"
#include "tests/support/runner_test_util.h"

namespace interlock {
namespace {

using test::Parse;
using test::RunText;
using test::TempDir;

// Two linear targets of the analytic test: x0 + x1 = 3 (sd 0.1) and x0 - x1 = 1 (sd 0.2). By
// hand: x = (2, 1), J^T W J = [[125, 75], [75, 125]], covariance [[125, -75], [-75, 125]] / 1e4.
std::string TwoTargets(const std::string& second_weights, double second_value) {
  return R"({"name": "two-linear", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "linear"}},
    "design": {"variables": [{"name": "x0", "lower": -10, "upper": 10, "initial": 0.5},
                             {"name": "x1", "lower": -10, "upper": 10, "initial": 0.5}]},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 200, "xtol_rel": 1e-12, "ftol_rel": 1e-15},
    "calibrate": {"targets": [
      {"name": "sum", "parameters": {"weights": [1, 1]}, "metric": "value", "value": 3,
       "uncertainty": 0.1},
      {"name": "other", "parameters": {"weights": )" + second_weights + R"(}, "metric": "value",
       "value": )" + std::to_string(second_value) + R"(, "uncertainty": 0.2}]}})";
}

CalibrationAnalysis RunAndAnalyze(const std::string& text, const std::string& dir) {
  const StudyOutcome out = RunText(text, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  return AnalyzeCalibration(Parse(text), store->evaluations(), store->best_index());
}

TEST(MultiTargetCalibration, TwoLinearTargetsGiveTheHandSolutionAndCovariance) {
  const CalibrationAnalysis a = RunAndAnalyze(TwoTargets("[1, -1]", 1.0), TempDir("mt-two"));
  ASSERT_TRUE(a.have_best && a.have_jacobian);
  EXPECT_NEAR(a.point[0], 2.0, 1e-6);
  EXPECT_NEAR(a.point[1], 1.0, 1e-6);
  EXPECT_LT(a.misfit, 1e-10);
  EXPECT_TRUE(a.central[0] && a.central[1]);
  const auto& u = a.uncertainty;
  ASSERT_TRUE(u.determined[0] && u.determined[1]);
  EXPECT_NEAR(u.covariance[0][0], 0.0125, 1e-8);
  EXPECT_NEAR(u.covariance[0][1], -0.0075, 1e-8);
  EXPECT_NEAR(u.correlation[0][1], -0.6, 1e-6);
  EXPECT_NEAR(u.half_width[1], 1.959963984540054 * std::sqrt(0.0125), 1e-6);
}

TEST(MultiTargetCalibration, TargetsOfTheSumAloneNameBothVariablesUndetermined) {
  const CalibrationAnalysis a = RunAndAnalyze(TwoTargets("[2, 2]", 6.0), TempDir("mt-sum"));
  ASSERT_TRUE(a.have_best && a.have_jacobian);
  EXPECT_NEAR(a.point[0] + a.point[1], 3.0, 1e-6);
  EXPECT_EQ(a.uncertainty.rank, 1);
  EXPECT_FALSE(a.uncertainty.determined[0]);
  EXPECT_FALSE(a.uncertainty.determined[1]);
}

TEST(MultiTargetCalibration, ResumeRecomputesNothingAndFindsTheSameBest) {
  const std::string dir = TempDir("mt-resume");
  const std::string text = TwoTargets("[1, -1]", 1.0);
  const StudyOutcome first = RunText(text, dir);
  const StudyOutcome again = RunText(text, dir, OpenMode::kResume);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.reused, first.evaluations);
  EXPECT_EQ(again.best_point, first.best_point);
  EXPECT_EQ(again.best_value, first.best_value);
}

// Two targets at the same test and parameters share one run per evaluation: the store's first
// evaluation ran each distinct run once (here: two targets, one run).
TEST(MultiTargetCalibration, TwoMetricsOfOneRunShareIt) {
  const std::string text = R"({"name": "shared", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "delay_s": 0.2}},
    "design": {"variables": [{"name": "x0", "lower": 0.1, "upper": 3, "initial": 1}]},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 1},
    "calibrate": {"targets": [{"metric": "value", "value": 4, "uncertainty": 0.1},
                              {"metric": "x_norm", "value": 2, "uncertainty": 0.1}]}})";
  const StudyOutcome out = RunText(text, TempDir("mt-shared"));
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  const EvaluationRecord& first = store->evaluations().front();
  EXPECT_LT(first.wall_seconds, 0.35);  // one 0.2 s run, not two
  EXPECT_DOUBLE_EQ(first.replicates[0].metrics.at("analytic/value"), 1.0);
  EXPECT_DOUBLE_EQ(first.replicates[0].metrics.at("analytic/x_norm"), 1.0);
}

std::vector<ConfigIssue> IssuesOf(const std::string& targets, const std::string& more = "") {
  const std::string text = R"({"name": "bad", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "linear"}},
    "design": {"variables": [{"name": "x0", "lower": -1, "upper": 1}]},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 5},
    "calibrate": {"targets": )" + targets + "}" + more + "}";
  try {
    CheckBeforeRun(Parse(text));
  } catch (const ConfigError& e) {
    return e.issues();
  }
  return {};
}

TEST(MultiTargetCalibration, RefusesUnknownTestsMetricsAndParametersWithTheirPointers) {
  const auto unknown = IssuesOf(R"([{"test": "rib_tensil", "metric": "stiffness", "value": 1,
                                     "uncertainty": 1}])");
  ASSERT_EQ(unknown.size(), 1u);
  EXPECT_EQ(unknown[0].pointer, "/calibrate/targets/0/test");
  EXPECT_NE(unknown[0].rule.find("rib_tensile"), std::string::npos);
  const auto metric = IssuesOf(R"([{"metric": "valu", "value": 1, "uncertainty": 1}])");
  ASSERT_EQ(metric.size(), 1u);
  EXPECT_EQ(metric[0].pointer, "/calibrate/targets/0/metric");
  const auto parameters = IssuesOf(
      R"([{"metric": "value", "value": 1, "uncertainty": 1, "parameters": {"delay_s": -1}}])");
  ASSERT_FALSE(parameters.empty());
  EXPECT_EQ(parameters[0].pointer, "/calibrate/targets/0/parameters/delay_s");
  const auto seeds = IssuesOf(R"([{"metric": "value", "value": 1, "uncertainty": 1}])",
                              R"(, "replicates": {"count": 2, "common_random_numbers": false})");
  ASSERT_EQ(seeds.size(), 1u);
  EXPECT_EQ(seeds[0].pointer, "/replicates/common_random_numbers");
}

TEST(MultiTargetCalibration, RefusesSearchOptionsItWouldNotRead) {
  const std::string text = R"({"name": "bad", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "linear"}},
    "design": {"variables": [{"name": "x0", "lower": -1, "upper": 1}]},
    "search": {"algorithm": "LN_COBYLA", "maxeval": 5,
               "initial_design": {"method": "latin_hypercube", "points": 4},
               "constraints": [{"metric": "x_norm", "upper": 1}]},
    "calibrate": {"targets": [{"metric": "value", "value": 1, "uncertainty": 1}]}})";
  try {
    CheckBeforeRun(Parse(text));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].pointer, "/search/constraints");
    EXPECT_EQ(e.issues()[1].pointer, "/search/initial_design");
  }
}

}  // namespace
}  // namespace interlock
