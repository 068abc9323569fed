// The evaluation cache on the command line: --cache DIR / --no-cache on `run` and `demo`, and
// `interlock cache clear`.
//
// The cache is off unless asked for: by --cache DIR, or by the environment variable
// INTERLOCK_CACHE_DIR (a user sets it once, e.g. to the conventional place
// $XDG_CACHE_HOME/interlock/evaluations, see DefaultCacheDirectory). Off by default because a
// run should not write outside its --out folder unasked — a CI job or a test suite must not
// fill or read the home directory, and a run's numbers must not depend on what some earlier
// run left there. --no-cache turns it off whatever the environment says.
#include <fmt/format.h>

#include <cstdlib>
#include <string>

#include "app/commands.h"
#include "study/store/evaluation_cache.h"
#include "study/store/result_store.h"

namespace interlock::cli {

void AddCacheFlags(CLI::App* command, CacheArgs& args) {
  CLI::Option* dir = command->add_option(
      "--cache", args.dir,
      "Evaluation cache directory: replicate runs another study already made (same test, "
      "resolved options, seed, threads and results format) are taken from it, new successful "
      "ones stored (default: $INTERLOCK_CACHE_DIR; unset: no cache)");
  command->add_flag("--no-cache", args.off, "Run everything, and store nothing in the cache")
      ->excludes(dir);
}

std::string CacheDirectory(const CacheArgs& args) {
  if (args.off) return "";
  if (!args.dir.empty()) return args.dir;
  const char* env = std::getenv("INTERLOCK_CACHE_DIR");
  return env ? std::string(env) : std::string();
}

std::string DefaultCacheDirectory() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    return std::string(xdg) + "/interlock/evaluations";
  }
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.cache/interlock/evaluations";
}

namespace {

void Clear(const std::string& given) {
  const std::string dir = given.empty() ? CacheDirectory({}) : given;
  if (dir.empty()) {
    fmt::print(stderr,
               "error: no evaluation cache named: give --cache DIR or set INTERLOCK_CACHE_DIR "
               "(the conventional place is {})\n",
               DefaultCacheDirectory());
    throw ExitCode{kExitBadInput};
  }
  try {
    const std::size_t removed = EvaluationCache::Clear(dir);
    fmt::print("{}: removed {} cached evaluation(s)\n", dir, removed);
  } catch (const StoreError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    throw ExitCode{kExitRunFailed};
  }
}

}  // namespace

void AddCacheCommand(CLI::App& app) {
  CLI::App* cache = app.add_subcommand("cache", "Manage the evaluation cache");
  cache->require_subcommand(1);
  auto dir = std::make_shared<std::string>();
  CLI::App* clear = cache->add_subcommand(
      "clear", "Remove every cached evaluation (only the cache's own files) from the cache");
  clear->add_option("--cache", *dir, "Cache directory (default: $INTERLOCK_CACHE_DIR)");
  clear->callback([dir] { Clear(*dir); });
}

}  // namespace interlock::cli
