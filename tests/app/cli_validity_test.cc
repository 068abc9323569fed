// Results that are not results are never recorded as "ok", through the `interlock` executable
// as a user runs it: a metric that is not a number fails its replicate (every test, in one
// place: RunTask), a geogrid run whose figures mean nothing fails with the test's reason, `check`
// prints each planned run's estimated cost and refuses a run of impossibly many steps, and the
// engine demo fails when its energy balance does not close.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "study/store/result_store.h"
#include "tests/support/cli_util.h"
#include "tests/support/runner_test_util.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;
constexpr auto RunCli = &test::RunInterlock;

fs::path Dir(const std::string& name) {
  const fs::path dir = test::TempDir("validity-" + name);
  fs::create_directories(dir);
  return dir;
}

fs::path WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// x0 = 1e200: the sphere function's x0² overflows to inf.
constexpr const char* kInfiniteSingle = R"({
  "name": "infinite-single", "kind": "single",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1e200, 0.0]}}
})";

// A grid over x0 in [0, 1e200], 2 levels: x0 = 0 (value 0) and x0 = 1e200 (value inf).
constexpr const char* kInfiniteSweep = R"({
  "name": "infinite-sweep", "kind": "sweep",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "x1": 0.0}},
  "design": {"variables": [{"name": "x0", "lower": 0.0, "upper": 1e200}]},
  "sweep": {"method": "grid", "levels": 2},
  "objective": {"metric": "value", "sense": "minimize"}
})";

TEST(NonFiniteMetrics, AnInfiniteObjectiveFailsTheStudyWithTheMetricNamed) {
  const fs::path dir = Dir("inf-single");
  const fs::path config = WriteFile(dir / "study.json", kInfiniteSingle);
  const Result r = RunCli("run " + config.string() + " --quiet --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("metric 'value' is inf"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("best: inf"), std::string::npos) << r.output;
  const auto store = ResultStore::OpenReadOnly((dir / "out" / "results.h5").string());
  ASSERT_EQ(store->evaluations().size(), 1u);
  const EvaluationRecord& e = store->evaluations().front();
  EXPECT_EQ(e.status, EvaluationStatus::kFailed);
  ASSERT_EQ(e.replicates.size(), 1u);
  EXPECT_EQ(e.replicates[0].status, EvaluationStatus::kFailed);
  EXPECT_NE(e.replicates[0].message.find("metric 'value' is inf"), std::string::npos);
  // The non-finite figures are dropped (their value is in the message); the finite ones stay.
  EXPECT_EQ(e.replicates[0].metrics.count("value"), 0u);
}

TEST(NonFiniteMetrics, ASweepKeepsItsFinitePointsAndFailsTheOthers) {
  const fs::path dir = Dir("inf-sweep");
  const fs::path config = WriteFile(dir / "study.json", kInfiniteSweep);
  const Result r = RunCli("run " + config.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 0) << r.output;  // a sweep with some failed points is a result
  EXPECT_NE(r.output.find("best: 0 at evaluation 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 of 2 evaluations failed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("metric 'value' is inf"), std::string::npos) << r.output;
}

TEST(NonFiniteMetrics, UnderMpiTheStudyGoesOnInsteadOfAborting) {
  // An outcome travels between ranks as JSON, where inf is null: before, rank 0 aborted the
  // study with "[json.exception.type_error.302] type must be number, but is null".
  const std::string mpiexec = INTERLOCK_MPIEXEC;
  if (mpiexec.empty()) GTEST_SKIP() << "MPI was not found at configure time";
  const fs::path dir = Dir("inf-mpi");
  const fs::path config = WriteFile(dir / "study.json", kInfiniteSweep);
  const std::string command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                              mpiexec + " --oversubscribe -np 2 " + INTERLOCK_CLI + " run " +
                              config.string() + " --quiet --out " + (dir / "out").string() +
                              " 2>&1";
  Result mpi;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) mpi.output.append(buf.data(), n);
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << mpi.output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << mpi.output;
  EXPECT_EQ(mpi.output.find("json.exception"), std::string::npos) << mpi.output;
  EXPECT_NE(mpi.output.find("metric 'value' is inf"), std::string::npos) << mpi.output;
}

TEST(NonFiniteMetrics, TheRunnerApiNamesEveryNonFiniteMetric) {
  // The Rastrigin function of x0 = 1e200 overflows, and so does its x_norm: both are named.
  const std::string text = R"({
    "name": "nan-single", "kind": "single",
    "test": {"name": "analytic", "parameters": {"function": "rastrigin", "x": [1e200]}}
  })";
  const std::string dir = test::TempDir("validity-nan-api");
  const StudyOutcome outcome = test::RunText(text, dir);
  const auto store = ResultStore::OpenReadOnly(outcome.store_path);
  ASSERT_EQ(store->evaluations().size(), 1u);
  const ReplicateResult& rep = store->evaluations().front().replicates.at(0);
  EXPECT_EQ(rep.status, EvaluationStatus::kFailed);
  EXPECT_NE(rep.message.find("metric 'value' is inf"), std::string::npos) << rep.message;
  EXPECT_NE(rep.message.find("metric 'x_norm' is inf"), std::string::npos) << rep.message;
  EXPECT_LT(outcome.best_index, 0);
}

TEST(RunValidity, ARibTooStiffForItsBondsFailsTheStudyWithTheReason) {
  // Before: exit 0, status ok, stiffness 2.6e-6 N/m with 9 of 29 bonds broken.
  const fs::path dir = Dir("rib-1e16");
  const fs::path config = WriteFile(dir / "study.json", R"({
    "name": "rib-1e16", "kind": "single",
    "test": {"name": "rib_tensile", "parameters": {"bond_normal_stiffness": 1e16}}
  })");
  const Result r = RunCli("run " + config.string() + " --quiet --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("invalid run: 9 of 29 bonds broke"), std::string::npos) << r.output;
  const auto store = ResultStore::OpenReadOnly((dir / "out" / "results.h5").string());
  ASSERT_EQ(store->evaluations().size(), 1u);
  EXPECT_EQ(store->evaluations().front().status, EvaluationStatus::kFailed);
}

TEST(EstimatedCost, CheckPrintsTheCostOfAnOverStiffRib) {
  // 1e20 Pa/m passes `check` (it is a valid stiffness), but the pull would take 3.4e8 steps:
  // the planned point's estimated_cost (seconds) says so before anything runs.
  const fs::path dir = Dir("rib-cost");
  const fs::path config = WriteFile(dir / "study.json", R"({
    "name": "rib-cost", "kind": "calibrate",
    "test": {"name": "rib_tensile", "parameters": {}},
    "design": {"variables": [
      {"name": "bond_normal_stiffness", "lower": 1e10, "upper": 1e20, "initial": 1e20}]},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 5},
    "calibrate": {"metric": "stiffness", "target": 451000, "tolerance_rel": 0.01}
  })");
  const Result r = RunCli("check " + config.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::size_t header = r.output.find("estimated_cost");
  ASSERT_NE(header, std::string::npos) << r.output;
  // The start row: phase, the variable, then the estimates in name order (cost, steps, step).
  const std::size_t row = r.output.find("  start  1e+20  ", header);
  ASSERT_NE(row, std::string::npos) << r.output;
  const double cost = std::stod(r.output.substr(row + std::string("  start  1e+20  ").size()));
  EXPECT_GT(cost, 3600.0) << r.output;
}

TEST(EstimatedCost, CheckRefusesARibPullOfMoreThanABillionSteps) {
  const fs::path dir = Dir("rib-steps");
  const fs::path config = WriteFile(dir / "study.json", R"({
    "name": "rib-steps", "kind": "single",
    "test": {"name": "rib_tensile", "parameters": {"pull_velocity": 1e-6}}
  })");
  const Result r = RunCli("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/test/parameters/pull_velocity = 1e-06: makes the pull"),
            std::string::npos)
      << r.output;
}

TEST(EngineDemo, ATimeStepNearTheCriticalOneWarnsAndFailsOnTheEnergyBalance) {
  // 3e-5 s is 0.90 of the pour box's critical step (3.33e-5 s): the balance error is 18% of the
  // energy released. Before: exit 0, no warning.
  const Result r = RunCli("demo --engine --layers 1 --seconds 0.05 --time-step 3e-5");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("demo: warning: the time step 3e-05 s is 0.90 of the critical time step"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("demo: the energy balance error is 17.8% of the energy released (at "
                          "most 5% allowed)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("rerun with a smaller --time-step"), std::string::npos) << r.output;
}

TEST(EngineDemo, ASmallTimeStepPassesWithoutAWarning) {
  const Result r = RunCli("demo --engine --layers 1 --seconds 0.02 --time-step 5e-6");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("balance error"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace interlock
