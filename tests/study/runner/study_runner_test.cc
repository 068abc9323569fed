// RunStudy end to end on the analytic virtual test: every study kind through the real NLopt,
// the real HDF5 store and the report tables.
#include "study/runner/study_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/study_report.h"  // WriteReportTables of a store
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "tests/support/runner_test_util.h"

namespace interlock {
namespace {

using test::Parse;
using test::RunText;
using test::TempDir;

const char* kSphereOptimize = R"({
  "name": "sphere-cobyla", "kind": "optimize",
  "test": {"name": "analytic", "parameters": {"function": "sphere"}},
  "design": {"variables": [
    {"name": "x0", "lower": -2.0, "upper": 3.0, "initial": 2.0},
    {"name": "x1", "lower": -2.0, "upper": 3.0, "initial": -1.5}]},
  "search": {"algorithm": "LN_COBYLA", "maxeval": 200, "xtol_rel": 1e-8, "initial_step": 0.2},
  "objective": {"metric": "value", "sense": "minimize"}
})";

TEST(StudyRunner, OptimizeFindsTheMinimumAndStoresEveryEvaluation) {
  const std::string dir = TempDir("optimize");
  const StudyOutcome out = RunText(kSphereOptimize, dir);
  ASSERT_EQ(out.best_point.size(), 2u);
  EXPECT_NEAR(out.best_point[0], 0.0, 1e-4);
  EXPECT_NEAR(out.best_point[1], 0.0, 1e-4);
  EXPECT_LT(out.best_value, 1e-7);
  EXPECT_EQ(out.computed, out.evaluations);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  EXPECT_EQ(static_cast<std::int64_t>(store->evaluations().size()), out.computed);
  EXPECT_EQ(store->best_index(), out.best_index);
  EXPECT_TRUE(store->finished());
  const auto& best = store->evaluations().at(static_cast<std::size_t>(out.best_index));
  EXPECT_DOUBLE_EQ(best.objective, out.best_value);
}

// The search's line names the objective by its metric and unit, and a maximized objective by
// its own value, not the negated one NLopt minimizes (the rib's stiffness is about 4.5e5 N/m).
TEST(StudyRunner, TheSearchLineNamesTheObjectiveWithItsUnitAndSign) {
  const std::string dir = TempDir("search-line");
  const StudyOutcome out = RunText(R"({
    "name": "rib-maximize", "kind": "optimize",
    "test": {"name": "rib_tensile", "parameters": {"product": "TX190L"}},
    "design": {"variables": [
      {"name": "bond_normal_stiffness_factor", "lower": 0.5, "upper": 1.5, "initial": 1.0}]},
    "search": {"algorithm": "LN_COBYLA", "maxeval": 3},
    "objective": {"metric": "stiffness", "sense": "maximize"}
  })", dir);
  const std::size_t at = out.termination.find("; best stiffness ");
  ASSERT_NE(at, std::string::npos) << out.termination;
  const double value = std::stod(out.termination.substr(at + 17));
  EXPECT_GT(value, 1e5) << out.termination;
  EXPECT_NE(out.termination.find(" N/m at ["), std::string::npos) << out.termination;
}

TEST(StudyRunner, RerunWithResumeRecomputesNothing) {
  const std::string dir = TempDir("rerun");
  const StudyOutcome first = RunText(kSphereOptimize, dir);
  const StudyOutcome again = RunText(kSphereOptimize, dir, OpenMode::kResume);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.reused, first.evaluations);
  EXPECT_EQ(again.best_point, first.best_point);
  EXPECT_EQ(again.best_value, first.best_value);
}

// A replicate journaled on its own (it finished while its evaluation was incomplete, and then
// the study stopped) is taken from the store on resume, not run again: the evaluation reports
// the stored value, one the test itself could never produce, and runs only the other two.
TEST(StudyRunner, AReplicateFinishedBeforeAStopIsNotRunAgainOnResume) {
  const std::string text = R"({
    "name": "three-replicates", "kind": "single",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [0.5, 0.5],
                                                "noise_std": 0.1}},
    "replicates": {"count": 3, "base_seed": 1}
  })";
  const std::string dir = TempDir("replicate-resume");
  EvaluationRecord probe;  // the key the runner gives the study's one evaluation
  probe.phase = "single";
  probe.replicates.resize(3);
  for (std::size_t r = 0; r < 3; ++r) probe.replicates[r].seed = 1 + r;
  ReplicateResult stored;
  stored.seed = 2;
  stored.value = -1234.5;
  stored.metrics["value"] = -1234.5;
  stored.wall_seconds = 1000.0;  // an earlier session's, not this one's test time
  {
    auto store = ResultStore::Open(dir, text, "three-replicates", Provenance{}, OpenMode::kCreate);
    store->AppendReplicate({probe.Key(), 1, stored});
  }
  const StudyOutcome resumed = RunText(text, dir, OpenMode::kResume);
  EXPECT_EQ(resumed.replicates_reused, 1);
  EXPECT_EQ(resumed.computed, 1);
  EXPECT_GE(resumed.framework_seconds, 0.0);
  EXPECT_LT(resumed.wall_seconds, 1000.0);
  const auto store = ResultStore::OpenReadOnly(resumed.store_path);
  ASSERT_EQ(store->evaluations().size(), 1u);
  const EvaluationRecord& e = store->evaluations()[0];
  ASSERT_EQ(e.replicates.size(), 3u);
  EXPECT_EQ(e.replicates[1].value, -1234.5);
  EXPECT_EQ(store->FindReplicate(probe.Key(), 1), nullptr);  // superseded by the evaluation
  // The other two ran, as in a study never stopped.
  const StudyOutcome fresh = RunText(text, TempDir("replicate-fresh"));
  const auto fresh_store = ResultStore::OpenReadOnly(fresh.store_path);
  const EvaluationRecord& f = fresh_store->evaluations()[0];
  EXPECT_EQ(e.replicates[0].value, f.replicates[0].value);
  EXPECT_EQ(e.replicates[2].value, f.replicates[2].value);
  EXPECT_NE(f.replicates[1].value, -1234.5);
}

TEST(StudyRunner, ADirectoryWithAnotherStudyIsRefusedWithoutResumeOrForce) {
  const std::string dir = TempDir("refuse");
  RunText(kSphereOptimize, dir);
  EXPECT_THROW(RunText(kSphereOptimize, dir), StoreError);
  std::string other = kSphereOptimize;
  other.replace(other.find("sphere-cobyla"), 13, "sphere-other1");
  EXPECT_THROW(RunText(other, dir, OpenMode::kResume), StoreError);
  EXPECT_NO_THROW(RunText(other, dir, OpenMode::kForce));
}

TEST(StudyRunner, SweepRunsEveryGridPointWithReplicatesAndCommonRandomNumbers) {
  const std::string dir = TempDir("sweep");
  const std::string text = R"({
    "name": "noisy-grid", "kind": "sweep",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "noise_std": 0.5}},
    "design": {"variables": [{"name": "x0", "lower": -1.0, "upper": 1.0}]},
    "sweep": {"method": "grid", "levels": 5},
    "replicates": {"count": 4, "base_seed": 7, "common_random_numbers": true}
  })";
  const StudyOutcome out = RunText(text, dir);
  EXPECT_EQ(out.evaluations, 5);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  ASSERT_EQ(store->evaluations().size(), 5u);
  // Common random numbers: replicate k carries the same noise at every point, so the
  // objective minus f(x) is the same for all points.
  const double noise0 = store->evaluations()[0].objective -
                        std::pow(store->evaluations()[0].point[0], 2);
  for (const auto& e : store->evaluations()) {
    ASSERT_EQ(e.replicates.size(), 4u);
    EXPECT_EQ(e.replicates[2].seed, 9u);
    EXPECT_NEAR(e.objective - e.point[0] * e.point[0], noise0, 1e-12);
    EXPECT_GT(e.std_dev, 0.0);
    EXPECT_NEAR(e.std_error, e.std_dev / 2.0, 1e-15);
  }
  EXPECT_NEAR(store->evaluations()[2].point[0], 0.0, 1e-15);  // the grid's middle level
}

TEST(StudyRunner, CalibrateStopsWithinTolerance) {
  const std::string dir = TempDir("calibrate");
  const std::string text = R"({
    "name": "calibrate-sphere", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "sphere"}},
    "design": {"variables": [{"name": "x0", "lower": 0.0, "upper": 10.0, "initial": 1.0}]},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 30, "xtol_rel": 1e-10},
    "calibrate": {"metric": "value", "target": 20.25, "tolerance_rel": 0.001}
  })";
  const StudyOutcome out = RunText(text, dir);
  EXPECT_LE(std::abs(out.best_value - 20.25) / 20.25, 0.001);
  EXPECT_NEAR(out.best_point[0], 4.5, 4.5 * 0.001);
  EXPECT_LE(out.evaluations, 30);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  const ReportFiles report = WriteReportTables(*store, dir + "/report");
  std::ifstream summary(dir + "/report/summary.md");
  const std::string text_md((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(text_md.find("## Calibration"), std::string::npos);
  EXPECT_NE(text_md.find("20.25"), std::string::npos);
}

TEST(StudyRunner, ConstraintKeepsTheBestPointFeasible) {
  const std::string dir = TempDir("constraint");
  // Minimize the sphere function subject to x0 >= 1 (x_norm >= 1 along x0): optimum x0 = 1.
  const std::string text = R"({
    "name": "constrained", "kind": "optimize",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x1": 0.0}},
    "design": {"variables": [{"name": "x0", "lower": -3.0, "upper": 3.0, "initial": 2.5}]},
    "search": {"algorithm": "LN_COBYLA", "maxeval": 100, "xtol_rel": 1e-8,
               "constraints": [{"metric": "x_norm", "lower": 1.0}]},
    "objective": {"metric": "value", "sense": "minimize"}
  })";
  const StudyOutcome out = RunText(text, dir);
  EXPECT_NEAR(out.best_point[0], 1.0, 1e-4);
  EXPECT_GE(std::abs(out.best_point[0]), 1.0 - 1e-6);
  // Reading the constraint at a point its objective just ran is no extra evaluation.
  EXPECT_EQ(out.evaluations, out.computed + out.reused);
  EXPECT_EQ(out.reused, 0);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  EXPECT_EQ(static_cast<std::int64_t>(store->evaluations().size()), out.evaluations);
}

TEST(StudyRunner, UnknownMetricAndUnavailableTestAreConfigErrors) {
  const std::string dir = TempDir("errors");
  std::string text = kSphereOptimize;
  text.replace(text.find("\"metric\": \"value\""), 17, "\"metric\": \"rut\"  ");
  try {
    RunText(text, dir);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_FALSE(e.issues().empty());
    EXPECT_EQ(e.issues()[0].pointer, "/objective/metric");
    EXPECT_NE(e.issues()[0].rule.find("x_norm"), std::string::npos);  // lists what exists
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/results.h5")) << "nothing runs on bad input";
}

}  // namespace
}  // namespace interlock
