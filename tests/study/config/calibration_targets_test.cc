#include "study/config/calibration_targets.h"

#include <gtest/gtest.h>

#include "study/config/config_file.h"
#include "study/config/study_parser.h"

namespace interlock {
namespace {

std::vector<ConfigIssue> Issues(const std::string& targets, StudySpec* spec = nullptr) {
  const std::string text = R"({"name": "t", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "linear"}},
    "design": {"variables": [{"name": "x0", "lower": -1, "upper": 1}]},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 5},
    "calibrate": {"targets": )" + targets + "}}";
  std::vector<ConfigIssue> issues;
  StudySpec parsed = ParseStudy(ParseConfigText(text), issues);
  if (spec) *spec = parsed;
  return issues;
}

TEST(CalibrationTargets, ReadsTargetsWithDefaultsAndRelativeUncertainty) {
  StudySpec spec;
  ASSERT_TRUE(Issues(R"([{"metric": "value", "value": 4, "uncertainty_rel": 0.25},
                         {"test": "rib_tensile", "name": "k", "metric": "stiffness",
                          "value": 451000, "uncertainty": 20000}])", &spec).empty());
  ASSERT_EQ(spec.calibrate.targets.size(), 2u);
  EXPECT_EQ(spec.calibrate.targets[0].name, "analytic/value");
  EXPECT_EQ(spec.calibrate.targets[0].test, "analytic");
  EXPECT_DOUBLE_EQ(spec.calibrate.targets[0].uncertainty, 1.0);
  EXPECT_EQ(spec.calibrate.targets[1].name, "k");
  // The study's test parameters only reach targets of the study's test.
  EXPECT_EQ(TargetBaseParameters(spec.calibrate.targets[0], spec.test).at("function"), "linear");
  EXPECT_FALSE(TargetBaseParameters(spec.calibrate.targets[1], spec.test).contains("function"));
}

TEST(CalibrationTargets, RefusesZeroAndNegativeUncertaintyAtItsPointer) {
  const auto issues = Issues(R"([{"metric": "value", "value": 4, "uncertainty": 0},
                                 {"metric": "x_norm", "value": 4, "uncertainty_rel": -0.1}])");
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].pointer, "/calibrate/targets/0/uncertainty");
  EXPECT_EQ(issues[1].pointer, "/calibrate/targets/1/uncertainty_rel");
}

TEST(CalibrationTargets, RefusesTwoTargetsOfTheSameMeasurement) {
  const auto issues = Issues(R"([{"metric": "value", "value": 4, "uncertainty": 1},
                                 {"name": "again", "metric": "value", "value": 5,
                                  "uncertainty": 2}])");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/calibrate/targets/1");
  EXPECT_NE(issues[0].rule.find("/calibrate/targets/0"), std::string::npos);
}

TEST(CalibrationTargets, TheSingleTargetFormIsNotMixedWithTargets) {
  std::vector<ConfigIssue> issues;
  ParseStudy(ParseConfigText(R"({"name": "t", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "linear"}},
    "design": {"variables": [{"name": "x0", "lower": -1, "upper": 1}]},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 5},
    "calibrate": {"metric": "value", "target": 1,
                  "targets": [{"metric": "value", "value": 4, "uncertainty": 1}]}})"), issues);
  EXPECT_FALSE(issues.empty());
}

}  // namespace
}  // namespace interlock
