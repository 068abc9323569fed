#include "study/runner/study_runner.h"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <limits>
#include <optional>
#include <set>

#include "optimizers/doe.h"
#include "optimizers/nlopt_search.h"
#include "study/protocols/registry.h"
#include "study/runner/design_space_check.h"
#include "study/runner/evaluator.h"
#include "study/runner/multi_target_calibration.h"
#include "study/runner/prerun_constraints.h"
#include "study/runner/progress.h"
#include "study/runner/study_design.h"
#include "study/runner/surrogate_stage.h"
#include "study/runner/task_runner.h"
#include "study/version.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

namespace opt = interlock::optimizers;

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

}  // namespace

opt::DesignPoints SweepPoints(const StudySpec& spec) {
  const opt::DesignSpace space = ToDesignSpace(spec);
  if (spec.sweep.method == SweepMethod::kGrid) return opt::FullFactorial(space, spec.sweep.levels);
  opt::LatinHypercubeOptions lhs;
  lhs.points = spec.sweep.points;
  lhs.seed = spec.sweep.seed;
  return opt::LatinHypercube(space, lhs);
}

std::vector<PlannedPoint> PlannedPoints(const StudySpec& spec) {
  std::vector<PlannedPoint> planned;
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  if (!test) return planned;
  // A single run and a sweep's points are known in full before anything runs: their estimates
  // (a run's cost above all) are the study's size.
  if (spec.kind == StudyKind::kSingle || spec.kind == StudyKind::kSweep) {
    const opt::DesignPoints points =
        spec.kind == StudyKind::kSingle ? opt::DesignPoints{{}} : SweepPoints(spec);
    for (const std::vector<double>& x : points) {
      PlannedPoint p;
      p.phase = spec.kind == StudyKind::kSingle ? "single" : "sweep";
      p.point = x;
      p.estimates = test->Estimate(ParametersAt(spec, x));
      planned.push_back(std::move(p));
    }
    return planned;
  }
  if (spec.kind != StudyKind::kOptimize && spec.kind != StudyKind::kCalibrate) return planned;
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
  if (UsesSurrogateSearch(spec.search)) {
    // The rest is proposed as the search goes.
    for (const std::vector<double>& x : SurrogateInitialDesign(spec, prerun)) add("design", x);
  } else if (spec.search.initial_design.points > 0) {
    for (const std::vector<double>& x : InitialDesign(spec, prerun)) add("design", x);
  } else {
    add("start", StartPoint(spec));
  }
  if (spec.kind == StudyKind::kOptimize) {
    for (const ReferenceDesignSpec& ref : spec.confirm.references)
      add("reference:" + ref.name, ref.point);
  }
  return planned;
}

namespace {

// The metric a study optimizes, calibrates or (single, sweep) reports first.
std::string StudyMetric(const StudySpec& spec, const VirtualTest& test) {
  if (spec.kind == StudyKind::kCalibrate) return spec.calibrate.metric;
  return spec.objective ? spec.objective->metric : test.Metrics().front();
}

// The metric checks of CheckBeforeRun: the names the study uses against what the test reports
// or estimates, and against what it will report with these parameters.
class MetricChecks {
 public:
  MetricChecks(const StudySpec& spec, const VirtualTest& test, std::vector<ConfigIssue>& issues)
      : spec_(spec), test_(test), issues_(issues) {}

  bool Known(const std::string& m) const {
    for (const std::string& k : test_.Metrics()) {
      if (k == m) return true;
    }
    return false;
  }

  void RequireReported(const std::string& pointer, const std::string& metric) {
    if (Known(metric)) return;
    std::string list;
    for (const std::string& k : test_.Metrics()) list += (list.empty() ? "" : ", ") + k;
    issues_.push_back(
        {pointer, "\"" + metric + "\"",
         "the test '" + spec_.test.name + "' reports no such metric (it reports: " + list + ")"});
  }

  void RequireConstraintMetrics() {
    const std::vector<std::string> estimates = test_.Estimates();
    for (std::size_t c = 0; c < spec_.search.constraints.size(); ++c) {
      const std::string& m = spec_.search.constraints[c].metric;
      if (Known(m) || std::find(estimates.begin(), estimates.end(), m) != estimates.end()) {
        continue;
      }
      std::string list;
      for (const std::string& k : estimates) list += (list.empty() ? "" : ", ") + k;
      issues_.push_back(
          {"/search/constraints/" + std::to_string(c) + "/metric", "\"" + m + "\"",
           "the test reports no such metric" +
               (list.empty() ? std::string() : " nor estimates it (estimates: " + list + ")")});
    }
  }

  // Metrics the test has but will not report with these parameters (a benefit over a twin
  // that is not run): refused now rather than failing every evaluation.
  void RequireAvailable(const std::string& pointer, const std::string& m,
                        const nlohmann::json& parameters) {
    if (!Known(m)) return;
    if (const std::string why = test_.MetricUnavailable(parameters, m); !why.empty()) {
      issues_.push_back({pointer, "\"" + m + "\"", why});
    }
  }

 private:
  const StudySpec& spec_;
  const VirtualTest& test_;
  std::vector<ConfigIssue>& issues_;
};

// The confirmation stage's parameters and metric (optimize studies with a confirm section).
void CheckConfirmation(const StudySpec& spec, const VirtualTest& test,
                       const nlohmann::json& initial_parameters, const std::string& metric,
                       const std::string& metric_pointer, MetricChecks& metrics,
                       std::vector<ConfigIssue>& issues) {
  nlohmann::json confirm_parameters = initial_parameters;
  confirm_parameters.merge_patch(spec.confirm.parameters);
  // Only what the confirmation's parameters add: an issue of the screening parameters
  // shows up again here, and is already listed.
  const std::size_t screening_issues = issues.size();
  for (ConfigIssue& i : test.Check(confirm_parameters, "/confirm/parameters")) {
    bool repeated = false;
    for (std::size_t k = 0; k < screening_issues; ++k) {
      repeated = repeated || (issues[k].rule == i.rule && issues[k].value == i.value);
    }
    if (!repeated) issues.push_back(std::move(i));
  }
  const std::string confirm_metric = spec.confirm.metric.empty() ? metric : spec.confirm.metric;
  if (!metrics.Known(confirm_metric)) {
    issues.push_back({"/confirm/metric", "\"" + confirm_metric + "\"",
                      "the test '" + spec.test.name + "' reports no such metric"});
  }
  metrics.RequireAvailable(spec.confirm.metric.empty() ? metric_pointer : "/confirm/metric",
                           confirm_metric, confirm_parameters);
}

// The issue for pre-run constraint c when no sampled design meets the constraints: the closest
// design sampled, or that the test estimates nothing for it.
ConfigIssue UnmetConstraintIssue(const StudySpec& spec, const PrerunConstraints& prerun,
                                 const opt::DesignPoints& sample, std::size_t c) {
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
  return {"/search/constraints/" + std::to_string(c), PrerunConstraints::Bounds(cs),
          where.empty() ? "the test gives no estimate of " + cs.metric + " in the design space"
                        : fmt::format("no design within the bounds meets it (of {} designs "
                                      "sampled, corners included): the closest is {} = {:.6g} "
                                      "at {}; widen the bound or move the design bounds",
                                      sample.size(), cs.metric, prerun.Value(c, where), at)};
}

// Pre-run constraints of an optimize study: some design within the bounds must meet them all,
// and a search without an initial design must start at a design that does.
void CheckPrerunFeasibility(const StudySpec& spec, const PrerunConstraints& prerun,
                            std::vector<ConfigIssue>& issues) {
  if (spec.kind != StudyKind::kOptimize || prerun.empty()) return;
  const opt::DesignPoints sample = FeasibilitySample(spec);
  bool any = false;
  for (const std::vector<double>& x : sample) any = any || prerun.Why(x).empty();
  if (!any) {
    for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
      if (prerun.Covers(c)) issues.push_back(UnmetConstraintIssue(spec, prerun, sample, c));
    }
    if (issues.empty()) {
      issues.push_back({"/search/constraints", "",
                        "no sampled design meets all the constraints "
                        "together, though each alone can be met"});
    }
  } else if (spec.search.initial_design.points == 0 && !UsesSurrogateSearch(spec.search)) {
    if (const std::string why = prerun.Why(StartPoint(spec)); !why.empty()) {
      issues.push_back({"/design/variables", "the start point",
                        why + ": move the variables' `initial` values, or add "
                              "/search/initial_design so that the search starts from its best"});
    }
  }
}

}  // namespace

void CheckBeforeRun(const StudySpec& spec) {
  if (!spec.calibrate.targets.empty()) {
    if (std::vector<ConfigIssue> issues = CheckCalibrationTargets(spec); !issues.empty()) {
      throw ConfigError("", std::move(issues));
    }
    return;
  }
  // The test, the variables' paths, and the test's Check() at the start point and at every
  // value of every design variable (design_space_check.h).
  std::vector<ConfigIssue> issues = CheckTestParameters(spec);
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  if (!test) throw ConfigError("", issues);
  const nlohmann::json initial_parameters = ParametersAt(spec, StartPoint(spec));
  const std::string metric = StudyMetric(spec, *test);
  const std::string metric_pointer =
      spec.kind == StudyKind::kCalibrate ? "/calibrate/metric" : "/objective/metric";
  MetricChecks metrics(spec, *test, issues);
  metrics.RequireReported(metric_pointer, metric);
  metrics.RequireConstraintMetrics();
  metrics.RequireAvailable(metric_pointer, metric, initial_parameters);
  for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
    metrics.RequireAvailable("/search/constraints/" + std::to_string(c) + "/metric",
                             spec.search.constraints[c].metric, initial_parameters);
  }
  if (spec.kind == StudyKind::kOptimize && spec.confirm.best + spec.confirm.references.size() > 0) {
    CheckConfirmation(spec, *test, initial_parameters, metric, metric_pointer, metrics, issues);
  }
  if (!issues.empty()) throw ConfigError("", issues);

  const PrerunConstraints prerun(spec, *test);
  CheckSurrogateConstraints(spec, prerun, issues);
  if (!issues.empty()) throw ConfigError("", issues);
  CheckPrerunFeasibility(spec, prerun, issues);
  if (!issues.empty()) throw ConfigError("", issues);
}

namespace {

Provenance MakeProvenance(const StudySpec& spec, const RunnerOptions& options) {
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
  return provenance;
}

// The evaluations the progress line counts towards: the sweep's points, or the search's
// budget plus the confirmation stage; 1 for a single run.
std::int64_t PlannedEvaluations(const StudySpec& spec, const opt::DesignPoints& sweep_points) {
  if (spec.kind == StudyKind::kSweep) return static_cast<std::int64_t>(sweep_points.size());
  if (spec.kind != StudyKind::kOptimize && spec.kind != StudyKind::kCalibrate) return 1;
  std::int64_t planned = spec.search.initial_design.points + spec.search.maxeval;
  if (spec.kind == StudyKind::kOptimize) {
    planned += spec.confirm.best + static_cast<std::int64_t>(spec.confirm.references.size());
  }
  // A multi-target calibration also steps every variable both ways for its Jacobian (at most
  // 2 evaluations per variable, fewer at a bound).
  if (spec.kind == StudyKind::kCalibrate && !spec.calibrate.targets.empty()) {
    planned += 2 * static_cast<std::int64_t>(spec.design.variables.size());
  }
  return planned;
}

// Constraints: c(x) = metric - upper <= 0 and lower - metric <= 0, from the same evaluation;
// those on the test's estimates from the estimate alone.
std::vector<opt::Constraint> SearchConstraints(const StudySpec& spec,
                                               const PrerunConstraints& prerun,
                                               Evaluator& evaluator) {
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
  return constraints;
}

// Whether an evaluation meets every constraint: the best must, and so must the designs the
// confirmation stage picks.
std::function<bool(const EvaluationRecord&)> FeasibleRule(const StudySpec& spec,
                                                          const PrerunConstraints& prerun) {
  return [&spec, &prerun](const EvaluationRecord& r) {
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
}

// An optimize or calibrate study's NLopt search (after its initial design, when it has one);
// sets outcome.termination and, for a calibration, outcome.target_met.
void RunNloptSearch(const StudySpec& spec, const std::string& metric, Evaluator& evaluator,
                    const PrerunConstraints& prerun,
                    const std::vector<opt::Constraint>& constraints, StudyOutcome& outcome) {
  const bool calibrate = spec.kind == StudyKind::kCalibrate;
  const double target = spec.calibrate.target;
  std::vector<double> x0 = StartPoint(spec);
  if (spec.search.initial_design.points > 0) {
    evaluator.EvaluateBatch(InitialDesign(spec, prerun), "design");
    if (evaluator.best()) x0 = evaluator.best()->point;
  }
  opt::SearchOptions search_options = ToSearchOptions(spec.search);
  if (!calibrate) {
    search_options.describe_value = [&evaluator](double minimized) {
      return evaluator.MinimizedValueText(minimized);
    };
  }
  const opt::NloptSearch search(search_options);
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
  const opt::SearchSummary summary =
      search.Minimize(objective, ToDesignSpace(spec), x0, constraints);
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
}

// What the evaluators of a study did, summed over the screening and confirmation stages.
struct EvaluationTally {
  std::int64_t used = 0;
  std::int64_t computed = 0;
  std::int64_t reused = 0;
  std::int64_t replicates_reused = 0;
  std::int64_t replicates_from_cache = 0;
  double test_seconds = 0.0;

  void Add(const Evaluator& e) {
    used += e.used();
    computed += e.computed();
    reused += e.reused();
    replicates_reused += e.replicates_reused();
    replicates_from_cache += e.replicates_from_cache();
    test_seconds += e.test_seconds();
  }
};

// The best distinct screened designs that ran, met every constraint and succeeded, best first:
// by their observed means, or, for gp_ei, in `model_ranking`'s order (the surrogate's posterior
// mean: among noisy draws the lowest observed means are mostly the luckiest).
std::vector<std::vector<double>> ConfirmationCandidates(
    const StudySpec& spec, const ResultStore& store, const Evaluator& screening,
    const std::function<bool(const EvaluationRecord&)>& feasible,
    const std::vector<std::int64_t>& model_ranking) {
  std::vector<const EvaluationRecord*> ranked;
  std::set<std::vector<double>> seen_points;
  for (const EvaluationRecord& r : store.evaluations()) {
    if (IsConfirmationPhase(r.phase) || r.status != EvaluationStatus::kOk) continue;
    if (feasible(r) && seen_points.insert(r.point).second) ranked.push_back(&r);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [&](const EvaluationRecord* a, const EvaluationRecord* b) {
                     return screening.MinimizedValue(*a) < screening.MinimizedValue(*b);
                   });
  if (!model_ranking.empty()) {
    ranked.clear();
    for (std::int64_t i : model_ranking) {
      const EvaluationRecord& r = store.evaluations().at(static_cast<std::size_t>(i));
      if (feasible(r)) ranked.push_back(&r);
    }
  }
  std::vector<std::vector<double>> points;
  for (std::size_t k = 0; k < ranked.size() && k < static_cast<std::size_t>(spec.confirm.best);
       ++k) {
    points.push_back(ranked[k]->point);
  }
  return points;
}

// The confirmation stage (multi-fidelity): the best screened designs, and the reference
// designs, again at the confirmation's parameters and replicates. The best confirmed design
// becomes the study's best.
void RunConfirmation(const StudySpec& spec, const std::string& metric, bool maximize,
                     TaskRunner& runner, ResultStore& store, Progress& progress,
                     const Evaluator& screening,
                     const std::function<bool(const EvaluationRecord&)>& feasible,
                     EvaluationTally& tally, StudyOutcome& outcome, std::string& best_text,
                     const std::vector<std::int64_t>& model_ranking) {
  StudySpec confirm_spec = spec;
  confirm_spec.document["test"]["parameters"].merge_patch(spec.confirm.parameters);
  confirm_spec.test.parameters = confirm_spec.document["test"]["parameters"];
  if (spec.confirm.replicates > 0) confirm_spec.replicates.count = spec.confirm.replicates;
  const std::string confirm_metric = spec.confirm.metric.empty() ? metric : spec.confirm.metric;
  Evaluator confirmer(confirm_spec, runner, store, confirm_metric, maximize, progress);
  confirmer.set_progress_offset(tally.used);
  confirmer.set_cache(screening.cache());
  std::vector<std::vector<double>> points =
      ConfirmationCandidates(spec, store, screening, feasible, model_ranking);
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
    const EvaluationRecord& r = store.evaluations().at(static_cast<std::size_t>(indices[k]));
    if (r.status != EvaluationStatus::kOk) continue;
    if (!best || confirmer.MinimizedValue(r) < confirmer.MinimizedValue(*best)) best = &r;
  }
  tally.Add(confirmer);
  if (best) {
    outcome.best_index = best->index;
    outcome.best_value = best->objective;
    outcome.best_point = best->point;
    best_text = fmt::format("{} (evaluation {}, confirmed)",
                            confirmer.ObjectiveText(best->objective), best->index);
    store.SetBest(best->index);
  }
  outcome.termination += fmt::format(
      "; confirmed {} design(s) and {} reference(s) at the "
      "confirmation fidelity",
      candidates, spec.confirm.references.size());
}

}  // namespace

StudyOutcome RunStudy(const StudySpec& given, const std::string& config_text,
                      const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const StudySpec spec = WithRunDefaults(given, options);
  CheckBeforeRun(spec);
  std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  const bool calibrate = spec.kind == StudyKind::kCalibrate;
  const std::string metric = StudyMetric(spec, *test);

  std::unique_ptr<ResultStore> store = ResultStore::Open(
      options.out_dir, config_text, spec.name, MakeProvenance(spec, options), options.mode);
  // A repair made at open (a short journal rebuilt from results.h5) is said, never silent.
  if (!store->open_note().empty()) std::fprintf(stderr, "%s\n", store->open_note().c_str());

  const bool maximize =
      !calibrate && spec.objective && spec.objective->sense == ObjectiveSense::kMaximize;
  opt::DesignPoints sweep_points;
  if (spec.kind == StudyKind::kSweep) sweep_points = SweepPoints(spec);
  Progress progress(spec.name, PlannedEvaluations(spec, sweep_points), options.quiet,
                    options.progress, options.progress_interval_s);
  LocalTaskRunner local_runner(options.jobs);
  TaskRunner& runner = options.task_runner ? *options.task_runner : local_runner;
  if (!spec.calibrate.targets.empty()) {
    StudyOutcome outcome;
    RunMultiTargetCalibration(spec, runner, *store, progress, outcome);
    store->Finish(NowIso8601());
    progress.Finish(outcome.evaluations, fmt::format("misfit {:.4g}", outcome.best_value));
    outcome.metric = "misfit";
    outcome.store_path = store->path();
    outcome.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return outcome;
  }
  Evaluator evaluator(spec, runner, *store, metric, maximize, progress);
  std::optional<EvaluationCache> cache;
  if (!options.cache_dir.empty()) evaluator.set_cache(&cache.emplace(options.cache_dir));

  // A point that breaks a constraint on the test's estimates is not run (recorded as skipped).
  const PrerunConstraints prerun(spec, *test);
  if (!prerun.empty()) {
    evaluator.set_prerun([&prerun](const std::vector<double>& x) { return prerun.Why(x); });
  }
  const std::vector<opt::Constraint> constraints = SearchConstraints(spec, prerun, evaluator);
  const std::function<bool(const EvaluationRecord&)> feasible = FeasibleRule(spec, prerun);
  evaluator.set_feasible(feasible);

  StudyOutcome outcome;
  outcome.metric = metric;
  std::int64_t surrogate_best = -1;  // gp_ei's recommendation, when it ran
  std::vector<std::int64_t> surrogate_ranked;  // and its designs by posterior mean
  switch (spec.kind) {
    case StudyKind::kSingle:
      evaluator.Evaluate(StartPoint(spec), "single");
      break;
    case StudyKind::kSweep:
      evaluator.EvaluateBatch(sweep_points, "sweep");
      break;
    case StudyKind::kOptimize:
    case StudyKind::kCalibrate:
      if (calibrate) {
        // Relative distance to the target; the search stops once within tolerance.
        evaluator.set_score([target = spec.calibrate.target, metric](const EvaluationRecord& r) {
          return std::abs(Evaluator::MetricMean(r, metric) - target) / std::abs(target);
        });
      }
      if (UsesSurrogateSearch(spec.search)) {
        const SurrogateStageResult stage = RunSurrogateStage(spec, evaluator, prerun, *store);
        outcome.termination = stage.termination;
        surrogate_best = stage.best_index;
        surrogate_ranked = stage.ranked;
      } else {
        RunNloptSearch(spec, metric, evaluator, prerun, constraints, outcome);
      }
      break;
  }
  if (const EvaluationRecord* best = evaluator.best()) {
    outcome.best_index = best->index;
    outcome.best_value = calibrate ? Evaluator::MetricMean(*best, metric) : best->objective;
    outcome.best_point = best->point;
  }
  EvaluationTally tally;
  tally.Add(evaluator);
  std::string best_text = evaluator.BestText();
  if (surrogate_best >= 0) {
    // gp_ei's best is the design its model rates best, not the luckiest draw.
    const EvaluationRecord& best =
        store->evaluations().at(static_cast<std::size_t>(surrogate_best));
    outcome.best_index = best.index;
    outcome.best_value = best.objective;
    outcome.best_point = best.point;
    best_text = fmt::format("{} (evaluation {}, by the surrogate)",
                            evaluator.ObjectiveText(best.objective), best.index);
    store->SetBest(best.index);
  }
  if (spec.kind == StudyKind::kOptimize &&
      (spec.confirm.best > 0 || !spec.confirm.references.empty())) {
    RunConfirmation(spec, metric, maximize, runner, *store, progress, evaluator, feasible, tally,
                    outcome, best_text, surrogate_ranked);
  }
  store->Finish(NowIso8601());
  if (tally.replicates_from_cache > 0) {
    best_text = fmt::format("{}; {} replicate(s) from cache",
                            best_text.empty() ? "none" : best_text, tally.replicates_from_cache);
  }
  progress.Finish(tally.used, best_text);
  outcome.evaluations = tally.used;
  outcome.computed = tally.computed;
  outcome.reused = tally.reused;
  outcome.replicates_reused = tally.replicates_reused;
  outcome.replicates_from_cache = tally.replicates_from_cache;
  outcome.store_path = store->path();
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.framework_seconds = outcome.wall_seconds - tally.test_seconds;
  return outcome;
}

}  // namespace interlock
