// Evaluator: runs a study's evaluations — each design point once per replicate seed, through the
// task runner — stores them, and remembers the best. All evaluation of a study goes through
// here (study_runner.cc builds one for the screening and one for the confirmation).
//
// An evaluation already in the store (EvaluationRecord::Key: the point's bits and the replicate
// seeds) is answered from it, and a replicate an earlier session finished is taken from it, so
// that a resumed study replays its search without running anything twice.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "study/config/study_spec.h"
#include "study/runner/progress.h"
#include "study/runner/task_runner.h"
#include "study/store/evaluation_cache.h"
#include "study/store/result_store.h"
#include "study/virtual_test/interface.h"

namespace interlock {

// A failed evaluation (no replicate succeeded) is given this value, so that a search moves
// away from it without NLopt seeing NaN or infinity.
constexpr double kFailedPenalty = 1e100;

class Evaluator {
 public:
  Evaluator(const StudySpec& spec, TaskRunner& runner, ResultStore& store, std::string metric,
            bool maximize, Progress& progress);

  // Evaluates several points as one batch: their replicate runs go to the task runner
  // together (so that MPI ranks share them), and the records are stored in the order of
  // `points`, whatever order the runs finished in. Returns store indices.
  std::vector<std::int64_t> EvaluateBatch(const std::vector<std::vector<double>>& points,
                                          const std::string& phase) {
    return EvaluateBatch(points, std::vector<std::string>(points.size(), phase));
  }
  // The same, with a phase per point.
  std::vector<std::int64_t> EvaluateBatch(const std::vector<std::vector<double>>& points,
                                          const std::vector<std::string>& phases);

  const EvaluationRecord& Evaluate(const std::vector<double>& point, const std::string& phase);

  // The record of a point before it runs: labels and replicate seeds (common random numbers:
  // base_seed + r at every point; otherwise mixed with the point's bits).
  EvaluationRecord Prepare(const std::vector<double>& point, const std::string& phase) const;

  // The value a minimizer sees: the objective, negated for maximization, a penalty on failure.
  double MinimizedValue(const EvaluationRecord& r) const;

  // What a search sees at a point it was not run at (a constraint known before running broke):
  // the worst value seen so far, raised by the relative violation, so that the value is finite,
  // grows with the violation and never looks better than a design that ran. NLopt also gets
  // the constraint itself; this only keeps the objective's model from being fed a spike.
  double SkippedValue(double relative_violation) const;

  // Points for which `check` returns a reason are recorded as skipped instead of run.
  void set_prerun(std::function<std::string(const std::vector<double>&)> check) {
    prerun_ = std::move(check);
  }
  // Whether this evaluator's best is the store's best (the confirmation stage's references are
  // not candidates).
  void set_marks_store_best(bool marks) { marks_store_best_ = marks; }
  // Replicates are looked up in `cache` before they run, and a successful run is stored there
  // (evaluation_cache.h); nullptr (the default): no cache. Only the process that owns the store
  // calls this, so under MPI the worker ranks never touch the cache.
  void set_cache(const EvaluationCache* cache) { cache_ = cache; }
  const EvaluationCache* cache() const { return cache_; }
  // Replicates taken from the evaluation cache in this session.
  std::int64_t replicates_from_cache() const { return replicates_from_cache_; }
  // Evaluations counted by an earlier stage, for the progress line.
  void set_progress_offset(std::int64_t offset) { offset_ = offset; }

  // The mean of a metric over the succeeded replicates (NaN if none reported it).
  static double MetricMean(const EvaluationRecord& r, const std::string& metric);

  // Used by the calibrate kind: the best is the one closest to the target.
  void set_score(std::function<double(const EvaluationRecord&)> score) {
    score_ = std::move(score);
  }
  // Only evaluations for which `feasible` holds can be the best.
  void set_feasible(std::function<bool(const EvaluationRecord&)> feasible) {
    feasible_ = std::move(feasible);
  }

  std::int64_t best_index() const { return best_index_; }
  // The best evaluation so far, or nullptr. (An index, not a pointer: the store's records may
  // move as it grows.)
  const EvaluationRecord* best() const {
    return best_index_ < 0 ? nullptr
                           : &store_.evaluations().at(static_cast<std::size_t>(best_index_));
  }
  std::int64_t used() const { return used_; }
  // Evaluations finished: stored in this session or found in the store. (used_ counts a batch's
  // points as soon as the batch starts, so the progress line would show them done, and its
  // time left would shrink, while they still run.)
  std::int64_t finished() const { return computed_ + reused_; }
  std::int64_t computed() const { return computed_; }
  std::int64_t reused() const { return reused_; }
  // Replicates of evaluations left incomplete by an earlier session, taken from the store.
  std::int64_t replicates_reused() const { return replicates_reused_; }
  double test_seconds() const { return test_seconds_; }
  // "objective (evaluation N)" of the best, "" when there is none.
  std::string BestText() const;
  // "rut 9.544 mm": the objective's metric and a value of it in the unit people read (a length
  // in mm), for progress lines; the store keeps SI.
  std::string ObjectiveText(double value) const;
  // The same of a value as the search minimizes it (negated for a maximized objective).
  std::string MinimizedValueText(double minimized) const {
    return ObjectiveText(maximize_ ? -minimized : minimized);
  }

 private:
  void Consider(const EvaluationRecord& r);
  // The evaluation cache's key text of one replicate run (CanonicalKeyText), or "" when the run
  // is not cached: no cache, or a test that cannot state its resolved options.
  std::string CacheKeyText(const std::string& resolved_parameters, std::uint64_t seed) const;
  // BestText() and, once some replicate came from the evaluation cache, how many did.
  std::string ProgressText() const;
  // The test's options at these parameters, defaults filled in, as the record keeps them
  // (EvaluationRecord::resolved_parameters); "" when the test cannot say.
  std::string ResolvedParametersText(const nlohmann::json& parameters) const;
  // Puts a batch's runs in the order they should start: the longest first, by the test's
  // `estimated_cost` (VirtualTest::Estimate; a stable order where it gives none), so that the
  // batch ends on its short runs and the jobs or ranks finish together (the longest-processing-
  // time rule). Outcomes are matched to their records through `slot_of_task`, reordered with
  // the tasks, so the results do not depend on the order.
  void OrderLongestFirst(std::vector<ReplicateTask>& tasks,
                         std::vector<std::pair<std::size_t, std::size_t>>& slot_of_task) const;

  const StudySpec& spec_;
  TaskRunner& runner_;
  ResultStore& store_;
  std::string metric_;
  bool maximize_;
  Progress& progress_;
  std::unique_ptr<VirtualTest> test_;  // for its estimates; null for an unknown test name
  std::function<double(const EvaluationRecord&)> score_;
  std::function<bool(const EvaluationRecord&)> feasible_;
  std::function<std::string(const std::vector<double>&)> prerun_;
  double worst_ = 0.0;  // the largest minimized value among the evaluations that ran
  bool have_worst_ = false;
  std::int64_t offset_ = 0;
  bool marks_store_best_ = true;
  double best_score_ = 0.0;
  std::int64_t best_index_ = -1;
  std::int64_t used_ = 0, computed_ = 0, reused_ = 0;  // used_ = computed_ + reused_
  std::int64_t replicates_reused_ = 0;
  std::int64_t replicates_from_cache_ = 0;
  const EvaluationCache* cache_ = nullptr;
  std::set<std::string> seen_;  // keys of the points used in this session
  double test_seconds_ = 0.0;
};

}  // namespace interlock
