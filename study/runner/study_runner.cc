#include "study/runner/study_runner.h"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstring>
#include <ctime>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "optimizers/doe.h"
#include "optimizers/nlopt_search.h"
#include "study/runner/progress.h"
#include "study/runner/task_runner.h"
#include "study/version.h"
#include "study/virtual_tests/virtual_test.h"

namespace interlock {
namespace {

namespace opt = interlock::optimizers;

// A failed evaluation (no replicate succeeded) is given this value, so that a search moves
// away from it without NLopt seeing NaN or infinity.
constexpr double kFailedPenalty = 1e100;

std::string NowIso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string HostName() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

std::string VariablePath(const VariableSpec& v) {
  return v.path.empty() ? "/test/parameters/" + v.name : v.path;
}

opt::DesignSpace ToDesignSpace(const StudySpec& spec) {
  opt::DesignSpace space;
  for (const VariableSpec& v : spec.design.variables) {
    opt::DesignVariable d;
    d.name = v.name;
    d.kind = v.kind == VariableKind::kContinuous ? opt::VariableKind::kContinuous
             : v.kind == VariableKind::kInteger  ? opt::VariableKind::kInteger
                                                 : opt::VariableKind::kCategorical;
    d.lower = v.lower;
    d.upper = v.upper;
    d.initial = v.initial;
    for (const nlohmann::json& c : v.choices) d.choices.push_back(c.is_string() ? c.get<std::string>() : c.dump());
    space.variables.push_back(d);
  }
  return space;
}

// SplitMix64: mixes a point's bits into a seed when common random numbers are off.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Runs evaluations and remembers the best one. All evaluation of a study goes through here.
class Evaluator {
 public:
  Evaluator(const StudySpec& spec, TaskRunner& runner, ResultStore& store, std::string metric,
            bool maximize, Progress& progress)
      : spec_(spec), runner_(runner), store_(store), metric_(std::move(metric)),
        maximize_(maximize), progress_(progress) {}

  // Evaluates several points as one batch: their replicate runs go to the task runner
  // together (so that MPI ranks share them), and the records are stored in the order of
  // `points`, whatever order the runs finished in. Returns store indices.
  std::vector<std::int64_t> EvaluateBatch(const std::vector<std::vector<double>>& points,
                                          const std::string& phase) {
    return EvaluateBatch(points, std::vector<std::string>(points.size(), phase));
  }
  // The same, with a phase per point.
  std::vector<std::int64_t> EvaluateBatch(const std::vector<std::vector<double>>& points,
                                          const std::vector<std::string>& phases) {
    std::vector<std::int64_t> indices(points.size(), -1);
    std::vector<EvaluationRecord> pending;  // records still to run, in order
    std::vector<std::string> pending_key;   // their keys
    std::vector<std::size_t> pending_slot;  // their position in `points`
    std::vector<std::size_t> awaiting;      // their replicates still running
    std::vector<double> earlier_wall;       // wall time of their replicates taken from the store
    std::vector<ReplicateTask> tasks;
    std::map<std::string, std::size_t> pending_by_key;  // a point repeated within the batch
    std::vector<std::pair<std::size_t, std::size_t>> repeats;  // (slot, pending index)
    std::vector<std::pair<std::size_t, std::size_t>> slot_of_task;  // (pending index, replicate)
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
          progress_.Update(offset_ + finished(), BestText());
          continue;
        }
      }
      const nlohmann::json parameters = ParametersAt(spec_, points[p]);
      std::size_t running = 0;
      double reused_wall = 0.0;
      for (std::size_t r = 0; r < record.replicates.size(); ++r) {
        // A replicate that finished in an earlier session of a study stopped before this
        // evaluation was complete is taken from the store, not run again.
        if (const ReplicateResult* done = store_.FindReplicate(key, r)) {
          record.replicates[r] = *done;
          reused_wall += done->wall_seconds;
          ++replicates_reused_;
          continue;
        }
        tasks.push_back({spec_.test.name, parameters, record.replicates[r].seed});
        slot_of_task.emplace_back(pending.size(), r);
        ++running;
      }
      pending_by_key[key] = pending.size();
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
      progress_.Update(offset_ + finished(), BestText());
    };
    auto on_done = [&](std::size_t task, const TestOutcome& outcome) {
      const auto [k, r] = slot_of_task.at(task);
      ReplicateResult& rep = pending[k].replicates[r];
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
      while (stored_count < pending.size() && awaiting[stored_count] == 0) store_record(stored_count++);
    };
    // Records whose replicates all came from the store.
    while (stored_count < pending.size() && awaiting[stored_count] == 0) store_record(stored_count++);
    const auto start = std::chrono::steady_clock::now();
    runner_.Run(tasks, on_done);
    const double batch_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Under MPI the runs happen elsewhere: count their batch's wall time as test time.
    if (runner_.workers() > 1) test_seconds_ += batch_seconds;
    for (const auto& [slot, k] : repeats) indices[slot] = pending_index[k];
    if (pending.empty()) progress_.Update(offset_ + finished(), BestText());
    return indices;
  }

  const EvaluationRecord& Evaluate(const std::vector<double>& point, const std::string& phase) {
    const std::int64_t index = EvaluateBatch({point}, phase).front();
    return store_.evaluations().at(static_cast<std::size_t>(index));
  }

  // The record of a point before it runs: labels and replicate seeds (common random numbers:
  // base_seed + r at every point; otherwise mixed with the point's bits).
  EvaluationRecord Prepare(const std::vector<double>& point, const std::string& phase) const {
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

  // The value a minimizer sees: the objective, negated for maximization, a penalty on failure.
  double MinimizedValue(const EvaluationRecord& r) const {
    if (r.status != EvaluationStatus::kOk) return kFailedPenalty;
    return maximize_ ? -r.objective : r.objective;
  }

  // What a search sees at a point it was not run at (a constraint known before running broke):
  // the worst value seen so far, raised by the relative violation, so that the value is finite,
  // grows with the violation and never looks better than a design that ran. NLopt also gets
  // the constraint itself; this only keeps the objective's model from being fed a spike.
  double SkippedValue(double relative_violation) const {
    const double worst = have_worst_ ? worst_ : 0.0;
    return worst + (1.0 + std::abs(worst)) * std::max(relative_violation, 0.0);
  }

  // Points for which `check` returns a reason are recorded as skipped instead of run.
  void set_prerun(std::function<std::string(const std::vector<double>&)> check) {
    prerun_ = std::move(check);
  }
  // Whether this evaluator's best is the store's best (the confirmation stage's references are
  // not candidates).
  void set_marks_store_best(bool marks) { marks_store_best_ = marks; }
  // Evaluations counted by an earlier stage, for the progress line.
  void set_progress_offset(std::int64_t offset) { offset_ = offset; }

  // The mean of a metric over the succeeded replicates (NaN if none reported it).
  static double MetricMean(const EvaluationRecord& r, const std::string& metric) {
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

  // Used by the calibrate kind: the best is the one closest to the target.
  void set_score(std::function<double(const EvaluationRecord&)> score) { score_ = std::move(score); }
  void set_feasible(std::function<bool(const EvaluationRecord&)> feasible) {
    feasible_ = std::move(feasible);
  }

  std::int64_t best_index() const { return best_index_; }
  // The best evaluation so far, or nullptr. (An index, not a pointer: the store's records may
  // move as it grows.)
  const EvaluationRecord* best() const {
    return best_index_ < 0 ? nullptr : &store_.evaluations().at(static_cast<std::size_t>(best_index_));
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
  std::string BestText() const {
    const EvaluationRecord* b = best();
    if (!b) return "";
    return fmt::format("{:.6g} (evaluation {})", b->objective, b->index);
  }

 private:
  void Consider(const EvaluationRecord& r) {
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

  const StudySpec& spec_;
  TaskRunner& runner_;
  ResultStore& store_;
  std::string metric_;
  bool maximize_;
  Progress& progress_;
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
  std::set<std::string> seen_;  // keys of the points used in this session
  double test_seconds_ = 0.0;
};

std::vector<double> StartPoint(const StudySpec& spec) {
  std::vector<double> x;
  for (const VariableSpec& v : spec.design.variables) {
    x.push_back(v.initial ? *v.initial
                          : (v.kind == VariableKind::kCategorical ? 0.0 : 0.5 * (v.lower + v.upper)));
  }
  return x;
}

opt::SearchOptions ToSearchOptions(const SearchSpec& s) {
  opt::SearchOptions o;
  o.algorithm = s.algorithm;
  o.local_algorithm = s.local_algorithm;
  o.maxeval = s.maxeval;
  o.maxtime_s = s.maxtime_s;
  o.xtol_rel = s.xtol_rel;
  o.ftol_rel = s.ftol_rel;
  if (s.initial_step) o.initial_step = *s.initial_step;
  o.population = s.population;
  o.seed = s.seed;
  return o;
}

}  // namespace

nlohmann::json ParametersAt(const StudySpec& spec, const std::vector<double>& point) {
  nlohmann::json document = spec.document;
  for (std::size_t i = 0; i < spec.design.variables.size() && i < point.size(); ++i) {
    const VariableSpec& v = spec.design.variables[i];
    const nlohmann::json::json_pointer where(VariablePath(v));
    switch (v.kind) {
      case VariableKind::kContinuous: document[where] = point[i]; break;
      case VariableKind::kInteger: document[where] = std::llround(point[i]); break;
      case VariableKind::kCategorical:
        document[where] = v.choices.at(static_cast<std::size_t>(std::llround(point[i])));
        break;
    }
  }
  return document.at("test").value("parameters", nlohmann::json::object());
}

namespace {

// Defaults that depend on where the study runs: a cyclic plate test keeps its prepared
// specimens beside the store (DIR/specimens), so that a resumed or extended study, and the
// unstabilized twin of a stabilized run, never prepare a specimen twice.
StudySpec WithRunDefaults(const StudySpec& given, const RunnerOptions& options) {
  StudySpec spec = given;
  if (spec.test.name != "cyclic_plate") return spec;
  nlohmann::json& parameters = spec.document["test"]["parameters"];
  if (!parameters.is_object()) parameters = nlohmann::json::object();
  if (!parameters.contains("specimen_cache")) {
    parameters["specimen_cache"] = options.out_dir + "/specimens";
  }
  spec.test.parameters = parameters;
  return spec;
}

template <typename T>
bool Contains(const std::vector<T>& list, const T& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

// The constraints on figures the test knows before running (VirtualTest::Estimates()): checked
// at any point without simulating it.
class PrerunConstraints {
 public:
  PrerunConstraints(const StudySpec& spec, const VirtualTest& test) : spec_(spec), test_(test) {
    const std::vector<std::string> estimates = test.Estimates();
    for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
      if (Contains(estimates, spec.search.constraints[c].metric)) which_.push_back(c);
    }
  }
  bool empty() const { return which_.empty(); }
  bool Covers(std::size_t constraint) const { return Contains(which_, constraint); }

  // The constraint's value at x: <= 0 when met; relative to the bound's magnitude, NaN when the
  // test has no estimate there.
  double RelativeViolation(std::size_t constraint, const std::vector<double>& x) const {
    return Violation(spec_.search.constraints[constraint], Value(constraint, x));
  }
  // The estimated metric of the constraint at x (NaN when the test has none).
  double Value(std::size_t constraint, const std::vector<double>& x) const {
    return Lookup(Estimate(x), spec_.search.constraints[constraint].metric);
  }
  // "" when x meets every pre-run constraint, else which one it breaks and by how much (the
  // test estimates x once).
  std::string Why(const std::vector<double>& x, double* worst = nullptr) const {
    const std::map<std::string, double> estimate = Estimate(x);
    std::string why;
    double largest = 0.0;
    for (std::size_t c : which_) {
      const ConstraintSpec& spec = spec_.search.constraints[c];
      const double value = Lookup(estimate, spec.metric);
      const double v = Violation(spec, value);
      if (!(v <= 0.0)) {
        why += fmt::format("{}{} = {:.6g} breaks /search/constraints/{} ({})", why.empty() ? "" : "; ",
                           spec.metric, value, c, Bounds(spec));
        largest = std::max(largest, std::isnan(v) ? 1.0 : v);
      }
    }
    if (worst) *worst = largest;
    return why;
  }
  static std::string Bounds(const ConstraintSpec& c) {
    std::string b;
    if (c.lower) b += fmt::format(">= {:.6g}", *c.lower);
    if (c.upper) b += fmt::format("{}<= {:.6g}", b.empty() ? "" : ", ", *c.upper);
    return b;
  }

 private:
  std::map<std::string, double> Estimate(const std::vector<double>& x) const {
    return test_.Estimate(ParametersAt(spec_, x));
  }
  static double Lookup(const std::map<std::string, double>& estimate, const std::string& metric) {
    const auto it = estimate.find(metric);
    return it == estimate.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  }
  // c(x) relative to the bound: <= 0 when met (NaN when the value is).
  static double Violation(const ConstraintSpec& c, double value) {
    if (std::isnan(value)) return value;
    double v = -std::numeric_limits<double>::infinity();
    if (c.upper) v = std::max(v, (value - *c.upper) / std::max(std::abs(*c.upper), 1e-300));
    if (c.lower) v = std::max(v, (*c.lower - value) / std::max(std::abs(*c.lower), 1e-300));
    return v;
  }

  const StudySpec& spec_;
  const VirtualTest& test_;
  std::vector<std::size_t> which_;
};

// The initial design: a Latin hypercube of `points`, or (feasible_only) the maximin subset of
// the feasible points of a Latin hypercube 4, 8, 16, 32 or 64 times larger, the first that
// holds enough of them (the largest's, however few, when none does). The same seed gives the
// same design.
opt::DesignPoints InitialDesign(const StudySpec& spec, const PrerunConstraints& prerun) {
  const opt::DesignSpace space = ToDesignSpace(spec);
  opt::LatinHypercubeOptions lhs;
  lhs.points = spec.search.initial_design.points;
  lhs.seed = spec.search.seed;
  if (!spec.search.initial_design.feasible_only || prerun.empty()) {
    return opt::LatinHypercube(space, lhs);
  }
  const int wanted = spec.search.initial_design.points;
  opt::DesignPoints feasible;
  for (int factor = 4; factor <= 64; factor *= 2) {
    lhs.points = wanted * factor;
    feasible.clear();
    for (const std::vector<double>& x : opt::LatinHypercube(space, lhs)) {
      if (prerun.Why(x).empty()) feasible.push_back(x);
    }
    if (feasible.size() >= static_cast<std::size_t>(wanted)) break;
  }
  return opt::MaximinSubset(space, feasible, wanted);
}

// Points spread over the design space (its corners and a Latin hypercube) to tell whether any
// design meets the pre-run constraints.
opt::DesignPoints FeasibilitySample(const StudySpec& spec) {
  const opt::DesignSpace space = ToDesignSpace(spec);
  opt::LatinHypercubeOptions lhs;
  lhs.points = 256;
  lhs.seed = 1;
  opt::DesignPoints points = opt::LatinHypercube(space, lhs);
  const std::size_t d = spec.design.variables.size();
  if (d <= 10) {
    for (std::size_t mask = 0; mask < (std::size_t{1} << d); ++mask) {
      std::vector<double> corner;
      for (std::size_t i = 0; i < d; ++i) {
        const VariableSpec& v = spec.design.variables[i];
        const double hi = v.kind == VariableKind::kCategorical ? double(v.choices.size()) - 1.0 : v.upper;
        const double lo = v.kind == VariableKind::kCategorical ? 0.0 : v.lower;
        corner.push_back((mask >> i) & 1u ? hi : lo);
      }
      points.push_back(corner);
    }
  }
  points.push_back(StartPoint(spec));
  return points;
}

}  // namespace

std::vector<PlannedPoint> PlannedPoints(const StudySpec& spec) {
  std::vector<PlannedPoint> planned;
  if (spec.kind != StudyKind::kOptimize && spec.kind != StudyKind::kCalibrate) return planned;
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  if (!test) return planned;
  const PrerunConstraints prerun(spec, *test);
  // The constraints bind the search; the confirmation's references run wherever they lie.
  auto add = [&](const std::string& phase, const std::vector<double>& x) {
    PlannedPoint p;
    p.phase = phase;
    p.point = x;
    p.estimates = test->Estimate(ParametersAt(spec, x));
    if (phase.rfind("reference:", 0) != 0) p.skipped_because = prerun.Why(x);
    planned.push_back(std::move(p));
  };
  if (spec.search.initial_design.points > 0) {
    for (const std::vector<double>& x : InitialDesign(spec, prerun)) add("design", x);
  } else {
    add("start", StartPoint(spec));
  }
  if (spec.kind == StudyKind::kOptimize) {
    for (const ReferenceDesignSpec& ref : spec.confirm.references) add("reference:" + ref.name, ref.point);
  }
  return planned;
}

void CheckBeforeRun(const StudySpec& spec) {
  std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  if (!test) {
    std::string known;
    for (const std::string& n : KnownVirtualTests()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("", {{"/test/name", "\"" + spec.test.name + "\"",
                            "this virtual test is not available yet (available: " + known + ")"}});
  }
  std::vector<ConfigIssue> issues;
  for (std::size_t i = 0; i < spec.design.variables.size(); ++i) {
    const std::string path = VariablePath(spec.design.variables[i]);
    if (path.rfind("/test/parameters/", 0) != 0) {
      issues.push_back({"/design/variables/" + std::to_string(i) + "/path", "\"" + path + "\"",
                        "must point inside /test/parameters"});
    }
  }
  if (!issues.empty()) throw ConfigError("", issues);
  const nlohmann::json initial_parameters = ParametersAt(spec, StartPoint(spec));
  issues = test->Check(initial_parameters, "/test/parameters");
  const bool calibrate = spec.kind == StudyKind::kCalibrate;
  const std::string metric = calibrate ? spec.calibrate.metric
                             : spec.objective ? spec.objective->metric
                                              : test->Metrics().front();
  auto known_metric = [&](const std::string& m) {
    for (const std::string& k : test->Metrics()) {
      if (k == m) return true;
    }
    return false;
  };
  const std::string metric_pointer = calibrate ? "/calibrate/metric" : "/objective/metric";
  if (!known_metric(metric)) {
    std::string list;
    for (const std::string& k : test->Metrics()) list += (list.empty() ? "" : ", ") + k;
    issues.push_back({metric_pointer, "\"" + metric + "\"",
                      "the test '" + spec.test.name + "' reports no such metric (it reports: " +
                          list + ")"});
  }
  const std::vector<std::string> estimates = test->Estimates();
  for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
    const std::string& m = spec.search.constraints[c].metric;
    if (!known_metric(m) && !Contains(estimates, m)) {
      std::string list;
      for (const std::string& k : estimates) list += (list.empty() ? "" : ", ") + k;
      issues.push_back({"/search/constraints/" + std::to_string(c) + "/metric", "\"" + m + "\"",
                        "the test reports no such metric" +
                            (list.empty() ? std::string() : " nor estimates it (estimates: " + list + ")")});
    }
  }
  // Metrics the test has but will not report with these parameters (a benefit over a twin
  // that is not run): refused now rather than failing every evaluation.
  auto unavailable = [&](const std::string& pointer, const std::string& m,
                         const nlohmann::json& parameters) {
    if (!known_metric(m)) return;
    if (const std::string why = test->MetricUnavailable(parameters, m); !why.empty()) {
      issues.push_back({pointer, "\"" + m + "\"", why});
    }
  };
  unavailable(metric_pointer, metric, initial_parameters);
  for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
    unavailable("/search/constraints/" + std::to_string(c) + "/metric",
                spec.search.constraints[c].metric, initial_parameters);
  }
  if (spec.kind == StudyKind::kOptimize && spec.confirm.best + spec.confirm.references.size() > 0) {
    nlohmann::json confirm_parameters = initial_parameters;
    confirm_parameters.merge_patch(spec.confirm.parameters);
    // Only what the confirmation's parameters add: an issue of the screening parameters
    // shows up again here, and is already listed.
    const std::size_t screening_issues = issues.size();
    for (ConfigIssue& i : test->Check(confirm_parameters, "/confirm/parameters")) {
      bool repeated = false;
      for (std::size_t k = 0; k < screening_issues; ++k) {
        repeated = repeated || (issues[k].rule == i.rule && issues[k].value == i.value);
      }
      if (!repeated) issues.push_back(std::move(i));
    }
    const std::string confirm_metric = spec.confirm.metric.empty() ? metric : spec.confirm.metric;
    if (!known_metric(confirm_metric)) {
      issues.push_back({"/confirm/metric", "\"" + confirm_metric + "\"",
                        "the test '" + spec.test.name + "' reports no such metric"});
    }
    unavailable(spec.confirm.metric.empty() ? metric_pointer : "/confirm/metric", confirm_metric,
                confirm_parameters);
  }
  if (!issues.empty()) throw ConfigError("", issues);

  // Pre-run constraints: some design within the bounds must meet them all, and a search
  // without an initial design must start at a design that does.
  const PrerunConstraints prerun(spec, *test);
  if (spec.kind == StudyKind::kOptimize && !prerun.empty()) {
    const opt::DesignPoints sample = FeasibilitySample(spec);
    bool any = false;
    for (const std::vector<double>& x : sample) any = any || prerun.Why(x).empty();
    if (!any) {
      for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
        if (!prerun.Covers(c)) continue;
        double best = std::numeric_limits<double>::infinity();
        std::vector<double> where;
        for (const std::vector<double>& x : sample) {
          const double v = prerun.RelativeViolation(c, x);
          if (v < best) {
            best = v;
            where = x;
          }
        }
        std::string at;
        for (std::size_t i = 0; i < where.size(); ++i) {
          at += fmt::format("{}{} = {:.4g}", i ? ", " : "", spec.design.variables[i].name, where[i]);
        }
        const ConstraintSpec& cs = spec.search.constraints[c];
        issues.push_back(
            {"/search/constraints/" + std::to_string(c), PrerunConstraints::Bounds(cs),
             where.empty() ? "the test gives no estimate of " + cs.metric + " in the design space"
                           : fmt::format("no design within the bounds meets it (of {} designs "
                                         "sampled, corners included): the closest is {} = {:.6g} "
                                         "at {}; widen the bound or move the design bounds",
                                         sample.size(), cs.metric, prerun.Value(c, where), at)});
      }
      if (issues.empty()) {
        issues.push_back({"/search/constraints", "", "no sampled design meets all the constraints "
                                                     "together, though each alone can be met"});
      }
    } else if (spec.search.initial_design.points == 0) {
      if (const std::string why = prerun.Why(StartPoint(spec)); !why.empty()) {
        issues.push_back({"/design/variables", "the start point",
                          why + ": move the variables' `initial` values, or add "
                                "/search/initial_design so that the search starts from its best"});
      }
    }
  }
  if (!issues.empty()) throw ConfigError("", issues);
}

StudyOutcome RunStudy(const StudySpec& given, const std::string& config_text,
                      const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const StudySpec spec = WithRunDefaults(given, options);
  CheckBeforeRun(spec);
  std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  const bool calibrate = spec.kind == StudyKind::kCalibrate;
  const std::string metric = calibrate ? spec.calibrate.metric
                             : spec.objective ? spec.objective->metric
                                              : test->Metrics().front();

  // --- the store ---
  Provenance provenance;
  provenance.program_version = kVersion;
  provenance.git_revision = kGitRevision;
#ifdef NDEBUG
  provenance.build_type = "Release";
#else
  provenance.build_type = "Debug";
#endif
  provenance.threads = spec.threads > 0 ? spec.threads : omp_get_max_threads();
  provenance.host = HostName();
  provenance.mpi_ranks = options.task_runner && options.task_runner->workers() > 1
                             ? options.task_runner->workers() + 1
                             : 1;
  provenance.started = NowIso8601();
  for (int r = 0; r < spec.replicates.count; ++r) {
    provenance.seeds.push_back(spec.replicates.base_seed + static_cast<std::uint64_t>(r));
  }
  std::unique_ptr<ResultStore> store =
      ResultStore::Open(options.out_dir, config_text, spec.name, provenance, options.mode);

  const bool maximize = !calibrate && spec.objective &&
                        spec.objective->sense == ObjectiveSense::kMaximize;
  std::int64_t planned = 1;
  opt::DesignSpace space = ToDesignSpace(spec);
  opt::DesignPoints sweep_points;
  if (spec.kind == StudyKind::kSweep) {
    if (spec.sweep.method == SweepMethod::kGrid) {
      sweep_points = opt::FullFactorial(space, spec.sweep.levels);
    } else {
      opt::LatinHypercubeOptions lhs;
      lhs.points = spec.sweep.points;
      lhs.seed = spec.sweep.seed;
      sweep_points = opt::LatinHypercube(space, lhs);
    }
    planned = static_cast<std::int64_t>(sweep_points.size());
  } else if (spec.kind == StudyKind::kOptimize || calibrate) {
    planned = spec.search.initial_design.points + spec.search.maxeval;
    if (spec.kind == StudyKind::kOptimize) {
      planned += spec.confirm.best + static_cast<std::int64_t>(spec.confirm.references.size());
    }
  }
  Progress progress(spec.name, planned, options.quiet, options.progress,
                    options.progress_interval_s);
  LocalTaskRunner local_runner(options.jobs);
  TaskRunner& runner = options.task_runner ? *options.task_runner : local_runner;
  Evaluator evaluator(spec, runner, *store, metric, maximize, progress);

  // Constraints: c(x) = metric - upper <= 0 and lower - metric <= 0, from the same evaluation;
  // those on the test's estimates from the estimate alone, and a point that breaks one of
  // these is not run (recorded as skipped).
  const PrerunConstraints prerun(spec, *test);
  if (!prerun.empty()) {
    evaluator.set_prerun([&prerun](const std::vector<double>& x) { return prerun.Why(x); });
  }
  std::vector<opt::Constraint> constraints;
  for (std::size_t k = 0; k < spec.search.constraints.size(); ++k) {
    const ConstraintSpec& c = spec.search.constraints[k];
    if (prerun.Covers(k)) {
      // Relative to the bound, so that NLopt's constraint tolerance means the same for a
      // particle count as for a rut.
      constraints.push_back([&prerun, k](const std::vector<double>& x) {
        const double v = prerun.RelativeViolation(k, x);
        return std::isnan(v) ? 1.0 : v;
      });
      continue;
    }
    if (c.upper) {
      constraints.push_back([&evaluator, c](const std::vector<double>& x) {
        return Evaluator::MetricMean(evaluator.Evaluate(x, "search"), c.metric) - *c.upper;
      });
    }
    if (c.lower) {
      constraints.push_back([&evaluator, c](const std::vector<double>& x) {
        return *c.lower - Evaluator::MetricMean(evaluator.Evaluate(x, "search"), c.metric);
      });
    }
  }
  // Whether an evaluation meets every constraint: the best must, and so must the designs the
  // confirmation stage picks.
  const auto feasible = [&spec, &prerun](const EvaluationRecord& r) {
    for (std::size_t k = 0; k < spec.search.constraints.size(); ++k) {
      const ConstraintSpec& c = spec.search.constraints[k];
      if (prerun.Covers(k)) {
        if (!(prerun.RelativeViolation(k, r.point) <= 0.0)) return false;
        continue;
      }
      const double m = Evaluator::MetricMean(r, c.metric);
      if (!std::isfinite(m)) return false;
      if (c.upper && m > *c.upper + 1e-12 * std::abs(*c.upper)) return false;
      if (c.lower && m < *c.lower - 1e-12 * std::abs(*c.lower)) return false;
    }
    return true;
  };
  evaluator.set_feasible(feasible);

  StudyOutcome outcome;
  switch (spec.kind) {
    case StudyKind::kSingle:
      evaluator.Evaluate(StartPoint(spec), "single");
      break;
    case StudyKind::kSweep:
      evaluator.EvaluateBatch(sweep_points, "sweep");
      break;
    case StudyKind::kOptimize:
    case StudyKind::kCalibrate: {
      const double target = spec.calibrate.target;
      if (calibrate) {
        // Relative distance to the target; the search stops once within tolerance.
        evaluator.set_score([target, metric](const EvaluationRecord& r) {
          return std::abs(Evaluator::MetricMean(r, metric) - target) / std::abs(target);
        });
      }
      std::vector<double> x0 = StartPoint(spec);
      if (spec.search.initial_design.points > 0) {
        evaluator.EvaluateBatch(InitialDesign(spec, prerun), "design");
        if (evaluator.best()) x0 = evaluator.best()->point;
      }
      const opt::NloptSearch search(ToSearchOptions(spec.search));
      const double tolerance = spec.calibrate.tolerance_rel;
      opt::Objective objective = [&](const std::vector<double>& x) {
        const EvaluationRecord& r = evaluator.Evaluate(x, "search");
        if (r.status == EvaluationStatus::kSkipped) {
          double violation = 0.0;
          prerun.Why(x, &violation);
          return evaluator.SkippedValue(violation);
        }
        if (!calibrate) return evaluator.MinimizedValue(r);
        if (r.status != EvaluationStatus::kOk) return kFailedPenalty;
        const double rel = std::abs(Evaluator::MetricMean(r, metric) - target) / std::abs(target);
        if (rel <= tolerance) throw opt::StopSearch("calibration target met");
        return rel * rel;
      };
      const opt::SearchSummary summary = search.Minimize(objective, space, x0, constraints);
      outcome.termination = summary.message;
      const EvaluationRecord* best = evaluator.best();
      if (calibrate && best && best->status == EvaluationStatus::kOk &&
          std::abs(Evaluator::MetricMean(*best, metric) - target) <= tolerance * std::abs(target)) {
        // The search was stopped from inside the objective: its own summary predates the
        // evaluation that met the target.
        outcome.termination = fmt::format("{}: calibration target met at evaluation {}",
                                          spec.search.algorithm, best->index);
        outcome.target_met = true;
      } else if (calibrate) {
        const double achieved = best ? Evaluator::MetricMean(*best, metric) : NAN;
        outcome.termination = fmt::format(
            "calibration target NOT met: {} = {:.6g} is the closest to {:.6g} (relative error "
            "{:.3g} > tolerance {:.3g}) after {} evaluations; if the best point sits at a "
            "bound of a design variable, the target lies beyond what the bounds can reach "
            "(search: {})",
            metric, achieved, target, std::abs(achieved - target) / std::abs(target), tolerance,
            evaluator.used(), summary.message);
      }
      break;
    }
  }
  if (const EvaluationRecord* best = evaluator.best()) {
    outcome.best_index = best->index;
    outcome.best_value = calibrate ? Evaluator::MetricMean(*best, metric) : best->objective;
    outcome.best_point = best->point;
  }
  std::int64_t used = evaluator.used(), computed = evaluator.computed(), reused = evaluator.reused();
  std::int64_t replicates_reused = evaluator.replicates_reused();
  double test_seconds = evaluator.test_seconds();
  std::string best_text = evaluator.BestText();

  // --- the confirmation stage (multi-fidelity): the best screened designs, and the reference
  // designs, again at the confirmation's parameters and replicates ---
  const bool confirming = spec.kind == StudyKind::kOptimize &&
                          (spec.confirm.best > 0 || !spec.confirm.references.empty());
  if (confirming) {
    StudySpec confirm_spec = spec;
    confirm_spec.document["test"]["parameters"].merge_patch(spec.confirm.parameters);
    confirm_spec.test.parameters = confirm_spec.document["test"]["parameters"];
    if (spec.confirm.replicates > 0) confirm_spec.replicates.count = spec.confirm.replicates;
    const std::string confirm_metric = spec.confirm.metric.empty() ? metric : spec.confirm.metric;
    Evaluator confirmer(confirm_spec, runner, *store, confirm_metric, maximize, progress);
    confirmer.set_progress_offset(used);
    // The best distinct screened designs that ran, met every constraint and succeeded.
    std::vector<const EvaluationRecord*> ranked;
    std::set<std::vector<double>> seen_points;
    for (const EvaluationRecord& r : store->evaluations()) {
      if (IsConfirmationPhase(r.phase) || r.status != EvaluationStatus::kOk) continue;
      if (feasible(r) && seen_points.insert(r.point).second) ranked.push_back(&r);
    }
    std::stable_sort(ranked.begin(), ranked.end(), [&](const EvaluationRecord* a, const EvaluationRecord* b) {
      return evaluator.MinimizedValue(*a) < evaluator.MinimizedValue(*b);
    });
    std::vector<std::vector<double>> points;
    for (std::size_t k = 0; k < ranked.size() && k < static_cast<std::size_t>(spec.confirm.best); ++k) {
      points.push_back(ranked[k]->point);
    }
    // References are not candidates: they run in the same batch (so that ranks and jobs share
    // the work) but only the confirmed designs compete for the best. A reference at a confirmed
    // design's point shares its record; the report finds references by their point.
    std::vector<std::string> phases(points.size(), "confirm");
    const std::size_t candidates = points.size();
    for (const ReferenceDesignSpec& ref : spec.confirm.references) {
      points.push_back(ref.point);
      phases.push_back("reference");
    }
    confirmer.set_marks_store_best(false);
    std::vector<std::int64_t> indices;
    if (!points.empty()) indices = confirmer.EvaluateBatch(points, phases);
    const EvaluationRecord* best = nullptr;
    for (std::size_t k = 0; k < candidates && k < indices.size(); ++k) {
      const EvaluationRecord& r = store->evaluations().at(static_cast<std::size_t>(indices[k]));
      if (r.status != EvaluationStatus::kOk) continue;
      if (!best || confirmer.MinimizedValue(r) < confirmer.MinimizedValue(*best)) best = &r;
    }
    used += confirmer.used();
    computed += confirmer.computed();
    reused += confirmer.reused();
    replicates_reused += confirmer.replicates_reused();
    test_seconds += confirmer.test_seconds();
    if (best) {
      outcome.best_index = best->index;
      outcome.best_value = best->objective;
      outcome.best_point = best->point;
      best_text = fmt::format("{:.6g} (evaluation {}, confirmed)", best->objective, best->index);
      store->SetBest(best->index);
    }
    outcome.termination += fmt::format("; confirmed {} design(s) and {} reference(s) at the "
                                       "confirmation fidelity",
                                       candidates, spec.confirm.references.size());
  }
  store->Finish(NowIso8601());
  progress.Finish(used, best_text);
  outcome.evaluations = used;
  outcome.computed = computed;
  outcome.reused = reused;
  outcome.replicates_reused = replicates_reused;
  outcome.store_path = store->path();
  outcome.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.framework_seconds = outcome.wall_seconds - test_seconds;
  return outcome;
}

}  // namespace interlock
