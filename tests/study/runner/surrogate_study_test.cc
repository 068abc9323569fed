// Optimize studies with /search/algorithm "gp_ei" (the Gaussian-process search with expected
// improvement) through the real runner, store and CLI: it finds the minimum region, reports
// the design its model rates best, never proposes a design a pre-run constraint rules out,
// refuses constraints it cannot honour, gives the same results for the same seed with any
// number of jobs, and a study killed with SIGKILL resumes to the uninterrupted result.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "study/runner/surrogate_stage.h"
#include "study/store/result_store.h"
#include "tests/support/cli_util.h"
#include "tests/support/runner_test_util.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;
using test::RunText;
using test::TempDir;

// A noisy sphere over [-2, 2]^2 (minimum 0 at the origin), three points proposed at a time.
constexpr const char* kNoisySphere = R"({
  "name": "gp-sphere", "kind": "optimize",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "noise_std": 0.05}},
  "design": {"variables": [{"name": "x0", "lower": -2.0, "upper": 2.0},
                           {"name": "x1", "lower": -2.0, "upper": 2.0}]},
  "search": {"algorithm": "gp_ei", "maxeval": 24, "batch": 3, "seed": 5},
  "objective": {"metric": "value", "sense": "minimize"},
  "replicates": {"count": 1, "base_seed": 3}
})";

double Norm(const std::vector<double>& x) { return std::hypot(x[0], x[1]); }

TEST(SurrogateStudy, FindsTheMinimumRegionAndReportsTheModelsBest) {
  const std::string dir = TempDir("gp-sphere");
  const StudyOutcome out = RunText(kNoisySphere, dir);
  EXPECT_EQ(out.evaluations, 24);  // the optimizer's own initial design is within maxeval
  ASSERT_EQ(out.best_point.size(), 2u);
  EXPECT_LT(Norm(out.best_point), 0.4) << out.termination;
  EXPECT_NE(out.termination.find("gp_ei"), std::string::npos) << out.termination;
  EXPECT_NE(out.termination.find("posterior mean"), std::string::npos) << out.termination;
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  EXPECT_EQ(store->best_index(), out.best_index);
  int design = 0, search = 0;
  for (const EvaluationRecord& r : store->evaluations()) {
    design += r.phase == "design";
    search += r.phase == "search";
  }
  EXPECT_GT(design, 0);
  EXPECT_GT(search, 0);
  EXPECT_EQ(design + search, 24);
}

// Under heavy noise the lowest observed value is a lucky draw; the best reported is the one the
// model's posterior mean rates lowest.
TEST(SurrogateStudy, TheBestIsByThePosteriorMeanNotTheLowestDraw) {
  const std::string dir = TempDir("gp-noisy");
  std::string text = kNoisySphere;
  text.replace(text.find("0.05"), 4, "0.50");
  // Common random numbers would give every design the same draw: an offset, not noise.
  text.replace(text.find("\"base_seed\": 3"), 14, R"("base_seed": 3, "common_random_numbers": false)");
  const StudyOutcome out = RunText(text, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  const EvaluationRecord* lowest = nullptr;
  for (const EvaluationRecord& r : store->evaluations()) {
    if (!lowest || r.objective < lowest->objective) lowest = &r;
  }
  ASSERT_NE(lowest, nullptr);
  EXPECT_NE(out.best_index, lowest->index) << out.termination;
  EXPECT_NE(out.termination.find("not the lowest observed value"), std::string::npos)
      << out.termination;
  EXPECT_EQ(store->best_index(), out.best_index);
}

TEST(SurrogateStudy, SameSeedSameSequenceWithAnyNumberOfJobs) {
  const std::string dir = TempDir("gp-jobs");
  const StudyOutcome a = RunText(kNoisySphere, dir + "/a");
  const StudyOutcome b = RunText(kNoisySphere, dir + "/b");
  const StudyOutcome c = RunText(kNoisySphere, dir + "/c", OpenMode::kCreate, 2);
  const std::string expected = test::StoreEssentials(dir + "/a");
  EXPECT_EQ(test::StoreEssentials(dir + "/b"), expected);
  EXPECT_EQ(test::StoreEssentials(dir + "/c"), expected);
  EXPECT_EQ(b.best_index, a.best_index);
  EXPECT_EQ(c.best_index, a.best_index);
  // Another seed is another sequence.
  std::string other = kNoisySphere;
  other.replace(other.find("\"seed\": 5"), 9, "\"seed\": 6");
  RunText(other, dir + "/d");
  EXPECT_NE(test::StoreEssentials(dir + "/d"), expected);
}

// Rosenbrock's minimum (1, 1) lies outside |x| <= 1: the search presses against the constraint
// but no design it proposes breaks it (none is skipped), initial design included.
TEST(SurrogateStudy, APrerunConstraintIsNeverBrokenByAProposedDesign) {
  const std::string dir = TempDir("gp-constraint");
  const std::string text = R"({
    "name": "gp-constrained", "kind": "optimize",
    "test": {"name": "analytic", "parameters": {"function": "rosenbrock", "noise_std": 0.0}},
    "design": {"variables": [{"name": "x0", "lower": -2.0, "upper": 2.0},
                             {"name": "x1", "lower": -1.0, "upper": 3.0}]},
    "search": {"algorithm": "gp_ei", "maxeval": 20, "batch": 2, "seed": 2,
               "constraints": [{"metric": "x_norm_estimate", "upper": 1.0}]},
    "objective": {"metric": "value", "sense": "minimize"}
  })";
  const StudyOutcome out = RunText(text, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  ASSERT_EQ(store->evaluations().size(), 20u);
  for (const EvaluationRecord& r : store->evaluations()) {
    EXPECT_EQ(r.status, EvaluationStatus::kOk) << "evaluation " << r.index << " " << r.phase;
    EXPECT_LE(Norm(r.point), 1.0) << "evaluation " << r.index << " " << r.phase;
  }
  EXPECT_LE(Norm(out.best_point), 1.0);
  EXPECT_GT(Norm(out.best_point), 0.5) << "the constrained minimum is on the circle";
}

// The study's own initial design (not restricted to feasible points) may hold skipped designs:
// they are told as a finite stand-in and the search goes on, proposing only feasible ones.
TEST(SurrogateStudy, SkippedDesignsOfTheStudysInitialDesignAreToldAsAStandIn) {
  const std::string dir = TempDir("gp-skipped");
  const std::string text = R"({
    "name": "gp-skipped", "kind": "optimize",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "noise_std": 0.0}},
    "design": {"variables": [{"name": "x0", "lower": -2.0, "upper": 2.0},
                             {"name": "x1", "lower": -2.0, "upper": 2.0}]},
    "search": {"algorithm": "gp_ei", "maxeval": 10, "seed": 4,
               "initial_design": {"method": "latin_hypercube", "points": 8},
               "constraints": [{"metric": "x_norm_estimate", "upper": 1.5}]},
    "objective": {"metric": "value", "sense": "minimize"}
  })";
  const StudyOutcome out = RunText(text, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  ASSERT_EQ(store->evaluations().size(), 18u);
  int skipped_designs = 0;
  for (const EvaluationRecord& r : store->evaluations()) {
    if (r.phase == "design") {
      skipped_designs += r.status == EvaluationStatus::kSkipped;
    } else {
      EXPECT_EQ(r.status, EvaluationStatus::kOk) << "evaluation " << r.index;
    }
  }
  EXPECT_GT(skipped_designs, 0) << "the test needs a design outside the constraint";
  EXPECT_LT(Norm(out.best_point), 0.5);
}

TEST(SurrogateStudy, FailedStandInIsFiniteAndWorseThanEveryValue) {
  EXPECT_DOUBLE_EQ(FailedStandIn({1.0, 3.0, 2.0}), 3.2);
  EXPECT_GT(FailedStandIn({-4.0}), -4.0);
  EXPECT_GT(FailedStandIn({1e300, 1e300}), 1e300 * (1 - 1e-15));
}

TEST(SurrogateStudy, AConstraintOnAMeasuredMetricIsRefused) {
  const std::string dir = TempDir("gp-postrun");
  std::string text = kNoisySphere;
  text.replace(text.find("\"seed\": 5"), 9,
               R"("seed": 5, "constraints": [{"metric": "x_norm", "upper": 1.0}])");
  try {
    RunText(text, dir);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].pointer, "/search/constraints/0/metric");
    EXPECT_NE(e.issues()[0].rule.find("gp_ei"), std::string::npos) << e.issues()[0].rule;
  }
  EXPECT_FALSE(fs::exists(dir + "/results.h5")) << "nothing runs on bad input";
}

// Each replicate takes 60 ms: 30 evaluations in batches of 2 and the confirmation take about
// 1.3 s on one job, long enough to be killed at 0.3 s and 0.8 s.
constexpr const char* kSlowGpEi = R"({
  "name": "gp-slow", "kind": "optimize",
  "test": {"name": "analytic", "parameters": {"function": "rosenbrock", "noise_std": 0.2,
                                              "delay_s": 0.06}},
  "design": {"variables": [{"name": "x0", "lower": -2.0, "upper": 2.0},
                           {"name": "x1", "lower": -1.0, "upper": 3.0}]},
  "search": {"algorithm": "gp_ei", "maxeval": 24, "batch": 2, "seed": 9,
             "initial_design": {"method": "latin_hypercube", "points": 6}},
  "objective": {"metric": "value", "sense": "minimize"},
  "confirm": {"best": 2, "replicates": 2}
})";

using test::KillStudy;
using test::StartStudy;

std::string BestLine(const std::string& output) {
  const std::size_t at = output.find("best:");
  return at == std::string::npos ? "" : output.substr(at, output.find('\n', at) - at);
}

TEST(SurrogateStudy, KilledWithSigkillResumesToTheUninterruptedResult) {
  const fs::path dir = test::FreshDir("gp-resume");
  const fs::path config = test::WriteText(dir / "gp.json", kSlowGpEi);
  const test::CliResult whole =
      test::RunInterlock("run " + config.string() + " --out " + (dir / "whole").string());
  ASSERT_EQ(whole.status, 0) << whole.output;
  const std::string expected = test::StoreEssentials(dir / "whole");
  ASSERT_EQ(std::count(expected.begin(), expected.end(), '\n'), 32);  // 30 + 2 confirmed
  ASSERT_FALSE(BestLine(whole.output).empty()) << whole.output;

  for (const double delay_s : {0.3, 0.8}) {
    const fs::path out = dir / ("killed-" + std::to_string(static_cast<int>(delay_s * 100)));
    const pid_t child = StartStudy(config, out);
    ASSERT_GE(child, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    ASSERT_TRUE(KillStudy(child)) << "the study finished before it could be killed";
    const test::CliResult resumed =
        test::RunInterlock("run " + config.string() + " --resume --out " + out.string());
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    EXPECT_EQ(test::StoreEssentials(out), expected) << "after a kill at " << delay_s << " s";
    EXPECT_EQ(BestLine(resumed.output), BestLine(whole.output));
    EXPECT_NE(resumed.output.find("from the store"), std::string::npos) << resumed.output;
  }
}

}  // namespace
}  // namespace interlock
