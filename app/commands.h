// The `interlock` executable's subcommands. Each Add*Command registers its options on the
// CLI11 app and a callback that returns through ExitCode.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace interlock {
class MpiSession;
}

namespace interlock::cli {

// Exit statuses: 0 success, 1 a run failed (numerical anomaly, I/O; for a study: every
// evaluation failed, or a calibration missed its target), 2 bad input.
constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

// Thrown by a command's callback to end the program with a status.
struct ExitCode {
  int status;
};

// --cache DIR / --no-cache of the commands that run studies (app/cache_command.cc).
struct CacheArgs {
  std::string dir;   // --cache DIR
  bool off = false;  // --no-cache
};
void AddCacheFlags(CLI::App* command, CacheArgs& args);
// The cache directory a run uses: --cache, else $INTERLOCK_CACHE_DIR; "" (no cache) when
// neither is given or --no-cache is.
std::string CacheDirectory(const CacheArgs& args);
// $XDG_CACHE_HOME/interlock/evaluations, else ~/.cache/interlock/evaluations: where the docs
// suggest INTERLOCK_CACHE_DIR point; never used unasked.
std::string DefaultCacheDirectory();
// cache clear [--cache DIR]
void AddCacheCommand(CLI::App& app);

void AddBenchCommand(CLI::App& app);
// describe: the virtual tests, their options and metrics, their parameters' JSON Schema.
void AddDescribeCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddMorphologyCommand(CLI::App& app);
// run, check, report; `run` spreads its runs over the MPI session's ranks when it has several.
void AddStudyCommands(CLI::App& app, MpiSession* mpi);

}  // namespace interlock::cli
