#include "study/runner/evaluator.h"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <utility>

#include "study/protocols/registry.h"
#include "study/runner/study_design.h"
#include "study/virtual_test/option_set.h"

namespace interlock {
namespace {

// SplitMix64: mixes a point's bits into a seed when common random numbers are off.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

Evaluator::Evaluator(const StudySpec& spec, TaskRunner& runner, ResultStore& store,
                     std::string metric, bool maximize, Progress& progress)
    : spec_(spec),
      runner_(runner),
      store_(store),
      metric_(std::move(metric)),
      maximize_(maximize),
      progress_(progress),
      test_(MakeVirtualTest(spec.test.name)) {}

std::vector<std::int64_t> Evaluator::EvaluateBatch(const std::vector<std::vector<double>>& points,
                                                   const std::vector<std::string>& phases) {
  std::vector<std::int64_t> indices(points.size(), -1);
  std::vector<EvaluationRecord> pending;  // records still to run, in order
  std::vector<std::string> pending_key;   // their keys
  std::vector<std::size_t> pending_slot;  // their position in `points`
  std::vector<std::size_t> awaiting;      // their replicates still running
  std::vector<double> earlier_wall;       // wall time of their replicates taken from the store
  std::vector<ReplicateTask> tasks;
  std::map<std::string, std::size_t> pending_by_key;         // a point repeated within the batch
  std::vector<std::pair<std::size_t, std::size_t>> repeats;  // (slot, pending index)
  std::vector<std::pair<std::size_t, std::size_t>> slot_of_task;  // (pending index, replicate)
  // Evaluation cache: the key text of each pending replicate ("" when not cached), and the
  // replicates answered from the cache, delivered like a finished run before the others start.
  std::vector<std::vector<std::string>> cache_key;
  struct CacheHit {
    std::size_t k, r;
    TestOutcome outcome;
  };
  std::vector<CacheHit> cache_hits;
  for (std::size_t p = 0; p < points.size(); ++p) {
    EvaluationRecord record = Prepare(points[p], phases[p]);
    const std::string key = record.Key();
    // Counted once per distinct point: a search revisiting a point, or a constraint read at
    // the point its objective just ran, is not another evaluation.
    const bool first_sight = seen_.insert(key).second;
    if (first_sight) ++used_;
    if (const EvaluationRecord* stored = store_.Find(key)) {
      if (first_sight) ++reused_;
      indices[p] = stored->index;
      Consider(*stored);
      continue;
    }
    if (const auto it = pending_by_key.find(key); it != pending_by_key.end()) {
      repeats.emplace_back(p, it->second);
      continue;
    }
    const nlohmann::json parameters = ParametersAt(spec_, points[p]);
    record.resolved_parameters = ResolvedParametersText(parameters);
    if (prerun_) {
      // A constraint known before running (a particle budget) that this point breaks: the
      // point is recorded, not simulated.
      if (const std::string why = prerun_(points[p]); !why.empty()) {
        record.status = EvaluationStatus::kSkipped;
        record.objective = std::numeric_limits<double>::quiet_NaN();
        record.message = "not run: " + why;
        for (ReplicateResult& rep : record.replicates) {
          rep.status = EvaluationStatus::kSkipped;
          rep.message = record.message;
        }
        ++computed_;
        const EvaluationRecord& stored = store_.Append(std::move(record));
        indices[p] = stored.index;
        progress_.Update(offset_ + finished(), ProgressText());
        continue;
      }
    }
    std::size_t running = 0;
    double reused_wall = 0.0;
    std::vector<std::string> keys(record.replicates.size());
    for (std::size_t r = 0; r < record.replicates.size(); ++r) {
      // A replicate that finished in an earlier session of a study stopped before this
      // evaluation was complete is taken from the store, not run again.
      if (const ReplicateResult* done = store_.FindReplicate(key, r)) {
        record.replicates[r] = *done;
        reused_wall += done->wall_seconds;
        ++replicates_reused_;
        continue;
      }
      keys[r] = CacheKeyText(record.resolved_parameters, record.replicates[r].seed);
      if (!keys[r].empty()) {
        // Another study (or an earlier one) ran exactly this: take its outcome. A damaged
        // entry throws EvaluationCacheError and stops the study (evaluation_cache.h).
        if (std::optional<CachedOutcome> hit = cache_->Find(keys[r])) {
          TestOutcome outcome;
          outcome.status = EvaluationStatus::kOk;
          outcome.metrics = std::move(hit->metrics);
          outcome.series = std::move(hit->series);
          // Nothing ran here: no test time; what the run took is in the message.
          outcome.wall_seconds = 0.0;
          outcome.message = fmt::format("from the evaluation cache (computed in {:.3g} s){}",
                                        hit->wall_seconds,
                                        hit->message.empty() ? "" : "; " + hit->message);
          cache_hits.push_back({pending.size(), r, std::move(outcome)});
          ++running;
          continue;
        }
      }
      tasks.push_back({spec_.test.name, parameters, record.replicates[r].seed});
      slot_of_task.emplace_back(pending.size(), r);
      ++running;
    }
    pending_by_key[key] = pending.size();
    cache_key.push_back(std::move(keys));
    pending.push_back(std::move(record));
    pending_key.push_back(key);
    pending_slot.push_back(p);
    awaiting.push_back(running);
    earlier_wall.push_back(reused_wall);
  }
  // Each record is stored as soon as its replicates are in and every record before it in
  // the batch is stored: finished work reaches the journal while the rest still runs, and the
  // store's order is the points' order, whatever order the runs finished in. A replicate
  // that finishes while its record must still wait is journaled on its own at once
  // (AppendReplicate), so that stopping the study loses no finished run.
  std::vector<std::int64_t> pending_index(pending.size(), -1);
  std::size_t stored_count = 0;
  auto store_record = [&](std::size_t k) {
    EvaluationRecord& record = pending[k];
    double wall = 0.0;
    for (const ReplicateResult& rep : record.replicates) wall += rep.wall_seconds;
    // This session's test time leaves out the replicates an earlier session ran.
    test_seconds_ += runner_.workers() > 1 ? 0.0 : wall - earlier_wall[k];
    SummarizeReplicates(record);
    record.wall_seconds = wall;
    ++computed_;
    const EvaluationRecord& stored = store_.Append(std::move(record));
    pending_index[k] = stored.index;
    indices[pending_slot[k]] = stored.index;
    Consider(store_.evaluations().at(static_cast<std::size_t>(stored.index)));
    progress_.Update(offset_ + finished(), ProgressText());
  };
  auto deliver = [&](std::size_t k, std::size_t r, const TestOutcome& outcome, bool cached) {
    ReplicateResult& rep = pending[k].replicates[r];
    if (cached) ++replicates_from_cache_;
    rep.wall_seconds = outcome.wall_seconds;
    rep.status = outcome.status;
    rep.message = outcome.message;
    rep.metrics = outcome.metrics;
    rep.series = outcome.series;
    const auto it = rep.metrics.find(metric_);
    if (rep.status == EvaluationStatus::kOk && it == rep.metrics.end()) {
      rep.status = EvaluationStatus::kFailed;
      rep.message = "the test did not report metric '" + metric_ + "'";
    }
    if (rep.status == EvaluationStatus::kOk) rep.value = it->second;
    --awaiting[k];
    if (awaiting[k] > 0 || k != stored_count) store_.AppendReplicate({pending_key[k], r, rep});
    while (stored_count < pending.size() && awaiting[stored_count] == 0)
      store_record(stored_count++);
    // After the store has it (a cache that cannot be written stops the study, and then the run
    // is not lost). The outcome as the test gave it: the metric check above is the study's.
    if (!cached && outcome.status == EvaluationStatus::kOk && !cache_key[k][r].empty()) {
      cache_->Store(cache_key[k][r],
                    {outcome.metrics, outcome.series, outcome.message, outcome.wall_seconds});
    }
  };
  auto on_done = [&](std::size_t task, const TestOutcome& outcome) {
    const auto [k, r] = slot_of_task.at(task);
    deliver(k, r, outcome, false);
  };
  for (const CacheHit& hit : cache_hits) deliver(hit.k, hit.r, hit.outcome, true);
  // Records whose replicates all came from the store.
  while (stored_count < pending.size() && awaiting[stored_count] == 0) store_record(stored_count++);
  OrderLongestFirst(tasks, slot_of_task);
  const auto start = std::chrono::steady_clock::now();
  runner_.Run(tasks, on_done);
  const double batch_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Under MPI the runs happen elsewhere: count their batch's wall time as test time.
  if (runner_.workers() > 1) test_seconds_ += batch_seconds;
  for (const auto& [slot, k] : repeats) indices[slot] = pending_index[k];
  if (pending.empty()) progress_.Update(offset_ + finished(), ProgressText());
  return indices;
}

std::string Evaluator::CacheKeyText(const std::string& resolved_parameters,
                                    std::uint64_t seed) const {
  if (!cache_ || resolved_parameters.empty()) return "";
  nlohmann::json options = nlohmann::json::parse(resolved_parameters, nullptr, false);
  // Options that never change a figure (a study's own specimen directory, progress lines) are
  // not part of what identifies a run: two studies share it whatever their directories.
  if (const OptionSetBase* declared = test_ ? test_->option_set() : nullptr;
      declared && !options.is_discarded()) {
    options = declared->WithoutNonResultOptions(options);
  }
  EvaluationKey key{spec_.test.name, options.is_discarded() ? resolved_parameters : options.dump(),
                    seed, 0};
  // The engine's rule (WorldOptions::threads): a positive "threads" option is the count, 0 or
  // none is omp_get_max_threads() of the process that runs it — the same as this one's, for a
  // local run and for mpirun ranks started with the same environment.
  if (options.is_object() && options.contains("threads") &&
      options["threads"].is_number_integer()) {
    key.threads = options["threads"].get<int>();
  }
  if (key.threads <= 0) key.threads = omp_get_max_threads();
  return CanonicalKeyText(key);
}

std::string Evaluator::ProgressText() const {
  if (replicates_from_cache_ == 0) return BestText();
  const std::string best = BestText();
  return fmt::format("{}{} replicate(s) from cache", best.empty() ? "" : best + "; ",
                     replicates_from_cache_);
}

std::string Evaluator::ResolvedParametersText(const nlohmann::json& parameters) const {
  if (!test_) return "";
  try {
    return test_->ResolvedParameters(parameters).dump();
  } catch (const std::exception&) {
    return "";  // a test that cannot say: the record keeps no options, and its runs say why
  }
}

void Evaluator::OrderLongestFirst(
    std::vector<ReplicateTask>& tasks,
    std::vector<std::pair<std::size_t, std::size_t>>& slot_of_task) const {
  if (!test_ || tasks.size() < 2) return;
  std::vector<double> cost(tasks.size(), 0.0);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    // The replicates of one point share their parameters, and so their estimate.
    if (k > 0 && slot_of_task[k].first == slot_of_task[k - 1].first) {
      cost[k] = cost[k - 1];
      continue;
    }
    const std::map<std::string, double> estimate = test_->Estimate(tasks[k].parameters);
    const auto it = estimate.find("estimated_cost");
    if (it != estimate.end() && std::isfinite(it->second)) cost[k] = it->second;
  }
  std::vector<std::size_t> order(tasks.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<ReplicateTask> sorted_tasks;
  std::vector<std::pair<std::size_t, std::size_t>> sorted_slots;
  for (std::size_t k : order) {
    sorted_tasks.push_back(std::move(tasks[k]));
    sorted_slots.push_back(slot_of_task[k]);
  }
  tasks = std::move(sorted_tasks);
  slot_of_task = std::move(sorted_slots);
}

const EvaluationRecord& Evaluator::Evaluate(const std::vector<double>& point,
                                            const std::string& phase) {
  const std::int64_t index = EvaluateBatch({point}, phase).front();
  return store_.evaluations().at(static_cast<std::size_t>(index));
}

EvaluationRecord Evaluator::Prepare(const std::vector<double>& point,
                                    const std::string& phase) const {
  EvaluationRecord record;
  record.phase = phase;
  record.point = point;
  for (std::size_t i = 0; i < spec_.design.variables.size(); ++i) {
    const VariableSpec& v = spec_.design.variables[i];
    if (v.kind == VariableKind::kCategorical) {
      const auto& c = v.choices.at(static_cast<std::size_t>(std::llround(point[i])));
      record.labels.push_back(c.is_string() ? c.get<std::string>() : c.dump());
    } else {
      record.labels.push_back("");
    }
  }
  std::uint64_t point_hash = 0;
  for (double x : point) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof(bits));
    point_hash = Mix(point_hash ^ bits);
  }
  for (int r = 0; r < spec_.replicates.count; ++r) {
    ReplicateResult rep;
    rep.seed = spec_.replicates.base_seed + static_cast<std::uint64_t>(r);
    if (!spec_.replicates.common_random_numbers) rep.seed = Mix(rep.seed ^ point_hash);
    record.replicates.push_back(rep);
  }
  return record;
}

double Evaluator::MinimizedValue(const EvaluationRecord& r) const {
  if (r.status != EvaluationStatus::kOk) return kFailedPenalty;
  return maximize_ ? -r.objective : r.objective;
}

double Evaluator::SkippedValue(double relative_violation) const {
  const double worst = have_worst_ ? worst_ : 0.0;
  return worst + (1.0 + std::abs(worst)) * std::max(relative_violation, 0.0);
}

double Evaluator::MetricMean(const EvaluationRecord& r, const std::string& metric) {
  double sum = 0.0;
  int n = 0;
  for (const ReplicateResult& rep : r.replicates) {
    if (rep.status != EvaluationStatus::kOk) continue;
    const auto it = rep.metrics.find(metric);
    if (it == rep.metrics.end()) continue;
    sum += it->second;
    ++n;
  }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

std::string Evaluator::ObjectiveText(double value) const {
  // A calibration's objective is its misfit, not the metric.
  if (spec_.kind == StudyKind::kCalibrate) return fmt::format("misfit {:.6g}", value);
  std::string unit;
  if (test_) {
    for (const MetricInfo& m : test_->MetricInfos()) {
      if (m.name == metric_) unit = m.unit;
    }
  }
  // One unit per quantity wherever a person reads it: lengths (ruts) in mm, as the reports.
  if (unit == "m") return fmt::format("{} {:.4g} mm", metric_, 1e3 * value);
  if (unit.empty() || unit == "1") return fmt::format("{} {:.6g}", metric_, value);
  return fmt::format("{} {:.6g} {}", metric_, value, unit);
}

std::string Evaluator::BestText() const {
  const EvaluationRecord* b = best();
  if (!b) return "";
  return fmt::format("{} (evaluation {})", ObjectiveText(b->objective), b->index);
}

void Evaluator::Consider(const EvaluationRecord& r) {
  if (r.status != EvaluationStatus::kOk) return;
  const double value = MinimizedValue(r);
  if (!have_worst_ || value > worst_) worst_ = value;
  have_worst_ = true;
  if (feasible_ && !feasible_(r)) return;
  const double s = score_ ? score_(r) : MinimizedValue(r);
  if (best_index_ < 0 || s < best_score_) {
    best_score_ = s;
    best_index_ = r.index;
    if (marks_store_best_) store_.SetBest(r.index);
  }
}

}  // namespace interlock
