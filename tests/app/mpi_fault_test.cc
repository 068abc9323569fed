// A study under mpirun whose worker rank stops (SIGSTOP) or hangs ends, within a bounded time,
// with exit status 1 and one line naming the rank, and `--resume` then completes it to the
// uninterrupted serial results; a healthy task longer than the silence timeout is not taken for
// a dead one (heartbeats). Real mpirun, real processes and signals; skipped without mpirun.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "study/store/journal.h"
#include "study/store/result_store.h"
#include "tests/support/cli_util.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr auto WriteFile = &test::WriteText;
constexpr auto ReadFile = &test::ReadText;
constexpr auto Essentials = &test::StoreEssentials;

fs::path TempDir(const std::string& name) { return test::FreshDir("mpi-fault-" + name); }

// `interlock ARGS` in this process's foreground; its exit status (-1 if it did not exit).
int RunCli(const std::string& args, std::string* output = nullptr) {
  const test::CliResult r = test::RunInterlock(args);
  if (output) *output = r.output;
  return r.status;
}

// The parent pid of `pid`, from /proc/PID/stat (-1 if gone).
pid_t ParentOf(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return -1;
  // "pid (comm) state ppid ...": comm may hold spaces and parentheses, so read after the last ')'.
  std::istringstream rest(line.substr(line.rfind(')') + 1));
  std::string state;
  pid_t parent = -1;
  rest >> state >> parent;
  return parent;
}

// Every process below `root` now.
std::vector<pid_t> Descendants(pid_t root) {
  std::vector<pid_t> all, found{root};
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") == std::string::npos) all.push_back(std::stoi(name));
  }
  for (bool grew = true; grew;) {
    grew = false;
    for (pid_t p : all) {
      if (std::find(found.begin(), found.end(), p) != found.end()) continue;
      if (std::find(found.begin(), found.end(), ParentOf(p)) == found.end()) continue;
      found.push_back(p);
      grew = true;
    }
  }
  found.erase(found.begin());
  return found;
}

// The process of MPI rank `rank` among `root`'s descendants (OpenMPI sets OMPI_COMM_WORLD_RANK
// in each rank's environment; mpirun itself has none), or -1.
pid_t RankProcess(pid_t root, int rank) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (pid_t p : Descendants(root)) {
    std::ifstream file("/proc/" + std::to_string(p) + "/environ");
    std::string variable;
    while (std::getline(file, variable, '\0')) {
      if (variable == wanted) return p;
    }
  }
  return -1;
}

// `mpirun --oversubscribe -np RANKS interlock ARGS...` in a child process of its own process
// group, stdout and stderr into files; ends it and every rank, stopped or not, when destroyed.
class MpiJob {
 public:
  MpiJob(int ranks, const std::vector<std::string>& args, const fs::path& log)
      : err_(log.string() + ".err") {
    std::vector<std::string> argv = {INTERLOCK_MPIEXEC, "--oversubscribe", "-np",
                                     std::to_string(ranks), INTERLOCK_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string out = log.string() + ".out";
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      if (!freopen(out.c_str(), "w", stdout) || !freopen(err_.c_str(), "w", stderr)) _exit(126);
      // OpenMPI refuses root without these (the test machines run as root).
      setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
      setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
      std::vector<char*> c;
      for (std::string& a : argv) c.push_back(a.data());
      c.push_back(nullptr);
      execv(c[0], c.data());
      _exit(127);
    }
    start_ = Clock::now();
  }
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  ~MpiJob() {
    // A stopped process ignores SIGTERM until continued; SIGKILL ends it either way.
    Remember();
    for (pid_t p : known_) {
      kill(p, SIGCONT);
      kill(p, SIGKILL);
    }
    if (pid_ > 0) {
      kill(-pid_, SIGKILL);
      if (!status_) waitpid(pid_, nullptr, 0);
    }
  }

  pid_t pid() const { return pid_; }
  std::string stderr_text() const { return ReadFile(err_); }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  // Notes the ranks now running, so that they are ended even once mpirun has gone.
  void Remember() {
    if (pid_ <= 0 || status_) return;
    for (pid_t p : Descendants(pid_)) {
      if (std::find(known_.begin(), known_.end(), p) == known_.end()) known_.push_back(p);
    }
  }

  // mpirun's exit status, waiting at most `seconds`; nullopt if it still runs then.
  std::optional<int> Wait(double seconds) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (!status_) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (Clock::now() >= deadline) break;
      Remember();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return status_;
  }

 private:
  std::string err_;
  pid_t pid_ = -1;
  Clock::time_point start_;
  std::optional<int> status_;
  std::vector<pid_t> known_;
};

// Evaluations and lone replicates in the study's journal so far (0 before it exists).
std::size_t JournaledRuns(const fs::path& out) {
  try {
    const JournalScan scan = ScanJournal((out / "results.journal").string());
    return static_cast<std::size_t>(
        std::count_if(scan.records.begin(), scan.records.end(), [](const JournalRecord& r) {
          return r.type == JournalRecordType::kEvaluation ||
                 r.type == JournalRecordType::kReplicate;
        }));
  } catch (const StoreError&) {
    return 0;
  }
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

#define REQUIRE_MPIRUN()                                                          \
  if (std::string(INTERLOCK_MPIEXEC).empty()) {                                   \
    GTEST_SKIP() << "MPI was not found at configure time (scripts/setup-deps)"; \
  }

// 40 runs of 0.15 s: two workers need 3 s for them, so with one stopped after the first few,
// the other still has runs to finish, and store, while the 3 s timeout runs out.
const char* kSweep = R"({
  "name": "fault-sweep", "kind": "sweep",
  "test": {"name": "analytic", "parameters": {"function": "rosenbrock", "delay_s": 0.15,
                                              "noise_std": 0.1}},
  "design": {"variables": [{"name": "x0", "lower": -2.0, "upper": 2.0},
                           {"name": "x1", "lower": -1.0, "upper": 3.0}]},
  "sweep": {"method": "latin_hypercube", "points": 40, "seed": 5},
  "replicates": {"count": 1, "base_seed": 7}
})";

TEST(MpiFault, AStoppedWorkerEndsTheJobAndResumeCompletesIt) {
  REQUIRE_MPIRUN();
  const fs::path dir = TempDir("stopped");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  std::string output;
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + (dir / "serial").string(),
                   &output),
            0)
      << output;
  const std::string expected = Essentials(dir / "serial");
  ASSERT_EQ(std::count(expected.begin(), expected.end(), '\n'), 40);

  const fs::path out = dir / "mpi";
  MpiJob job(3, {"run", config.string(), "--quiet", "--out", out.string(), "--worker-timeout", "3"},
             dir / "mpi");
  ASSERT_GT(job.pid(), 0);
  // Stop rank 1 once the study is under way (runs in the journal), mid-task or between tasks:
  // rank 0 counts it busy from the moment it sent it a task.
  const auto started = Clock::now();
  while (JournaledRuns(out) < 2 && Clock::now() - started < std::chrono::seconds(60) &&
         !job.Wait(0.0)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const pid_t worker = RankProcess(job.pid(), 1);
  ASSERT_GT(worker, 0) << "rank 1 not found under mpirun " << job.pid() << "\n"
                       << job.stderr_text();
  job.Remember();
  ASSERT_EQ(kill(worker, SIGSTOP), 0);
  const double stopped_at = job.seconds();
  const std::size_t journaled_at_stop = JournaledRuns(out);

  // Without the timeout rank 0 would wait for rank 1 forever: a bounded wait, then a failure.
  const std::optional<int> status = job.Wait(60.0);
  ASSERT_TRUE(status.has_value()) << "the job still runs 60 s after rank 1 was stopped\n"
                                  << job.stderr_text();
  const double ended_after = job.seconds() - stopped_at;
  const std::string err = job.stderr_text();
  EXPECT_EQ(*status, 1) << err;
  EXPECT_GE(ended_after, 2.5) << "ended before the 3 s timeout could have fired\n" << err;
  EXPECT_NE(err.find("rank 1 "), std::string::npos) << err;
  EXPECT_NE(err.find("sent nothing for"), std::string::npos) << err;
  EXPECT_NE(err.find("seed "), std::string::npos) << err;
  EXPECT_EQ(Count(err, "resume with --resume (serial or under mpirun)"), 1u) << err;
  // Rank 2 went on while rank 1 was silent, and what it finished was stored; rank 1's run
  // never finished, so the study is incomplete.
  const std::size_t journaled = JournaledRuns(out);
  EXPECT_GT(journaled, journaled_at_stop);
  EXPECT_LT(journaled, 40u);

  std::string resumed;
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --resume --out " + out.string(), &resumed),
            0)
      << resumed;
  EXPECT_EQ(Essentials(out), expected);
}

// A run longer than the silence timeout is alive as long as its worker sends heartbeats: the
// study completes, with the serial results.
TEST(MpiFault, AHealthyTaskLongerThanTheTimeoutIsNotTakenForDead) {
  REQUIRE_MPIRUN();
  const fs::path dir = TempDir("healthy");
  const fs::path config = WriteFile(dir / "single.json", R"({
    "name": "long-runs", "kind": "single",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [0.5, 1.0],
                                                "delay_s": 2.0, "noise_std": 0.1}},
    "replicates": {"count": 2, "base_seed": 3}
  })");
  std::string output;
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + (dir / "serial").string(),
                   &output),
            0)
      << output;
  const fs::path out = dir / "mpi";
  MpiJob job(3, {"run", config.string(), "--quiet", "--out", out.string(), "--worker-timeout", "1"},
             dir / "mpi");
  const std::optional<int> status = job.Wait(60.0);
  ASSERT_TRUE(status.has_value()) << job.stderr_text();
  EXPECT_EQ(*status, 0) << job.stderr_text();
  EXPECT_EQ(Essentials(out), Essentials(dir / "serial"));
}

// A task that outlives --task-deadline stops the study the same way, heartbeats or not: a run
// that is stuck, not its worker.
TEST(MpiFault, ATaskPastItsDeadlineEndsTheJob) {
  REQUIRE_MPIRUN();
  const fs::path dir = TempDir("deadline");
  const fs::path config = WriteFile(dir / "single.json", R"({
    "name": "too-long", "kind": "single",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [0.5, 1.0],
                                                "delay_s": 30.0}}
  })");
  const fs::path out = dir / "mpi";
  MpiJob job(2, {"run", config.string(), "--quiet", "--out", out.string(), "--task-deadline", "1"},
             dir / "mpi");
  const std::optional<int> status = job.Wait(25.0);
  ASSERT_TRUE(status.has_value()) << "the 30 s run was not stopped at its 1 s deadline\n"
                                  << job.stderr_text();
  const std::string err = job.stderr_text();
  EXPECT_EQ(*status, 1) << err;
  EXPECT_NE(err.find("rank 1 "), std::string::npos) << err;
  EXPECT_NE(err.find("--task-deadline 1 s"), std::string::npos) << err;
  EXPECT_EQ(Count(err, "resume with --resume (serial or under mpirun)"), 1u) << err;
}

}  // namespace
}  // namespace interlock
