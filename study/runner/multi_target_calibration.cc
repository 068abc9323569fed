#include "study/runner/multi_target_calibration.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "optimizers/nlopt_search.h"
#include "study/config/calibration_targets.h"
#include "study/protocols/registry.h"
#include "study/runner/design_space_check.h"
#include "study/runner/evaluator.h"
#include "study/runner/study_design.h"
#include "study/text/closest_name.h"
#include "study/text/json_text.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

namespace opt = interlock::optimizers;
using nlohmann::json;

// The study as if target k's test and parameters were its own: the design space check and
// ParametersAt then work on it unchanged.
StudySpec TargetStudy(const StudySpec& spec, std::size_t k) {
  const CalibrationTargetSpec& t = spec.calibrate.targets[k];
  StudySpec s = spec;
  s.test.name = t.test;
  s.test.parameters = TargetBaseParameters(t, spec.test);
  s.document["test"] = json{{"name", t.test}, {"parameters", s.test.parameters}};
  s.calibrate.targets.clear();
  return s;
}

// A target's issue said where the target's parameters are.
ConfigIssue AtTarget(ConfigIssue issue, std::size_t k, const CalibrationTargetSpec& t) {
  const std::string from = "/test/parameters";
  const std::string at = ChildPointer("/calibrate/targets", k);
  if (issue.pointer.rfind(from, 0) == 0) {
    issue.pointer = at + "/parameters" + issue.pointer.substr(from.size());
  } else if (issue.pointer.rfind("/test", 0) == 0) {
    issue.pointer = at + issue.pointer.substr(5);
  }
  issue.rule += fmt::format(" (in target {} \"{}\", test {})", k, t.name, t.test);
  return issue;
}

// The distinct runs an evaluation needs, and which run each target reads.
struct RunPlan {
  std::vector<ReplicateTask> runs;    // seed unset
  std::vector<std::size_t> run_of;    // per target
};

RunPlan PlanRuns(const StudySpec& spec, const std::vector<double>& x) {
  RunPlan plan;
  std::map<std::string, std::size_t> seen;
  for (std::size_t k = 0; k < spec.calibrate.targets.size(); ++k) {
    const StudySpec target = TargetStudy(spec, k);
    ReplicateTask task{target.test.name, ParametersAt(target, x), 0};
    const std::string key = json({task.test, task.parameters}).dump();
    const auto [it, fresh] = seen.emplace(key, plan.runs.size());
    if (fresh) plan.runs.push_back(std::move(task));
    plan.run_of.push_back(it->second);
  }
  return plan;
}

double Misfit(const StudySpec& spec, const std::map<std::string, double>& sims) {
  double s = 0.0;
  for (const CalibrationTargetSpec& t : spec.calibrate.targets) {
    const auto it = sims.find(t.name);
    if (it == sims.end() || !std::isfinite(it->second)) return kFailedPenalty;
    const double r = (it->second - t.value) / t.uncertainty;
    s += r * r;
  }
  return s;
}

// One evaluation: every distinct run once per replicate seed, as one batch; answered from the
// store when it already holds it (a resumed study).
class TargetEvaluator {
 public:
  TargetEvaluator(const StudySpec& spec, TaskRunner& runner, ResultStore& store,
                  Progress& progress)
      : spec_(spec), runner_(runner), store_(store), progress_(progress) {}

  const EvaluationRecord& Evaluate(const std::vector<double>& x, const std::string& phase) {
    EvaluationRecord record;
    record.phase = phase;
    record.point = x;
    record.labels.assign(x.size(), "");
    for (int r = 0; r < spec_.replicates.count; ++r) {
      ReplicateResult rep;
      rep.seed = spec_.replicates.base_seed + static_cast<std::uint64_t>(r);
      record.replicates.push_back(rep);
    }
    ++used_;
    if (const EvaluationRecord* found = store_.Find(record.Key())) {
      ++reused_;
      return Consider(*found);
    }
    const RunPlan plan = PlanRuns(spec_, x);
    std::vector<ReplicateTask> tasks;
    for (const ReplicateResult& rep : record.replicates) {
      for (ReplicateTask task : plan.runs) {
        task.seed = rep.seed;
        tasks.push_back(std::move(task));
      }
    }
    const std::vector<TestOutcome> outcomes = runner_.Run(tasks, {});
    const std::size_t n_runs = plan.runs.size();
    for (std::size_t r = 0; r < record.replicates.size(); ++r) {
      ReplicateResult& rep = record.replicates[r];
      for (std::size_t k = 0; k < spec_.calibrate.targets.size(); ++k) {
        const CalibrationTargetSpec& t = spec_.calibrate.targets[k];
        const TestOutcome& o = outcomes.at(r * n_runs + plan.run_of[k]);
        if (o.status != EvaluationStatus::kOk || o.metrics.count(t.metric) == 0) {
          rep.status = EvaluationStatus::kFailed;
          if (rep.message.empty()) {
            rep.message = fmt::format("target \"{}\": {}", t.name,
                                      o.status != EvaluationStatus::kOk
                                          ? o.message
                                          : "the test did not report " + t.metric);
          }
          continue;
        }
        rep.metrics[t.name] = o.metrics.at(t.metric);
      }
      for (std::size_t j = 0; j < n_runs; ++j) {
        rep.wall_seconds += outcomes[r * n_runs + j].wall_seconds;
      }
      record.wall_seconds += rep.wall_seconds;
      rep.value = rep.status == EvaluationStatus::kOk ? Misfit(spec_, rep.metrics) : kFailedPenalty;
      if (rep.status == EvaluationStatus::kOk) rep.metrics["misfit"] = rep.value;
    }
    SummarizeReplicates(record);
    if (record.status == EvaluationStatus::kOk) {
      // The misfit of the replicates' means (what the targets are compared with), not the mean
      // of each replicate's misfit, which the replicates' scatter would inflate.
      std::map<std::string, double> means;
      for (const CalibrationTargetSpec& t : spec_.calibrate.targets) {
        means[t.name] = Evaluator::MetricMean(record, t.name);
      }
      record.objective = Misfit(spec_, means);
    }
    ++computed_;
    return Consider(store_.Append(std::move(record)));
  }

  double Value(const EvaluationRecord& r) const {
    return r.status == EvaluationStatus::kOk ? r.objective : kFailedPenalty;
  }
  std::int64_t best_index() const { return best_index_; }
  std::int64_t used() const { return used_; }
  std::int64_t computed() const { return computed_; }
  std::int64_t reused() const { return reused_; }

 private:
  const EvaluationRecord& Consider(const EvaluationRecord& r) {
    if (r.phase != "jacobian" && r.status == EvaluationStatus::kOk &&
        (best_index_ < 0 || r.objective < best_value_)) {
      best_index_ = r.index;
      best_value_ = r.objective;
      store_.SetBest(r.index);
    }
    progress_.Update(used_, best_index_ < 0 ? "" : fmt::format("misfit {:.4g} (evaluation {})",
                                                               best_value_, best_index_));
    return r;
  }

  const StudySpec& spec_;
  TaskRunner& runner_;
  ResultStore& store_;
  Progress& progress_;
  std::int64_t best_index_ = -1;
  double best_value_ = 0.0;
  std::int64_t used_ = 0, computed_ = 0, reused_ = 0;
};

}  // namespace

std::vector<ConfigIssue> CheckCalibrationTargets(const StudySpec& spec) {
  std::vector<ConfigIssue> issues;
  if (!spec.replicates.common_random_numbers) {
    // The Jacobian's differences of neighbouring points would be mostly the packing's noise.
    issues.push_back({"/replicates/common_random_numbers", "false",
                      "a multi-target calibration runs every point with the same seeds (its "
                      "Jacobian differences need the same noise at each point): remove it"});
  }
  // Not read by this search: refused rather than silently dropped.
  if (!spec.search.constraints.empty()) {
    issues.push_back({"/search/constraints", CompactJson(spec.document["search"]["constraints"]),
                      "not supported with calibrate/targets (a target is a soft constraint: "
                      "give the bound as a target with its uncertainty)"});
  }
  if (spec.search.initial_design.points > 0) {
    issues.push_back({"/search/initial_design",
                      CompactJson(spec.document["search"]["initial_design"]),
                      "not supported with calibrate/targets (the search starts at the "
                      "variables' initial values)"});
  }
  for (std::size_t k = 0; k < spec.calibrate.targets.size(); ++k) {
    const CalibrationTargetSpec& t = spec.calibrate.targets[k];
    const std::string at = ChildPointer("/calibrate/targets", k);
    const std::unique_ptr<VirtualTest> test = MakeVirtualTest(t.test);
    if (!test) {
      const std::vector<std::string> known = KnownVirtualTests();
      std::string list;
      for (const std::string& n : known) list += (list.empty() ? "" : ", ") + n;
      std::string rule = "unknown virtual test (known: " + list + ")";
      if (const std::string c = ClosestName(t.test, known); !c.empty()) {
        rule += "; did you mean \"" + c + "\"?";
      }
      issues.push_back({at + "/test", CompactJson(t.test), rule});
      continue;
    }
    std::vector<std::string> metrics;
    for (const MetricInfo& m : test->MetricInfos()) metrics.push_back(m.name);
    if (std::find(metrics.begin(), metrics.end(), t.metric) == metrics.end()) {
      std::string rule = "not a metric " + t.test + " reports (interlock describe " + t.test + ")";
      if (const std::string c = ClosestName(t.metric, metrics); !c.empty()) {
        rule += "; did you mean \"" + c + "\"?";
      }
      issues.push_back({at + "/metric", CompactJson(t.metric), rule});
    }
    for (ConfigIssue& i : CheckTestParameters(TargetStudy(spec, k))) {
      issues.push_back(AtTarget(std::move(i), k, t));
    }
  }
  return issues;
}

void RunMultiTargetCalibration(const StudySpec& spec, TaskRunner& runner, ResultStore& store,
                               Progress& progress, StudyOutcome& outcome) {
  TargetEvaluator evaluator(spec, runner, store, progress);
  const opt::NloptSearch search(ToSearchOptions(spec.search));
  const opt::DesignSpace space = ToDesignSpace(spec);
  opt::Objective objective = [&](const std::vector<double>& x) {
    return evaluator.Value(evaluator.Evaluate(x, "search"));
  };
  const opt::SearchSummary summary = search.Minimize(objective, space, StartPoint(spec), {});
  outcome.termination = summary.message;
  const std::int64_t best = evaluator.best_index();
  if (best >= 0) {
    const EvaluationRecord best_record = store.evaluations().at(static_cast<std::size_t>(best));
    outcome.best_index = best;
    outcome.best_value = best_record.objective;
    outcome.best_point = best_record.point;
    // Central differences about the best point, one-sided where a step would leave the bounds.
    for (std::size_t j = 0; j < spec.design.variables.size(); ++j) {
      const VariableSpec& v = spec.design.variables[j];
      const double x = best_record.point[j];
      const double h = spec.calibrate.jacobian_step * (x != 0.0 ? std::abs(x) : v.upper - v.lower);
      for (const double sign : {-1.0, 1.0}) {
        std::vector<double> p = best_record.point;
        p[j] = x + sign * h;
        if (p[j] < v.lower || p[j] > v.upper) continue;
        evaluator.Evaluate(p, "jacobian");
      }
    }
    store.SetBest(best);
    outcome.termination += fmt::format("; misfit {:.4g} at evaluation {}; Jacobian at it by "
                                       "differences (interlock report: intervals)",
                                       best_record.objective, best);
  }
  outcome.evaluations = evaluator.used();
  outcome.computed = evaluator.computed();
  outcome.reused = evaluator.reused();
}

}  // namespace interlock
