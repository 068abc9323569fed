// Helpers for tests that run the real `interlock` executable (INTERLOCK_CLI) as a user would:
// its exit status and everything it printed, a fresh folder per test and process, and a
// store's results in a form two runs can be compared by.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "study/store/result_store.h"

namespace interlock::test {

struct CliResult {
  int status = -1;     // the exit status; -1 when the process did not exit (a signal)
  std::string output;  // stdout and stderr together
};

// Runs `interlock ARGS` through the shell (ARGS is shell text: quote paths with spaces).
inline CliResult RunInterlock(const std::string& args) {
  const std::string command = std::string(INTERLOCK_CLI) + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// `interlock run CONFIG --quiet --out OUT` in a child process; its pid (-1 if fork failed).
inline pid_t StartStudy(const std::filesystem::path& config, const std::filesystem::path& out) {
  const pid_t child = fork();
  if (child == 0) {
    const std::string out_s = out.string(), config_s = config.string();
    execl(INTERLOCK_CLI, INTERLOCK_CLI, "run", config_s.c_str(), "--quiet", "--out",
          out_s.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return child;
}

// SIGKILL and reap; false if the child had already exited on its own.
inline bool KillStudy(pid_t child) {
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  return WIFSIGNALED(status);
}

// TMP/interlock-cli-NAME-PID, new and empty.
inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("interlock-cli-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

// A sweep of 40 points x 2 replicates of 20 ms each (about 2 s): long enough to be stopped in
// the middle, short enough to run again whole.
inline constexpr const char* kSlowSweepStudy = R"({
  "name": "slow-sweep", "kind": "sweep",
  "test": {"name": "analytic", "parameters": {"function": "rosenbrock", "delay_s": 0.02,
                                              "noise_std": 0.1}},
  "design": {"variables": [{"name": "x0", "lower": -2.0, "upper": 2.0},
                           {"name": "x1", "lower": -1.0, "upper": 3.0}]},
  "sweep": {"method": "latin_hypercube", "points": 40, "seed": 3},
  "replicates": {"count": 2, "base_seed": 11}
})";

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Index, phase, point, objective and spread of every evaluation in DIR/results.h5, exactly
// (not the wall times): what two runs of one study must share bit for bit.
inline std::string StoreEssentials(const std::filesystem::path& dir) {
  const auto store = ResultStore::OpenReadOnly((dir / "results.h5").string());
  std::ostringstream out;
  out.precision(17);
  for (const auto& e : store->evaluations()) {
    out << e.index << ' ' << e.phase;
    for (double x : e.point) out << ' ' << x;
    out << ' ' << e.objective << ' ' << e.std_dev << '\n';
  }
  return out.str();
}

}  // namespace interlock::test
