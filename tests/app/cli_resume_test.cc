// The `interlock` executable as a user runs it: exit statuses and messages for bad input, a
// study killed with SIGKILL mid-run then resumed gives exactly the uninterrupted results, and
// the benchmark's state digest.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "study/store/journal.h"
#include "study/store/result_store.h"
#include "tests/support/cli_util.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;
constexpr auto RunCli = &test::RunInterlock;
constexpr auto WriteFile = &test::WriteText;

fs::path TempDir(const std::string& name) { return test::FreshDir(name); }

// The revision is read at every build, not once at configure time: a binary built after a
// commit names that commit (the provenance every result store records).
TEST(Cli, VersionNamesTheCommitTheBinaryWasBuiltFrom) {
  const std::string git = std::string("git -C ") + INTERLOCK_SOURCE_DIR + " rev-parse --short HEAD";
  FILE* pipe = popen((git + " 2>/dev/null").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 128> buf{};
  const std::size_t n = fread(buf.data(), 1, buf.size() - 1, pipe);
  if (pclose(pipe) != 0 || n == 0) GTEST_SKIP() << "not a git checkout";
  std::string revision(buf.data(), n);
  while (!revision.empty() && std::isspace(static_cast<unsigned char>(revision.back()))) {
    revision.pop_back();
  }
  const Result r = RunCli("--version");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(" + revision), std::string::npos)
      << r.output << " (the tree is at " << revision << "; rebuild after a commit)";
}

TEST(Cli, MalformedJsonIsExitTwoWithLineAndColumn) {
  const fs::path dir = TempDir("malformed");
  const fs::path config = WriteFile(dir / "bad.json", "{\n  \"name\": \"x\",\n  \"kind\": ]\n}\n");
  const Result r = RunCli("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("line 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("column"), std::string::npos) << r.output;
}

TEST(Cli, AllSchemaErrorsAreReportedAtOnceWithPointers) {
  const fs::path dir = TempDir("schema");
  const fs::path config = WriteFile(dir / "bad.json", R"({
    "name": "typos", "kind": "optimize",
    "test": {"name": "analytic", "parameters": {"function": "sphere"}},
    "design": {"variables": [{"name": "x0", "lower": 1.0, "upper": 0.5, "intial": 0.7}]},
    "search": {"algorithm": "LN_NOSUCH", "maxeval": 10},
    "replicates": {"count": 0},
    "objective": {"metric": "value"}
  })");
  const Result r = RunCli("run " + config.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/design/variables/0/intial"), std::string::npos) << r.output;
  // A schema error (the typo), a schema range error and a semantic one (the algorithm name) in
  // one run: nothing is held back for the next run.
  EXPECT_NE(r.output.find("/replicates/count"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/search/algorithm"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "results.h5"));
}

TEST(Cli, UnavailableTestIsExitTwo) {
  const fs::path dir = TempDir("unavailable");
  const fs::path config = WriteFile(dir / "pullout.json", R"({
    "name": "pullout", "kind": "single",
    "test": {"name": "pullout", "parameters": {}}
  })");
  const Result r = RunCli("run " + config.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/test/name"), std::string::npos) << r.output;
}

const char* kSlowSweep = test::kSlowSweepStudy;
constexpr auto Essentials = &test::StoreEssentials;

using test::KillStudy;
using test::StartStudy;

TEST(Cli, StudyKilledWithSigkillResumesToTheUninterruptedResult) {
  const fs::path dir = TempDir("resume");
  const fs::path config = WriteFile(dir / "sweep.json", kSlowSweep);
  const Result whole = RunCli("run " + config.string() + " --quiet --out " + (dir / "whole").string());
  ASSERT_EQ(whole.status, 0) << whole.output;
  const std::string expected = Essentials(dir / "whole");
  ASSERT_EQ(std::count(expected.begin(), expected.end(), '\n'), 40);

  for (const double delay_s : {0.3, 0.8, 1.3}) {
    const fs::path out = dir / ("killed-" + std::to_string(static_cast<int>(delay_s * 100)));
    const pid_t child = StartStudy(config, out);
    ASSERT_GE(child, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    ASSERT_TRUE(KillStudy(child)) << "the study finished before it could be killed";
    const Result resumed =
        RunCli("run " + config.string() + " --quiet --resume --out " + out.string());
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    EXPECT_EQ(Essentials(out), expected) << "after a kill at " << delay_s << " s";
  }
}

// Killed while an evaluation's later replicates still run, a study keeps the ones that finished:
// the resumed study runs only the rest and ends with the uninterrupted study's results. The
// kill comes once the journal holds a finished replicate, not after a guessed delay.
TEST(Cli, AStudyKilledBetweenReplicatesRunsOnlyTheRestOnResume) {
  const fs::path dir = TempDir("replicates");
  const fs::path config = WriteFile(dir / "single.json", R"({
    "name": "slow-replicates", "kind": "single",
    "test": {"name": "analytic", "parameters": {"function": "rosenbrock", "x": [0.3, 0.2],
                                                "noise_std": 0.1, "delay_s": 1.0}},
    "replicates": {"count": 3, "base_seed": 5}
  })");
  const Result whole = RunCli("run " + config.string() + " --quiet --out " + (dir / "whole").string());
  ASSERT_EQ(whole.status, 0) << whole.output;

  const fs::path out = dir / "killed";
  const pid_t child = StartStudy(config, out);
  ASSERT_GE(child, 0);
  auto journaled_replicates = [&] {
    try {
      const JournalScan scan = ScanJournal((out / "results.journal").string());
      return std::count_if(scan.records.begin(), scan.records.end(), [](const JournalRecord& r) {
        return r.type == JournalRecordType::kReplicate;
      });
    } catch (const StoreError&) {
      return std::ptrdiff_t{0};  // not written yet
    }
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (journaled_replicates() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(KillStudy(child)) << "the study finished before it could be killed";
  ASSERT_GE(journaled_replicates(), 1);
  EXPECT_EQ(ResultStore::OpenReadOnly(out.string())->evaluations().size(), 0u);

  const Result resumed = RunCli("run " + config.string() + " --resume --out " + out.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("replicate(s) of evaluations the earlier session left incomplete"),
            std::string::npos)
      << resumed.output;
  EXPECT_EQ(Essentials(out), Essentials(dir / "whole"));
}

// Under mpirun the runs spread over the ranks (rank 0 keeps the store) and the results equal a
// serial run's, bit for bit.
TEST(Cli, MpirunGivesTheSerialResults) {
  const std::string mpiexec = INTERLOCK_MPIEXEC;
  ASSERT_FALSE(mpiexec.empty()) << "MPI was not found at configure time (scripts/setup-deps installs OpenMPI)";
  const fs::path dir = TempDir("mpi");
  std::string sweep = kSlowSweep;
  sweep.replace(sweep.find("\"delay_s\": 0.02"), 15, "\"delay_s\": 0.0 ");
  const fs::path config = WriteFile(dir / "sweep.json", sweep);
  const Result serial = RunCli("run " + config.string() + " --quiet --out " + (dir / "serial").string());
  ASSERT_EQ(serial.status, 0) << serial.output;
  for (const int ranks : {2, 3}) {
    const fs::path out = dir / ("np" + std::to_string(ranks));
    const std::string command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                                mpiexec + " --oversubscribe -np " + std::to_string(ranks) + " " +
                                INTERLOCK_CLI + " run " + config.string() + " --quiet --out " +
                                out.string() + " 2>&1";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
    EXPECT_EQ(Essentials(out), Essentials(dir / "serial")) << ranks << " ranks";
  }
}

// A suite runs each member into OUT/<member name>/ and tabulates them in OUT/summary.md, each row
// naming the metric its "achieved" value is of: a single study without an objective reports its
// test's first metric (the analytic test's "value"), an optimization its objective's metric.
TEST(Cli, SuiteSummaryNamesEachMembersMetric) {
  const fs::path dir = TempDir("suite");
  WriteFile(dir / "one.json", R"({
    "name": "one-point", "kind": "single",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [0.5, 0.0]}}
  })");
  WriteFile(dir / "search.json", R"({
    "name": "norm-search", "kind": "optimize",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x1": 0.0}},
    "design": {"variables": [{"name": "x0", "lower": -1.0, "upper": 1.0, "initial": 0.5}]},
    "objective": {"metric": "x_norm", "sense": "minimize"},
    "search": {"algorithm": "LN_BOBYQA", "maxeval": 8}
  })");
  const fs::path suite = WriteFile(dir / "suite.json", R"({
    "name": "two", "kind": "suite", "studies": ["one.json", "search.json"]
  })");
  const Result r = RunCli("run " + suite.string() + " --quiet --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "one-point" / "results.h5"));
  EXPECT_TRUE(fs::exists(dir / "out" / "norm-search" / "results.h5"));
  std::ifstream file(dir / "out" / "summary.md");
  const std::string summary((std::istreambuf_iterator<char>(file)), {});
  // f = 0.5^2 at the single point.
  EXPECT_NE(summary.find("| one-point | - | value | - | 0.25 |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| norm-search | - | x_norm | - |"), std::string::npos) << summary;
}

TEST(Cli, ExistingStudyNeedsResumeOrForce) {
  const fs::path dir = TempDir("exists");
  const fs::path config = WriteFile(dir / "s.json", R"({
    "name": "tiny", "kind": "single",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0]}}
  })");
  const std::string out = " --quiet --out " + (dir / "out").string();
  ASSERT_EQ(RunCli("run " + config.string() + out).status, 0);
  const Result again = RunCli("run " + config.string() + out);
  EXPECT_EQ(again.status, 2) << again.output;
  EXPECT_NE(again.output.find("--resume"), std::string::npos) << again.output;
  EXPECT_EQ(RunCli("run " + config.string() + out + " --force").status, 0);
  const Result report = RunCli("report " + (dir / "out" / "results.h5").string());
  EXPECT_EQ(report.status, 0) << report.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "report" / "evaluations.csv"));
  const Result foreign = RunCli("report " + config.string());
  EXPECT_EQ(foreign.status, 2) << foreign.output;
}

TEST(Cli, AStudyWhoseEveryEvaluationFailedIsExitOneWithTheReason) {
  // Contacts so soft that a falling sphere jumps through its own radius in one step: the
  // engine stops the pour, the evaluation fails, and the study must say so (the reason on
  // stderr and in report/summary.md, status 1), not end as if it had merely nothing to show.
  const fs::path dir = TempDir("all-failed");
  const fs::path config = WriteFile(dir / "s.json", R"({
    "name": "doomed", "kind": "single",
    "test": {"name": "angle_of_repose", "parameters": {"template": "sphere", "count": 20,
             "particle_size": 0.04, "hopper_height": 0.15, "normal_stiffness": 5.0,
             "pour_rate": 250, "time_step_safety": 0.5}}
  })");
  const Result r = RunCli("run " + config.string() + " --quiet --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("doomed: 1 of 1 evaluations failed; evaluation 0: "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the pour failed at t = "), std::string::npos) << r.output;
}

// `interlock bench pour` ends its stage table with a digest of the final state, so that a speed
// change can show it stepped the same bits: the same run twice gives the same digest, one step
// more another.
TEST(Cli, BenchPourDigestsTheFinalStateExactly) {
  const fs::path dir = TempDir("bench-digest");
  std::ostringstream bed;
  bed.precision(17);
  for (int k = 0; k < 50; ++k) {  // two loose layers of 5 mm spheres above the floor
    bed << 0.01 + 0.012 * (k % 5) + 0.001 * (k % 3) << ' ' << 0.01 + 0.012 * ((k / 5) % 5) << ' '
        << 0.006 + 0.011 * (k / 25) << '\n';
  }
  const fs::path file = WriteFile(dir / "bed.xyz", bed.str());
  auto digest = [&](int steps) {
    const Result r =
        RunCli("bench pour --initial " + file.string() + " --steps " + std::to_string(steps));
    EXPECT_EQ(r.status, 0) << r.output;
    const std::size_t at = r.output.find("state digest ");
    EXPECT_NE(at, std::string::npos) << r.output;
    return at == std::string::npos ? std::string() : r.output.substr(at + 13, 16);
  };
  const std::string first = digest(400);
  EXPECT_EQ(first.size(), 16u);
  EXPECT_EQ(digest(400), first);
  EXPECT_NE(digest(401), first);
}

}  // namespace
}  // namespace interlock
