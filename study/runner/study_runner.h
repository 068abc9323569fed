// RunStudy: executes a parsed study — single, sweep, optimize or calibrate — through its
// virtual test, with replicates, the evaluation cache and the HDF5 result store.
//
// Restart by replay (DESIGN.md, optimizers/): the search is deterministic given its seeds, so a
// resumed study runs it again from the start and every evaluation already in the store is
// answered from it (EvaluationRecord::Key: the point's bits and the replicate seeds) instead
// of being recomputed. A study killed at any moment and resumed thus finishes with the same
// results as an uninterrupted run.
//
// One evaluation = one design point run once per replicate seed. Replicate r uses
// base_seed + r at every point when common_random_numbers is on (differences between designs
// are then not blurred by packing noise), or a seed mixed with the point otherwise.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "optimizers/doe.h"
#include "study/config/study_spec.h"
#include "study/runner/study_design.h"  // ParametersAt
#include "study/store/result_store.h"

namespace interlock {

class TaskRunner;

struct RunnerOptions {
  std::string out_dir = "results";     // DIR: results.h5, results.journal, report/
  OpenMode mode = OpenMode::kCreate;   // kResume (--resume), kForce (--force)
  bool quiet = false;                  // no progress line
  std::FILE* progress = stderr;
  double progress_interval_s = 10.0;  // least time between two progress lines off a terminal
  TaskRunner* task_runner = nullptr;  // where runs happen; nullptr: in this process ...
  int jobs = 1;                       // ... with this many runs at a time (threads)
  // The evaluation cache's directory (study/store/evaluation_cache.h): replicate runs another
  // study already made are taken from it, and new successful ones stored. "" (the default): no
  // cache — the CLI fills it from --cache DIR or INTERLOCK_CACHE_DIR.
  std::string cache_dir;
};

struct StudyOutcome {
  std::int64_t evaluations = 0;  // evaluations the study used (computed + from the store)
  std::int64_t computed = 0;     // run in this session
  std::int64_t reused = 0;       // answered from the store
  // Replicates taken from the store for evaluations an earlier session left incomplete (the
  // evaluation itself counts as computed).
  std::int64_t replicates_reused = 0;
  // Replicates taken from the evaluation cache (RunnerOptions::cache_dir) instead of run.
  std::int64_t replicates_from_cache = 0;
  std::int64_t best_index = -1;  // store index of the best evaluation
  double best_value = 0.0;       // its objective (calibrate: the metric's value)
  // The metric best_value is of: the objective's or calibration's, else (a single study or a
  // sweep without an objective) the test's first metric.
  std::string metric;
  std::vector<double> best_point;
  std::string termination;       // how the search ended ("" for single and sweep)
  bool target_met = false;       // calibrate: the best evaluation is within tolerance
  std::string store_path;
  double wall_seconds = 0.0;
  double framework_seconds = 0.0;  // wall time outside the virtual tests (overhead)
};

// Everything that can be checked before a run: the test exists, design variables point into its
// parameters, the test accepts its parameters at the start point (its own Check()), the
// objective and constraint metrics are ones it reports. Throws ConfigError listing every issue.
void CheckBeforeRun(const StudySpec& spec);

// A point an optimize or calibrate study will run whatever its search does — the initial
// design's points (the same Latin hypercube as the run), the start point when there is no
// initial design, and the confirmation's references — with the test's pre-run estimates there
// (VirtualTest::Estimate: particle counts, cost) and why the pre-run constraints would skip it
// ("" when it runs; references always run: the constraints bind the search only).
// `interlock check` prints them, so that a study can be sized before it runs.
// Single runs and sweeps plan every point ("single", "sweep").
struct PlannedPoint {
  std::string phase;  // "single", "sweep", "design", "start" or "reference:NAME"
  std::vector<double> point;
  std::map<std::string, double> estimates;
  std::string skipped_because;
};
std::vector<PlannedPoint> PlannedPoints(const StudySpec& spec);

// A sweep's points: the full-factorial grid or the Latin hypercube its "sweep" section asks for.
optimizers::DesignPoints SweepPoints(const StudySpec& spec);

// Throws ConfigError for problems found before any evaluation (unknown test, parameters the
// test rejects, an objective metric the test does not report), StoreError for store problems.
StudyOutcome RunStudy(const StudySpec& spec, const std::string& config_text,
                      const RunnerOptions& options);

}  // namespace interlock
