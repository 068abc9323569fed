// The optimize study's stages beyond the search itself, on the analytic test (real NLopt, real
// HDF5 store, real report files): constraints known before running (points that break them are
// recorded, never run), a design space in which no design meets them (refused before any run),
// the multi-fidelity confirmation of the best designs with its reference designs, the local
// sensitivity fit of the report, and several runs at a time in one process (--jobs).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "reports/optimization_report.h"
#include "app/study_report.h"  // WriteReportTables of a store
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "tests/support/runner_test_util.h"
#include "study/protocols/registry.h"
#include "study/runner/study_runner.h"
#include "study/runner/task_runner.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

using test::Parse;
using test::RunText;
using test::TempDir;

// Sphere function, minimum at 0, but the budget |x| <= 1.5 known before running excludes
// the far corner of the box; the minimum is feasible.
const char* kBudgeted = R"({
  "name": "budgeted", "kind": "optimize",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "noise_std": 0.01}},
  "design": {"variables": [
    {"name": "x0", "lower": -1.0, "upper": 3.0, "initial": 0.5},
    {"name": "x1", "lower": -1.0, "upper": 3.0, "initial": 0.5}]},
  "search": {"algorithm": "LN_COBYLA", "maxeval": 30, "xtol_rel": 1e-6, "initial_step": 0.2,
             "initial_design": {"method": "latin_hypercube", "points": 12},
             "constraints": [{"metric": "x_norm_estimate", "upper": 1.5}]},
  "objective": {"metric": "value", "sense": "minimize"},
  "replicates": {"count": 2, "base_seed": 7},
  "confirm": {"best": 2, "replicates": 4, "parameters": {"noise_std": 0.0},
              "references": [{"name": "corner", "values": {"x0": 1.0, "x1": 1.0}}]}
})";

// Writes the report tables of `store` into dir/report and returns optimization.md's text.
std::string OptimizationReport(const ResultStore& store, const std::string& dir) {
  WriteReportTables(store, dir + "/report");
  std::ifstream md(dir + "/report/optimization.md");
  std::stringstream text;
  text << md.rdbuf();
  return text.str();
}

TEST(OptimizeStages, PrerunConstraintSkipsPointsAndConfirmationRunsTheBest) {
  const std::string dir = TempDir("budget");
  const StudyOutcome out = RunText(kBudgeted, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  int skipped = 0, confirmed = 0, references = 0;
  for (const EvaluationRecord& r : store->evaluations()) {
    const double norm = std::hypot(r.point[0], r.point[1]);
    if (r.status == EvaluationStatus::kSkipped) {
      ++skipped;
      EXPECT_GT(norm, 1.5);
      for (const ReplicateResult& rep : r.replicates) EXPECT_TRUE(rep.metrics.empty());
      EXPECT_NE(r.message.find("x_norm_estimate"), std::string::npos) << r.message;
    } else {
      EXPECT_LE(norm, 1.5 + 1e-9);  // nothing over the budget ever ran
    }
    if (r.phase == "confirm") {
      ++confirmed;
      ASSERT_EQ(r.replicates.size(), 4u);
      EXPECT_EQ(r.std_dev, 0.0);  // the confirmation's parameters: no noise
    }
    if (r.phase == "reference") {
      ++references;
      EXPECT_DOUBLE_EQ(r.objective, 2.0);  // 1² + 1², noise off
    }
  }
  EXPECT_GT(skipped, 0);  // a Latin hypercube over [-1, 3]² has points beyond |x| = 1.5
  EXPECT_EQ(confirmed, 2);
  EXPECT_EQ(references, 1);
  // The study's best is the best confirmed design, near the minimum.
  const EvaluationRecord& best = store->evaluations().at(static_cast<std::size_t>(store->best_index()));
  EXPECT_EQ(best.phase, "confirm");
  EXPECT_EQ(out.best_index, best.index);
  EXPECT_LT(best.objective, 1e-3);
  // The report says which figures came from which fidelity; the corner reference (2.0) is
  // worse than the best, so no warning about it.
  const std::string report = OptimizationReport(*store, dir);
  EXPECT_NE(report.find("confirmation (4 replicate(s))"), std::string::npos) << report;
  EXPECT_NE(report.find("screening (2 replicate(s))"), std::string::npos);
  EXPECT_NE(report.find("corner"), std::string::npos);
  EXPECT_NE(report.find("skipped: not run"), std::string::npos);
  EXPECT_EQ(report.find("did better than the best candidate"), std::string::npos);
  // Resumed, every evaluation (skipped ones too) is answered from the store.
  const StudyOutcome again = RunText(kBudgeted, dir, OpenMode::kResume);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.best_index, out.best_index);
  std::filesystem::remove_all(dir);
}

// feasible_only: the initial design is spread over the budget's region, so none of its points
// is skipped, the same as the plain Latin hypercube of that size would skip several; the
// points are those PlannedPoints (what `interlock check` prints) announced, in that order.
TEST(OptimizeStages, FeasibleOnlyInitialDesignSpreadsOverTheFeasibleRegion) {
  std::string text = kBudgeted;
  const std::string plain = R"("points": 12})";
  text.replace(text.find(plain), plain.size(), R"("points": 12, "feasible_only": true})");
  const std::vector<PlannedPoint> planned = PlannedPoints(Parse(text));
  ASSERT_EQ(planned.size(), 13u);  // 12 designs and the reference
  const std::vector<PlannedPoint> plain_planned = PlannedPoints(Parse(kBudgeted));
  int plain_skipped = 0;
  for (const PlannedPoint& p : plain_planned) plain_skipped += !p.skipped_because.empty();
  EXPECT_GT(plain_skipped, 0);
  double smallest_gap = 1e300;
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(planned[i].phase, "design");
    EXPECT_TRUE(planned[i].skipped_because.empty()) << planned[i].skipped_because;
    EXPECT_LE(std::hypot(planned[i].point[0], planned[i].point[1]), 1.5);
    for (std::size_t j = 0; j < i; ++j) {
      smallest_gap = std::min(smallest_gap, std::hypot(planned[i].point[0] - planned[j].point[0],
                                                       planned[i].point[1] - planned[j].point[1]));
    }
  }
  // Spread out: 12 points in the feasible part of the disc (area ≈ 4.9) sit ~0.6 apart if
  // evenly spaced; clustered points would not keep 0.2 from each other.
  EXPECT_GT(smallest_gap, 0.2);
  EXPECT_EQ(planned[12].phase, "reference:corner");
  EXPECT_TRUE(planned[12].skipped_because.empty());

  const std::string dir = TempDir("feasible_only");
  const StudyOutcome out = RunText(text, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  std::vector<std::vector<double>> designs;
  for (const EvaluationRecord& r : store->evaluations()) {
    if (r.phase == "design") {
      EXPECT_NE(r.status, EvaluationStatus::kSkipped);
      designs.push_back(r.point);
    }
  }
  ASSERT_EQ(designs.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(designs[i], planned[i].point);
  std::filesystem::remove_all(dir);
}

// The progress line counts finished evaluations, not a batch's points the moment the batch
// starts: on a fresh run each line follows one more finished (or skipped) evaluation, so its
// k-th line says at most k, and the time left is not cut short while the batch still runs.
TEST(OptimizeStages, ProgressCountsFinishedEvaluationsOnly) {
  const std::string dir = TempDir("progress");
  const std::string log_path = dir + ".progress";
  std::FILE* log = std::fopen(log_path.c_str(), "w+");
  ASSERT_NE(log, nullptr);
  RunnerOptions o;
  o.out_dir = dir;
  o.jobs = 2;
  o.progress = log;  // a file, not a terminal: plain lines ...
  o.progress_interval_s = 0.0;  // ... every one of them
  const StudyOutcome out = RunStudy(Parse(kBudgeted), kBudgeted, o);
  std::fclose(log);
  std::ifstream in(log_path);
  std::string line;
  std::vector<long> done;
  while (std::getline(in, line)) {
    const std::size_t open = line.find("] "), slash = line.find('/');
    if (open == std::string::npos || slash == std::string::npos) continue;
    done.push_back(std::stol(line.substr(open + 2, slash - open - 2)));
  }
  ASSERT_GT(done.size(), 12u);  // at least the initial design's 12 lines and the last one
  for (std::size_t k = 0; k < done.size(); ++k) {
    EXPECT_LE(done[k], static_cast<long>(k + 1)) << "line " << k + 1;
    if (k > 0) {
      EXPECT_GE(done[k], done[k - 1]) << "line " << k + 1;
    }
  }
  EXPECT_EQ(done.back(), out.evaluations);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(log_path);
}

TEST(OptimizeStages, AReferenceThatBeatsTheBestIsPointedOut) {
  // The reference sits on the sphere's minimum, which the search gets near but not onto.
  std::string text = kBudgeted;
  text.replace(text.find("\"x0\": 1.0, \"x1\": 1.0"), 20, "\"x0\": 0.0, \"x1\": 0.0");
  const std::string dir = TempDir("reference-wins");
  const StudyOutcome out = RunText(text, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  const std::string report = OptimizationReport(*store, dir);
  EXPECT_NE(report.find("**Reference corner (evaluation"), std::string::npos) << report;
  EXPECT_NE(report.find("did better than the best candidate"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(OptimizeStages, NoFeasibleDesignIsRefusedBeforeAnyRun) {
  std::string text = kBudgeted;
  text.replace(text.find("\"upper\": 1.5"), 12, "\"upper\": 0.1");
  text.replace(text.find("\"lower\": -1.0"), 13, "\"lower\": 1.0");
  text.replace(text.find("\"initial\": 0.5"), 14, "\"initial\": 1.5");
  const StudySpec spec = Parse(text);
  try {
    CheckBeforeRun(spec);
    FAIL() << "an infeasible design space was accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/search/constraints/0"), std::string::npos) << what;
    EXPECT_NE(what.find("no design within the bounds meets it"), std::string::npos) << what;
  }
}

TEST(OptimizeStages, InfeasibleStartWithoutInitialDesignIsRefused) {
  std::string text = kBudgeted;
  text.replace(text.find("\"initial\": 0.5"), 14, "\"initial\": 2.9");
  text.replace(text.find("\"initial_design\""), std::string("\"initial_design\": {\"method\": \"latin_hypercube\", \"points\": 12},").size(), "");
  try {
    CheckBeforeRun(Parse(text));
    FAIL() << "an infeasible start was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/design/variables"), std::string::npos) << e.what();
  }
}

TEST(OptimizeStages, ParallelJobsGiveTheSameResults) {
  const std::string serial_dir = TempDir("serial"), parallel_dir = TempDir("parallel");
  const StudyOutcome serial = RunText(kBudgeted, serial_dir, OpenMode::kCreate, 1);
  const StudyOutcome parallel = RunText(kBudgeted, parallel_dir, OpenMode::kCreate, 2);
  EXPECT_EQ(serial.best_point, parallel.best_point);
  EXPECT_EQ(serial.best_value, parallel.best_value);
  const auto a = ResultStore::OpenReadOnly(serial.store_path);
  const auto b = ResultStore::OpenReadOnly(parallel.store_path);
  ASSERT_EQ(a->evaluations().size(), b->evaluations().size());
  for (std::size_t k = 0; k < a->evaluations().size(); ++k) {
    EXPECT_EQ(a->evaluations()[k].Key(), b->evaluations()[k].Key());
    EXPECT_EQ(a->evaluations()[k].objective == b->evaluations()[k].objective ||
                  (std::isnan(a->evaluations()[k].objective) && std::isnan(b->evaluations()[k].objective)),
              true);
  }
  std::filesystem::remove_all(serial_dir);
  std::filesystem::remove_all(parallel_dir);
}

TEST(OptimizeStages, LocalSensitivityRecoversALinearFunction) {
  // Records of f = 3 x0 - 2 x1 + 5 at points around (1, 1): the fit gives the slopes exactly.
  const StudySpec spec = Parse(kBudgeted);
  std::vector<EvaluationRecord> records;
  const double pts[][2] = {{1, 1}, {1.2, 1}, {1, 1.3}, {0.8, 0.9}, {1.1, 0.7}, {0.9, 1.2}, {2.5, 2.5}};
  for (const auto& p : pts) {
    EvaluationRecord r;
    r.phase = "design";
    r.point = {p[0], p[1]};
    r.objective = 3 * p[0] - 2 * p[1] + 5;
    records.push_back(r);
  }
  const SensitivityFit fit = LocalSensitivity(spec, records, {1.0, 1.0});
  ASSERT_TRUE(fit.ok) << fit.note;
  EXPECT_EQ(fit.designs_used, 6);  // 2d + 2 nearest: the far point is left out
  EXPECT_NEAR(fit.variables[0].slope, 3.0, 1e-9);
  EXPECT_NEAR(fit.variables[1].slope, -2.0, 1e-9);
  EXPECT_NEAR(fit.variables[0].range_effect, 0.1 * 4.0 * 3.0, 1e-9);
  // Too few designs: no fit, and it says why.
  records.resize(3);
  EXPECT_FALSE(LocalSensitivity(spec, records, {1.0, 1.0}).ok);
}

}  // namespace
}  // namespace interlock

namespace interlock {
namespace {

// A task runner that runs the first `finish` tasks of a batch, reports them, and then dies (as
// a killed job would): what was reported must already be in the store.
class DyingRunner : public TaskRunner {
 public:
  explicit DyingRunner(std::size_t finish) : finish_(finish) {}
  std::vector<TestOutcome> Run(const std::vector<ReplicateTask>& tasks,
                               const OutcomeCallback& on_done) override {
    std::vector<TestOutcome> out(tasks.size());
    for (std::size_t k = 0; k < finish_ && k < tasks.size(); ++k) {
      out[k] = RunTask(tasks[k]);
      on_done(k, out[k]);
    }
    throw std::runtime_error("the job was killed");
  }
  int workers() const override { return 1; }

 private:
  std::size_t finish_;
};

TEST(OptimizeStages, FinishedEvaluationsOfABatchAreStoredBeforeTheBatchEnds) {
  const std::string dir = TempDir("dying");
  const std::string text = R"({
    "name": "sweep-dies", "kind": "sweep",
    "test": {"name": "analytic", "parameters": {"function": "sphere"}},
    "design": {"variables": [{"name": "x0", "lower": -1, "upper": 1},
                             {"name": "x1", "lower": -1, "upper": 1}]},
    "sweep": {"method": "grid", "levels": 3},
    "replicates": {"count": 2}})";
  DyingRunner runner(5);  // 2 replicates per point: points 0 and 1 complete, point 2 half
  RunnerOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.task_runner = &runner;
  EXPECT_THROW(RunStudy(Parse(text), text, o), std::runtime_error);
  const auto store = ResultStore::OpenReadOnly(dir);
  ASSERT_EQ(store->evaluations().size(), 2u);
  EXPECT_EQ(store->evaluations()[0].replicates.size(), 2u);
  // Resumed with a runner that works, the two are answered from the store.
  const StudyOutcome out = RunText(text, dir, OpenMode::kResume);
  EXPECT_EQ(out.reused, 2);
  EXPECT_EQ(out.computed, 7);
  std::filesystem::remove_all(dir);
}

// A task runner that runs a batch here, one task at a time, and keeps the order it was given.
class RecordingRunner : public TaskRunner {
 public:
  std::vector<TestOutcome> Run(const std::vector<ReplicateTask>& tasks,
                               const OutcomeCallback& on_done) override {
    for (const ReplicateTask& t : tasks) given_.push_back(t);
    return LocalTaskRunner(1).Run(tasks, on_done);
  }
  int workers() const override { return 1; }
  const std::vector<ReplicateTask>& given() const { return given_; }

 private:
  std::vector<ReplicateTask> given_;
};

TEST(OptimizeStages, ABatchStartsItsLongestRunsFirstAndStoresEachWhereItBelongs) {
  // A grid whose points last 0, 10 or 20 ms (delay_s, which the analytic test also gives as its
  // estimated_cost) at three x0 each, two replicates each with noise, so that a value tells
  // which point and which replicate it came from.
  const std::string dir = TempDir("longest-first");
  const std::string text = R"({
    "name": "longest-first", "kind": "sweep",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "noise_std": 0.5}},
    "design": {"variables": [{"name": "x0", "lower": -1.0, "upper": 1.0},
                             {"name": "delay_s", "lower": 0.0, "upper": 0.02}]},
    "sweep": {"method": "grid", "levels": 3},
    "replicates": {"count": 2, "base_seed": 3}})";
  RecordingRunner runner;
  RunnerOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.task_runner = &runner;
  RunStudy(Parse(text), text, o);
  // Longest first; among equal costs, the sweep's own order (points, then replicates).
  ASSERT_EQ(runner.given().size(), 18u);
  for (std::size_t k = 1; k < runner.given().size(); ++k) {
    const ReplicateTask& before = runner.given()[k - 1];
    const ReplicateTask& task = runner.given()[k];
    const double d0 = before.parameters.at("delay_s"), d1 = task.parameters.at("delay_s");
    EXPECT_GE(d0, d1) << "task " << k;
    if (d0 == d1) {
      const double x0 = before.parameters.at("x0"), x1 = task.parameters.at("x0");
      EXPECT_TRUE(x0 < x1 || (x0 == x1 && before.seed < task.seed)) << "task " << k;
    }
  }
  EXPECT_EQ(runner.given().front().parameters.at("delay_s"), 0.02);
  // The store keeps the sweep's order, and each record its own point's runs: the values the
  // test gives at that point and seed, run directly.
  const auto store = ResultStore::OpenReadOnly(dir);
  const auto analytic = MakeVirtualTest("analytic");
  ASSERT_EQ(store->evaluations().size(), 9u);
  for (const EvaluationRecord& e : store->evaluations()) {
    nlohmann::json p = {{"function", "sphere"}, {"noise_std", 0.5}, {"x0", e.point[0]},
                        {"delay_s", 0.0}};
    ASSERT_EQ(e.replicates.size(), 2u);
    for (const ReplicateResult& rep : e.replicates) {
      EXPECT_EQ(rep.value, analytic->Run(p, rep.seed).metrics.at("value"))
          << "evaluation " << e.index << ", seed " << rep.seed;
    }
  }
  EXPECT_EQ(store->evaluations()[0].point, (std::vector<double>{-1.0, 0.0}));
  std::filesystem::remove_all(dir);
}

TEST(OptimizeStages, ParallelJobsReportEveryTaskOnTheCallingThread) {
  LocalTaskRunner runner(2);
  std::vector<ReplicateTask> tasks;
  for (int k = 0; k < 7; ++k) {
    tasks.push_back({"analytic", {{"function", "sphere"}, {"x", {0.1 * k}}}, 1});
  }
  const auto caller = std::this_thread::get_id();
  std::vector<int> seen(tasks.size(), 0);
  bool same_thread = true;
  const std::vector<TestOutcome> out =
      runner.Run(tasks, [&](std::size_t k, const TestOutcome& o) {
        ++seen[k];
        same_thread = same_thread && std::this_thread::get_id() == caller;
        EXPECT_NEAR(o.metrics.at("value"), 0.01 * k * k, 1e-12);
      });
  EXPECT_TRUE(same_thread);
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_NEAR(out[6].metrics.at("value"), 0.36, 1e-12);
}

}  // namespace
}  // namespace interlock
