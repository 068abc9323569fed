#include "optimizers/surrogate_search.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "optimizers/doe.h"

namespace interlock::optimizers {
namespace {

// SplitMix64's finalizer (Steele, Lea & Flood 2014): decorrelates the seeds derived from
// (seed, evaluations told, position in the batch), which differ in few bits.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t DerivedSeed(std::uint64_t seed, std::size_t told, std::size_t batch_index) {
  return Mix(Mix(Mix(seed) ^ static_cast<std::uint64_t>(told)) ^
             static_cast<std::uint64_t>(batch_index));
}

}  // namespace

int SurrogateSearchOptions::InitialPoints(std::size_t dimension) const {
  if (initial_points > 0) return initial_points;
  const int d = static_cast<int>(dimension);
  const int automatic = std::clamp(static_cast<int>(std::lround(0.3 * budget)), d + 1, 10 * d);
  return std::min(automatic, budget);
}

void SurrogateSearchOptions::Validate() const {
  if (budget <= 0) {
    throw std::invalid_argument(
        fmt::format("SurrogateSearchOptions.budget is {}; it must be positive", budget));
  }
  if (initial_points < 0 || initial_points > budget) {
    throw std::invalid_argument(fmt::format(
        "SurrogateSearchOptions.initial_points is {}; use 0 (automatic) or 1..budget ({})",
        initial_points, budget));
  }
  if (batch_size < 1) {
    throw std::invalid_argument(
        fmt::format("SurrogateSearchOptions.batch_size is {}; it must be >= 1", batch_size));
  }
  if (fit.max_evaluations_per_start <= 0 || fit.starts.empty()) {
    throw std::invalid_argument(
        "SurrogateSearchOptions.fit needs at least one start and a positive evaluation limit");
  }
  maximizer.Validate();
}

SurrogateSearch::SurrogateSearch(DesignSpace space, SurrogateSearchOptions options,
                                 Feasibility feasible)
    : space_(std::move(space)), options_(std::move(options)), feasible_(std::move(feasible)) {
  space_.Validate();
  if (space_.Dimension() == 0) {
    throw std::invalid_argument("SurrogateSearch: the design space has no variables");
  }
  if (!space_.IsContinuous()) {
    throw std::invalid_argument(
        "SurrogateSearch: every variable must be continuous (a Gaussian process over integer "
        "or categorical levels needs a kernel for them)");
  }
  options_.Validate();
  initial_design_ = InitialDesign();
}

std::vector<std::vector<double>> SurrogateSearch::InitialDesign() const {
  const int count = options_.InitialPoints(space_.Dimension());
  LatinHypercubeOptions lhs;
  lhs.seed = options_.seed;
  if (!feasible_) {
    lhs.points = count;
    return LatinHypercube(space_, lhs);
  }
  // With a feasible region: a Latin hypercube ten times larger, its feasible points, thinned
  // to `count` by the maximin rule (doe.h's recipe).
  lhs.points = 10 * count;
  DesignPoints feasible_points;
  for (const std::vector<double>& point : LatinHypercube(space_, lhs)) {
    if (feasible_(point)) feasible_points.push_back(point);
  }
  if (feasible_points.empty()) {
    throw std::runtime_error(fmt::format(
        "SurrogateSearch: none of {} Latin hypercube points passes the pre-run constraints; "
        "widen the bounds or relax the constraints",
        lhs.points));
  }
  return MaximinSubset(space_, feasible_points, count);
}

std::vector<std::vector<double>> SurrogateSearch::Ask(int q) {
  if (q < 1) throw std::invalid_argument(fmt::format("SurrogateSearch::Ask: q is {}", q));
  const std::size_t told = values_.size();
  const std::size_t wanted = static_cast<std::size_t>(std::min(q, remaining()));
  std::vector<std::vector<double>> batch;
  if (wanted == 0) return batch;
  if (told < initial_design_.size()) {
    for (std::size_t i = told; i < initial_design_.size() && batch.size() < wanted; ++i) {
      batch.push_back(initial_design_[i]);
    }
    return batch;
  }
  GaussianProcess model = FitModel();
  const std::size_t d = space_.Dimension();
  const std::function<bool(const std::vector<double>&)> feasible_unit =
      feasible_ ? std::function<bool(const std::vector<double>&)>(
                      // The clipped point: exactly what Ask returns.
                      [this](const std::vector<double>& u) {
                        return feasible_(space_.Clip(space_.FromUnit(u)));
                      })
                : std::function<bool(const std::vector<double>&)>();
  for (std::size_t k = 0; k < wanted; ++k) {
    const ExpectedImprovementCriterion criterion(model, options_.acquisition);
    AcquisitionMaximizerOptions maximizer = options_.maximizer;
    maximizer.seed = DerivedSeed(options_.seed, told, k);
    const std::optional<std::vector<double>> u = MaximizeAcquisition(
        [&criterion](const std::vector<double>& x) { return criterion(x); }, d, feasible_unit,
        maximizer);
    if (!u) {
      throw std::runtime_error(
          "SurrogateSearch: no candidate point passes the pre-run constraints; widen the bounds "
          "or relax the constraints");
    }
    batch.push_back(space_.Clip(space_.FromUnit(*u)));
    // Kriging believer: the next point of the batch is chosen as if this one had returned the
    // model's own prediction.
    if (k + 1 < wanted) model.AddObservation(*u, model.Predict(*u).mean);
  }
  return batch;
}

void SurrogateSearch::Tell(const std::vector<std::vector<double>>& points,
                           const std::vector<double>& values) {
  if (points.size() != values.size()) {
    throw std::invalid_argument(fmt::format("SurrogateSearch::Tell: {} points but {} values",
                                            points.size(), values.size()));
  }
  std::vector<std::vector<double>> unit;
  for (std::size_t i = 0; i < points.size(); ++i) {
    space_.CheckPoint(points[i], fmt::format("SurrogateSearch::Tell: point {}", i));
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(fmt::format(
          "SurrogateSearch::Tell: value {} is {}; a failed evaluation has no value to tell", i,
          values[i]));
    }
    std::vector<double> u = space_.ToUnit(points[i]);
    for (double& c : u) c = std::clamp(c, 0.0, 1.0);  // rounding at the bounds
    unit.push_back(std::move(u));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    points_.push_back(points[i]);
    unit_points_.push_back(std::move(unit[i]));
    values_.push_back(values[i]);
  }
}

GaussianProcess SurrogateSearch::FitModel() const {
  if (values_.empty()) throw std::logic_error("SurrogateSearch: no evaluations to model");
  GaussianProcess model;
  model.Fit(unit_points_, values_, options_.fit);
  return model;
}

SurrogateRecommendation SurrogateSearch::Recommend() const {
  const GaussianProcess model = FitModel();
  SurrogateRecommendation best;
  double best_mean = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < unit_points_.size(); ++i) {
    const GpPrediction p = model.Predict(unit_points_[i]);
    if (p.mean < best_mean) {
      best_mean = p.mean;
      best.point = points_[i];
      best.predicted_mean = p.mean;
      best.predicted_sd = std::sqrt(p.variance);
    }
  }
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (points_[i] == best.point) {
      sum += values_[i];
      ++count;
    }
  }
  best.observed_mean = sum / count;
  best.observations = count;
  return best;
}

SurrogateResult SurrogateSearch::Minimize(const Objective& objective, int budget) {
  if (!values_.empty()) {
    throw std::logic_error(
        "SurrogateSearch::Minimize: the budget can only be changed before the first Tell");
  }
  SurrogateSearchOptions options = options_;
  options.budget = budget;
  options.Validate();
  options_ = std::move(options);
  initial_design_ = InitialDesign();
  return Minimize(objective);
}

SurrogateResult SurrogateSearch::Minimize(const Objective& objective) {
  while (!done()) {
    const std::vector<std::vector<double>> batch = Ask(options_.batch_size);
    if (batch.empty()) break;
    std::vector<double> values;
    values.reserve(batch.size());
    for (const std::vector<double>& point : batch) values.push_back(objective(point));
    Tell(batch, values);
  }
  SurrogateResult result;
  if (!values_.empty()) result.recommendation = Recommend();
  result.points = points_;
  result.values = values_;
  return result;
}

}  // namespace interlock::optimizers
