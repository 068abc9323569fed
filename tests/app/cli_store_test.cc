// The `interlock` executable and its store under trouble: a journal cut short, a config edited
// only in whitespace or key order (or really changed), a full disk and a read-only file system
// (real tmpfs mounts, when the test may mount), SIGTERM and SIGINT mid-run, h5repack, and
// `interlock demo --out` over another study's store.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "study/store/result_store.h"
#include "tests/support/cli_util.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;
constexpr auto RunCli = &test::RunInterlock;
constexpr auto WriteFile = &test::WriteText;
constexpr auto ReadFile = &test::ReadText;
constexpr auto Essentials = &test::StoreEssentials;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("interlock-clistore-" + name + "-" + std::to_string(::getpid()));
  ::umount2(dir.c_str(), MNT_DETACH);  // a mount left by an aborted earlier run
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A tmpfs of `size` (e.g. "200k") at DIR; false if this process may not mount (not root, or in
// a container without the capability).
bool MountTmpfs(const fs::path& dir, const std::string& size) {
  return ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
}

class Unmount {
 public:
  explicit Unmount(fs::path dir) : dir_(std::move(dir)) {}
  ~Unmount() { ::umount2(dir_.c_str(), MNT_DETACH); }

 private:
  fs::path dir_;
};

const char* kSweep = test::kSlowSweepStudy;

// The same study, reformatted: other whitespace, other key order.
const char* kSweepReformatted = R"({"replicates": {"base_seed": 11, "count": 2},
"sweep": {"seed": 3, "points": 40, "method": "latin_hypercube"},
    "name": "slow-sweep", "kind": "sweep",
"design": {"variables": [{"lower": -2.0, "name": "x0", "upper": 2.0},
                         {"upper": 3.0, "lower": -1.0, "name": "x1"}]},
"test": {"parameters": {"noise_std": 0.1, "delay_s": 0.02, "function": "rosenbrock"},
         "name": "analytic"}})";

// No raw library text reaches the user.
void ExpectNoRawHdf5(const std::string& output) {
  EXPECT_EQ(output.find("HDF5-DIAG"), std::string::npos) << output;
  EXPECT_EQ(output.find("errno ="), std::string::npos) << output;
  EXPECT_EQ(output.find("bytes actually written"), std::string::npos) << output;
  EXPECT_EQ(output.find("#000"), std::string::npos) << output;
}

TEST(CliStore, AJournalCutShortDoesNotRollBackTheCompleteResultsH5) {
  const fs::path dir = TempDir("short-journal");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  const fs::path out = dir / "out";
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + out.string()).status, 0);
  const std::string expected = Essentials(out);
  const std::string journal = ReadFile(out / "results.journal");
  for (const std::size_t cut : {journal.size() / 7, std::size_t{30}}) {
    SCOPED_TRACE(cut);
    fs::resize_file(out / "results.journal", cut);
    const Result report = RunCli("report " + out.string());
    EXPECT_EQ(report.status, 0) << report.output;
    EXPECT_NE(report.output.find("note: "), std::string::npos) << report.output;
    EXPECT_NE(report.output.find("40 evaluations"), std::string::npos) << report.output;
    EXPECT_NE(ReadFile(out / "report" / "evaluations.csv").find("\n39,"), std::string::npos);
    const Result resumed =
        RunCli("run " + config.string() + " --resume --out " + out.string());
    EXPECT_EQ(resumed.status, 0) << resumed.output;
    EXPECT_NE(resumed.output.find("rebuilt it from"), std::string::npos) << resumed.output;
    EXPECT_NE(resumed.output.find("(0 computed, 40 from the store)"), std::string::npos)
        << resumed.output;
    EXPECT_EQ(Essentials(out), expected);
    // The rebuilt journal holds the whole history on its own.
    const fs::path alone = dir / "journal-alone";
    fs::remove_all(alone);
    fs::create_directories(alone);
    fs::copy_file(out / "results.journal", alone / "results.journal");
    EXPECT_EQ(ResultStore::OpenReadOnly(alone.string())->evaluations().size(), 40u);
  }
}

TEST(CliStore, WhitespaceAndKeyOrderDoNotBlockResumeAndARealChangeIsNamed) {
  const fs::path dir = TempDir("config-identity");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  const fs::path out = dir / "out";
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + out.string()).status, 0);
  const fs::path reformatted = WriteFile(dir / "reformatted.json", kSweepReformatted);
  const Result same = RunCli("run " + reformatted.string() + " --resume --out " + out.string());
  EXPECT_EQ(same.status, 0) << same.output;
  EXPECT_NE(same.output.find("(0 computed, 40 from the store)"), std::string::npos)
      << same.output;

  std::string changed_text = kSweep;
  changed_text.replace(changed_text.find("\"points\": 40"), 12, "\"points\": 41");
  const fs::path changed = WriteFile(dir / "changed.json", changed_text);
  const Result refused = RunCli("run " + changed.string() + " --resume --out " + out.string());
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("/sweep/points: 40 -> 41"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--force to discard"), std::string::npos) << refused.output;
}

TEST(CliStore, AFullDiskIsExitOneWithOneClearLine) {
  const fs::path dir = TempDir("full");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  const fs::path disk = dir / "disk";
  fs::create_directories(disk);
  if (!MountTmpfs(disk, "200k")) GTEST_SKIP() << "cannot mount a tmpfs here";
  const Unmount unmount(disk);
  // Full at the start (the first results.h5 cannot be written), then full in the middle of the
  // run (a journal record cannot be appended).
  for (const std::size_t free_bytes : {std::size_t{4096}, std::size_t{48 * 1024}}) {
    SCOPED_TRACE(free_bytes);
    fs::remove_all(disk / "out");
    fs::remove(disk / "filler");
    WriteFile(disk / "filler", std::string(200 * 1024 - free_bytes, 'x'));
    const Result r = RunCli("run " + config.string() + " --quiet --out " + (disk / "out").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find((disk / "out").string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("free space"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    ExpectNoRawHdf5(r.output);
    EXPECT_FALSE(fs::exists(disk / "out" / "results.h5.tmp"));
  }
}

TEST(CliStore, ResumeOnAReadOnlyFileSystemIsExitOneNamingIt) {
  const fs::path dir = TempDir("readonly");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  const fs::path disk = dir / "disk";
  fs::create_directories(disk);
  if (!MountTmpfs(disk, "4m")) GTEST_SKIP() << "cannot mount a tmpfs here";
  const Unmount unmount(disk);
  const fs::path out = disk / "out";
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + out.string()).status, 0);
  ASSERT_EQ(::mount("tmpfs", disk.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr), 0);
  const Result r = RunCli("run " + config.string() + " --quiet --resume --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("Read-only file system"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((out / "results.journal").string()), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("cannot remove"), std::string::npos) << r.output;
  ExpectNoRawHdf5(r.output);
  // An existing store without --resume is still the user's input: exit 2.
  EXPECT_EQ(RunCli("run " + config.string() + " --quiet --out " + out.string()).status, 2);
}

// `interlock run CONFIG --quiet --out OUT`, stderr to ERR; its pid.
pid_t StartStudy(const fs::path& config, const fs::path& out, const fs::path& err) {
  const pid_t child = fork();
  if (child == 0) {
    std::freopen(err.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    execl(INTERLOCK_CLI, INTERLOCK_CLI, "run", config.c_str(), "--quiet", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return child;
}

bool AnyTemporaryFile(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".tmp") return true;
  }
  return false;
}

TEST(CliStore, SigtermAndSigintStopCleanlyAndTheStudyResumesBitIdentical) {
  const fs::path dir = TempDir("signals");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + (dir / "whole").string()).status,
            0);
  const std::string expected = Essentials(dir / "whole");
  struct Case {
    int signal_number;
    int status;
    const char* name;
  };
  for (const Case c : {Case{SIGTERM, 143, "SIGTERM"}, Case{SIGINT, 130, "SIGINT"}}) {
    for (const double delay_s : {0.4, 1.0}) {
      SCOPED_TRACE(std::string(c.name) + " after " + std::to_string(delay_s) + " s");
      const fs::path out = dir / (std::string(c.name) + std::to_string(int(delay_s * 10)));
      const fs::path err = dir / (out.filename().string() + ".err");
      const pid_t child = StartStudy(config, out, err);
      ASSERT_GT(child, 0);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
      ::kill(child, c.signal_number);
      int status = 0;
      ::waitpid(child, &status, 0);
      ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
      EXPECT_EQ(WEXITSTATUS(status), c.status);
      const std::string message = ReadFile(err);
      EXPECT_NE(message.find(std::string("interlock: stopped by ") + c.name), std::string::npos)
          << message;
      EXPECT_NE(message.find("what finished is stored in " + out.string()), std::string::npos)
          << message;
      EXPECT_NE(message.find("--resume"), std::string::npos) << message;
      EXPECT_FALSE(AnyTemporaryFile(out));
      const auto stopped = ResultStore::OpenReadOnly(out.string());
      EXPECT_LT(stopped->evaluations().size(), 40u) << "the study finished before the signal";
      const Result resumed =
          RunCli("run " + config.string() + " --quiet --resume --out " + out.string());
      ASSERT_EQ(resumed.status, 0) << resumed.output;
      EXPECT_EQ(Essentials(out), expected);
    }
  }
}

// h5repack keeps the 512-byte user block and with it a seal that no longer matches the file:
// Interlock refuses the repacked file and says how to make it readable; the documented
// procedure (docs/results-layout.md) then gives the same evaluations.
TEST(CliStore, H5repackedStoreIsRefusedAndTheDocumentedProcedureMakesItReadable) {
  if (std::system("h5repack --version >/dev/null 2>&1") != 0 ||
      std::system("h5jam -h >/dev/null 2>&1; command -v h5jam >/dev/null") != 0) {
    GTEST_SKIP() << "h5repack/h5jam not installed";
  }
  const fs::path dir = TempDir("h5repack");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  const fs::path out = dir / "out";
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + out.string()).status, 0);
  const std::string expected = Essentials(out);
  fs::create_directories(dir / "repacked");
  const fs::path repacked = dir / "repacked" / "results.h5";
  ASSERT_EQ(std::system(("h5repack " + (out / "results.h5").string() + " " + repacked.string())
                            .c_str()),
            0);
  const Result refused = RunCli("report " + repacked.string());
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("h5repack"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("docs/results-layout.md"), std::string::npos) << refused.output;
  // The procedure: a blank user block in place of the stale seal.
  const std::string procedure = "cd " + (dir / "repacked").string() +
                                " && head -c 512 /dev/zero > blank.ub && h5jam -i results.h5 "
                                "-u blank.ub --clobber -o unsealed.h5 && mv unsealed.h5 results.h5";
  ASSERT_EQ(std::system(procedure.c_str()), 0) << procedure;
  const Result read = RunCli("report " + repacked.string());
  EXPECT_EQ(read.status, 0) << read.output;
  EXPECT_EQ(Essentials(dir / "repacked"), expected);
  // And a study resumes from it (its journal rebuilt from the repacked file).
  const Result resumed = RunCli("run " + config.string() + " --quiet --resume --out " +
                                (dir / "repacked").string());
  EXPECT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(Essentials(dir / "repacked"), expected);
}

TEST(CliStore, DemoRefusesToReplaceAnotherStudysStore) {
  const fs::path dir = TempDir("demo");
  const fs::path config = WriteFile(dir / "sweep.json", kSweep);
  const fs::path out = dir / "out";
  ASSERT_EQ(RunCli("run " + config.string() + " --quiet --out " + out.string()).status, 0);
  const std::string before = Essentials(out);
  const Result r = RunCli("demo --quiet --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("holds another study's results"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_EQ(Essentials(out), before);
  EXPECT_EQ(RunCli("demo --quiet --resume --force --out " + out.string()).status, 2);
  // --resume of another study's store is refused as `run --resume` refuses it.
  const Result resume = RunCli("demo --quiet --resume --out " + out.string());
  EXPECT_EQ(resume.status, 2) << resume.output;
  EXPECT_NE(resume.output.find("holds another study's results"), std::string::npos)
      << resume.output;
  EXPECT_EQ(Essentials(out), before);
}

}  // namespace
}  // namespace interlock
