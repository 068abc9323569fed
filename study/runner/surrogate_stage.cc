#include "study/runner/surrogate_stage.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>
#include <stdexcept>

#include "study/runner/study_design.h"

namespace interlock {
namespace {

namespace opt = interlock::optimizers;

opt::Feasibility FeasibilityOf(const PrerunConstraints& prerun) {
  if (prerun.empty()) return {};
  return [&prerun](const std::vector<double>& x) { return prerun.Why(x).empty(); };
}

}  // namespace

opt::SurrogateSearchOptions ToSurrogateOptions(const StudySpec& spec) {
  opt::SurrogateSearchOptions o;
  const int study_design = spec.search.initial_design.points;
  o.budget = study_design + spec.search.maxeval;
  o.initial_points = study_design;  // 0: the optimizer's automatic size, within maxeval
  o.batch_size = spec.search.batch;
  o.seed = spec.search.seed;
  o.acquisition = opt::AcquisitionFromName(spec.search.acquisition);
  return o;
}

opt::DesignPoints SurrogateInitialDesign(const StudySpec& spec, const PrerunConstraints& prerun) {
  if (spec.search.initial_design.points > 0) return InitialDesign(spec, prerun);
  opt::SurrogateSearch search(ToDesignSpace(spec), ToSurrogateOptions(spec), FeasibilityOf(prerun));
  const opt::SurrogateSearchOptions& o = search.options();
  return search.Ask(o.InitialPoints(search.space().Dimension()));
}

void CheckSurrogateConstraints(const StudySpec& spec, const PrerunConstraints& prerun,
                               std::vector<ConfigIssue>& issues) {
  if (!UsesSurrogateSearch(spec.search)) return;
  for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
    if (prerun.Covers(c)) continue;
    issues.push_back({"/search/constraints/" + std::to_string(c) + "/metric",
                      "\"" + spec.search.constraints[c].metric + "\"",
                      "gp_ei takes only constraints on the test's estimates, known before a "
                      "run; a constraint on a measured metric needs an NLopt algorithm "
                      "(LN_COBYLA, GN_ISRES, GN_AGS or AUGLAG)"});
  }
}

double FailedStandIn(const std::vector<double>& ok_values) {
  const auto [lo, hi] = std::minmax_element(ok_values.begin(), ok_values.end());
  return *hi + std::max(0.1 * (*hi - *lo), 1e-9 * (1.0 + std::abs(*hi)));
}

namespace {

// What the optimizer minimizes for a record that ran: the objective, negated for maximization
// (Evaluator::MinimizedValue's rule, which a replay without an Evaluator must match).
double MinimizedObjective(const StudySpec& spec, const EvaluationRecord& r) {
  const bool maximize = spec.kind != StudyKind::kCalibrate && spec.objective &&
                        spec.objective->sense == ObjectiveSense::kMaximize;
  return maximize ? -r.objective : r.objective;
}

}  // namespace

SurrogateReplay DriveSurrogateSearch(const StudySpec& spec, const PrerunConstraints& prerun,
                                     const ResultStore& store, const SurrogateBatch& evaluate) {
  const opt::DesignSpace space = ToDesignSpace(spec);
  const opt::SurrogateSearchOptions options = ToSurrogateOptions(spec);
  const int initial_points = options.InitialPoints(space.Dimension());
  std::vector<std::vector<double>> points;  // every evaluation, in order
  std::vector<std::int64_t> indices;        // their store records
  bool complete = true;
  auto record = [&](std::size_t k) -> const EvaluationRecord& {
    return store.evaluations().at(static_cast<std::size_t>(indices[k]));
  };
  // The search as it stands after `points`: built anew and told everything, failures as the
  // stand-in of the values so far (it moves as they do; a replay computes the same ones).
  auto searched = [&]() {
    opt::SurrogateSearch search(space, options, FeasibilityOf(prerun));
    if (points.empty()) return search;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> values, ok_values;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const bool ok = record(k).status == EvaluationStatus::kOk;
      values.push_back(ok ? MinimizedObjective(spec, record(k)) : nan);
      if (ok) ok_values.push_back(values.back());
    }
    // Before any success only the initial design is handed out, which needs no values.
    const double stand_in = ok_values.empty() ? 0.0 : FailedStandIn(ok_values);
    for (double& v : values) {
      if (std::isnan(v)) v = stand_in;
    }
    search.Tell(points, values);
    return search;
  };
  auto any_ok = [&]() {
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (record(k).status == EvaluationStatus::kOk) return true;
    }
    return false;
  };
  // Runs a batch; false when `evaluate` stopped short (what it answered is kept).
  auto run = [&](const std::vector<std::vector<double>>& batch, const std::string& phase) {
    const std::vector<std::int64_t> batch_indices = evaluate(batch, phase);
    const std::size_t n = std::min(batch.size(), batch_indices.size());
    points.insert(points.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
    indices.insert(indices.end(), batch_indices.begin(),
                   batch_indices.begin() + static_cast<std::ptrdiff_t>(n));
    return n == batch.size();
  };

  if (spec.search.initial_design.points > 0) complete = run(InitialDesign(spec, prerun), "design");
  while (complete) {
    const int told = static_cast<int>(points.size());
    if (told >= initial_points && !any_ok()) {
      throw std::runtime_error(fmt::format(
          "gp_ei: all {} evaluations of the initial design failed or were skipped, so there is "
          "nothing to model; look at their messages in the store (interlock report)", told));
    }
    opt::SurrogateSearch search = searched();
    if (search.done()) break;
    const std::vector<std::vector<double>> batch = search.Ask(options.batch_size);
    if (batch.empty()) break;
    complete = run(batch, told < initial_points ? "design" : "search");
  }
  return {searched(), indices, complete};
}

SurrogateReplay ReplaySurrogateSearch(const StudySpec& spec, const PrerunConstraints& prerun,
                                      const ResultStore& store) {
  // The screening records by point: an evaluation the study ran is found by its point's bits,
  // as the Evaluator finds it on resume (the replicate seeds are a function of the point).
  std::map<std::vector<double>, std::int64_t> screened;
  for (const EvaluationRecord& r : store.evaluations()) {
    if (!IsConfirmationPhase(r.phase)) screened.emplace(r.point, r.index);
  }
  return DriveSurrogateSearch(
      spec, prerun, store,
      [&screened](const std::vector<std::vector<double>>& batch, const std::string&) {
        std::vector<std::int64_t> found;
        for (const std::vector<double>& x : batch) {
          const auto it = screened.find(x);
          if (it == screened.end()) break;
          found.push_back(it->second);
        }
        return found;
      });
}

std::vector<std::int64_t> RankByPosteriorMean(const SurrogateReplay& replay,
                                              const ResultStore& store) {
  const opt::SurrogateSearch& search = replay.search;
  if (search.evaluations() == 0) return {};
  const opt::GaussianProcess model = search.FitModel();
  std::vector<std::pair<double, std::int64_t>> ranked;  // (posterior mean, store index)
  std::set<std::int64_t> seen;
  for (std::size_t k = 0; k < replay.indices.size(); ++k) {
    const std::int64_t index = replay.indices[k];
    const EvaluationRecord& r = store.evaluations().at(static_cast<std::size_t>(index));
    if (r.status != EvaluationStatus::kOk || !seen.insert(index).second) continue;
    std::vector<double> u = search.space().ToUnit(search.points()[k]);
    for (double& c : u) c = std::clamp(c, 0.0, 1.0);  // as SurrogateSearch::Tell does
    ranked.emplace_back(model.Predict(u).mean, index);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::int64_t> out;
  for (const auto& [mean, index] : ranked) out.push_back(index);
  return out;
}

SurrogateStageResult RunSurrogateStage(const StudySpec& spec, Evaluator& evaluator,
                                       const PrerunConstraints& prerun, const ResultStore& store) {
  const SurrogateReplay replay = DriveSurrogateSearch(
      spec, prerun, store,
      [&evaluator](const std::vector<std::vector<double>>& batch, const std::string& phase) {
        return evaluator.EvaluateBatch(batch, phase);
      });
  const opt::SurrogateSearch& search = replay.search;
  SurrogateStageResult result;
  result.ranked = RankByPosteriorMean(replay, store);
  const opt::SurrogateRecommendation rec = search.Recommend();
  for (std::size_t k = 0; k < replay.indices.size(); ++k) {
    const EvaluationRecord& r = store.evaluations().at(static_cast<std::size_t>(replay.indices[k]));
    if (search.points()[k] == rec.point && r.status == EvaluationStatus::kOk) {
      result.best_index = replay.indices[k];
      break;
    }
  }
  const double sign = spec.objective && spec.objective->sense == ObjectiveSense::kMaximize ? -1 : 1;
  std::string observed_best;
  const EvaluationRecord* lowest = evaluator.best();
  if (lowest && lowest->index != result.best_index) {
    observed_best = fmt::format(
        "; not the lowest observed value (evaluation {}: {:.6g}), which among noisy draws is "
        "mostly the luckiest", lowest->index, lowest->objective);
  }
  if (result.best_index < 0) {
    // The model's lowest mean sits at a failed or skipped point (its stand-in value): no design
    // that ran can be named by it.
    result.best_index = evaluator.best_index();
    result.termination = fmt::format(
        "gp_ei: {} evaluations (budget spent); the surrogate's lowest posterior mean is at a "
        "failed or skipped design, so the best is the lowest observed value", search.evaluations());
    return result;
  }
  result.termination = fmt::format(
      "gp_ei: {} evaluations (budget spent); best by the surrogate's posterior mean among the "
      "evaluated designs: evaluation {} (predicted {:.6g} +- {:.3g}, observed {:.6g} over {} "
      "evaluation(s)){}",
      search.evaluations(), result.best_index, sign * rec.predicted_mean, rec.predicted_sd,
      sign * rec.observed_mean, rec.observations, observed_best);
  return result;
}

}  // namespace interlock
