// EvaluationCache: replicate outcomes shared across studies. A study that asks for a run
// another study already made — the same virtual test, the same resolved options, the same seed
// and thread count, the same results format — takes it from here instead of running it again
// (the references of every optimization, at 500 cycles, are the case this exists for).
//
// A directory of entries, one file per key: DIR/<SHA-256 of the key text>.json, holding the key
// text itself (so that a hash collision or a file from elsewhere is recognized, not used) and
// the outcome of a run that succeeded (failed runs are not cached: they are cheap to repeat
// and may be a transient failure). Entries are written atomically (temp file, fsync, rename,
// fsync of the directory), so a crash leaves either the whole entry or none.
//
// An entry that is there but cannot be used — truncated, not JSON, another key's text — is an
// EvaluationCacheError naming the file: the study stops (exit status 1) instead of recomputing
// quietly, since a damaged cache file hints at a disk problem, and never uses the entry.
// Delete the file (or the cache: `interlock cache clear`), or run with --no-cache.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/store/evaluation_record.h"

namespace interlock {

// The results format: part of every cache key. Bump it (one place, here) in the commit that
// changes numbers on purpose — a physics fix, another contact law, a changed default that the
// resolved options do not show — so that no run of the older physics is answered from the
// cache. Not the git revision: the cache would then be useless across commits, and most
// commits do not move a single number (the bench's state digests and the demo's metrics pin
// that).
inline constexpr int kResultsFormat = 1;

// What identifies one run.
struct EvaluationKey {
  std::string test;              // virtual test name
  std::string resolved_options;  // VirtualTest::ResolvedParameters as JSON text, defaults filled
  std::uint64_t seed = 0;
  int threads = 1;               // engine threads: results are bit-identical per thread count
};

// The key's canonical text: a JSON object with sorted keys and no whitespace, the options
// parsed and dumped again (numbers as their shortest round-trip text), so that the same
// options written in another order or spacing are the same key. Throws EvaluationCacheError
// when the options are not JSON.
std::string CanonicalKeyText(const EvaluationKey& key);

// A successful run's outcome, as the cache keeps it.
struct CachedOutcome {
  std::map<std::string, double> metrics;
  std::vector<TimeSeries> series;
  std::string message;
  double wall_seconds = 0.0;  // how long the run took when it was computed
};

// A cache entry that exists but cannot be used; what() names the file and what to do.
class EvaluationCacheError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EvaluationCache {
 public:
  // The directory need not exist yet (Store creates it).
  explicit EvaluationCache(std::string directory) : directory_(std::move(directory)) {}
  const std::string& directory() const { return directory_; }

  // DIR/<sha256 of key_text>.json
  std::string EntryPath(const std::string& key_text) const;

  // The outcome stored under `key_text`, or nullopt when there is no entry. Throws
  // EvaluationCacheError for an entry that is damaged or holds another key.
  std::optional<CachedOutcome> Find(const std::string& key_text) const;

  // Stores (replaces) the entry atomically. Throws StoreIoError when the file system refuses.
  void Store(const std::string& key_text, const CachedOutcome& outcome) const;

  // Removes every entry (and leftover temp file) from `directory`, then the directory itself if
  // that leaves it empty; other files are left alone, so that a mistyped --cache cannot empty
  // an unrelated folder. Returns the number of entries removed (0 when there is no directory).
  static std::size_t Clear(const std::string& directory);

 private:
  std::string directory_;
};

}  // namespace interlock
