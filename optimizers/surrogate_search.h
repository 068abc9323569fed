// SurrogateSearch: a noise-aware Bayesian-optimization search (efficient global optimization,
// Jones, Schonlau & Welch 1998) over a continuous DesignSpace, for expensive noisy objectives
// such as a DEM measurement.
//
// Loop: a space-filling initial design; then, every round, a GaussianProcess
// (gaussian_process.h: Matérn-5/2, a nugget for the noise, maximum-likelihood hyperparameters)
// fitted to every evaluation so far, and the next points where an expected-improvement
// criterion (expected_improvement.h: augmented EI by default) is largest
// (acquisition_maximizer.h: Latin hypercube candidates, then LN_BOBYQA).
//
// Batches: Ask(q) proposes q points for parallel evaluation by the kriging believer
// (Ginsbourger, Le Riche & Carraro 2010, "Kriging is well-suited to parallelize optimization",
// in Computational Intelligence in Expensive Optimization Problems, Springer, pp. 131-162):
// after choosing a point the model "believes" its own prediction there, i.e. it is conditioned
// on a fantasy observation y = mu(x) under the same hyperparameters, which leaves the mean
// unchanged and shrinks the variance around x, so that the next maximization of the criterion
// goes elsewhere.
//
// Ask/tell: the caller evaluates (threads, MPI ranks, the study's replicates and cache are
// its business) and reports back with Tell. Ask is a pure function of the space, the options,
// the feasibility test and the evaluations told so far, in order: no random state is kept
// between calls (every seed is derived from options.seed and the number of evaluations told),
// so that
//  - two searches with the same seed and the same values propose the same points, bit for bit;
//  - a search is resumed by constructing a new one and telling it the stored evaluations in
//    their original order; it then proposes what the interrupted one would have;
//  - calling Ask twice without a Tell in between gives the same points again (points asked but
//    not yet told are not remembered: tell them before asking for more).
// The first initial-design-size evaluations told are taken to be the initial design's (Ask
// hands them out in order); Tell does not check that they are.
//
// Pre-run constraints: `feasible` (in the space's units) is evaluated before a point is
// proposed, for the initial design and for every candidate of the acquisition; a point it
// rejects is never returned by Ask.
//
// The recommendation accounts for noise: among the evaluated points, the one with the lowest
// posterior mean, not the one with the lowest observed value (which, among many noisy draws,
// is mostly the luckiest draw).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "optimizers/acquisition_maximizer.h"
#include "optimizers/design_space.h"
#include "optimizers/expected_improvement.h"
#include "optimizers/gaussian_process.h"
#include "optimizers/nlopt_search.h"

namespace interlock::optimizers {

// A pre-run feasibility test at a point in the space's units: true when the point may be run.
using Feasibility = std::function<bool(const std::vector<double>&)>;

struct SurrogateSearchOptions {
  // Total number of objective evaluations, initial design included (> 0). Ask returns no more
  // than what is left of it.
  int budget = 30;
  // Size of the initial design; 0 = automatic: 30 % of the budget, at least dimension + 1 (a
  // model needs that many to see a slope along every variable) and at most 10 x dimension
  // (Jones et al.'s rule, beyond which a space-filling design spends what the model could
  // aim); never more than the budget. Must not exceed the budget.
  int initial_points = 0;
  // Points per Ask in Minimize (q >= 1): set it to the number of evaluations that run at once.
  int batch_size = 1;
  // Seeds the initial Latin hypercube and every acquisition maximization.
  std::uint64_t seed = 1;
  Acquisition acquisition = Acquisition::kAugmentedExpectedImprovement;
  GpFitOptions fit;                        // likelihood maximization (gaussian_process.h)
  AcquisitionMaximizerOptions maximizer;  // its seed is replaced by one derived from `seed`

  // The initial design size in effect for a space of `dimension` variables.
  int InitialPoints(std::size_t dimension) const;
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

// The point a search recommends, with what the model says of it.
struct SurrogateRecommendation {
  std::vector<double> point;    // an evaluated point, in the space's units
  double predicted_mean = 0.0;  // posterior mean there [objective's unit]
  double predicted_sd = 0.0;    // posterior standard deviation of the mean there
  double observed_mean = 0.0;   // mean of the values told at exactly this point
  int observations = 0;         // how many values were told at exactly this point
};

struct SurrogateResult {
  SurrogateRecommendation recommendation;
  std::vector<std::vector<double>> points;  // every evaluation, in order
  std::vector<double> values;
};

class SurrogateSearch {
 public:
  // `space` must be valid, non-empty and continuous; throws std::invalid_argument otherwise or
  // for bad options.
  SurrogateSearch(DesignSpace space, SurrogateSearchOptions options, Feasibility feasible = {});

  const DesignSpace& space() const { return space_; }
  const SurrogateSearchOptions& options() const { return options_; }

  // Up to q (>= 1) points to evaluate next, in the space's units. Fewer than q while handing
  // out the last points of the initial design (the model needs them all first) or when the
  // budget is nearly spent; none once it is spent. Throws std::runtime_error when the
  // feasibility test rejects every candidate.
  std::vector<std::vector<double>> Ask(int q);
  // Reports evaluations: points admissible in the space, values finite, one value per point.
  // Throws std::invalid_argument otherwise (nothing is recorded then).
  void Tell(const std::vector<std::vector<double>>& points, const std::vector<double>& values);

  int evaluations() const { return static_cast<int>(values_.size()); }
  int remaining() const { return std::max(0, options_.budget - evaluations()); }
  bool done() const { return remaining() == 0; }
  const std::vector<std::vector<double>>& points() const { return points_; }
  const std::vector<double>& values() const { return values_; }

  // The model of every evaluation told so far (inputs in the unit cube: space().ToUnit). At
  // least one evaluation.
  GaussianProcess FitModel() const;
  // The evaluated point with the lowest posterior mean (ties: the earliest). At least one
  // evaluation.
  SurrogateRecommendation Recommend() const;

  // Runs Ask(options.batch_size) / evaluate / Tell until the budget is spent, then recommends.
  // The objective's exceptions reach the caller (what was told before stays told).
  SurrogateResult Minimize(const Objective& objective);
  // The same with options.budget replaced by `budget` (> 0), which also resizes an automatic
  // initial design. Only before the first Tell (std::logic_error otherwise: the evaluations
  // told so far were asked for under the old budget).
  SurrogateResult Minimize(const Objective& objective, int budget);

 private:
  std::vector<std::vector<double>> InitialDesign() const;

  DesignSpace space_;
  SurrogateSearchOptions options_;
  Feasibility feasible_;
  std::vector<std::vector<double>> initial_design_;  // computed once: a function of the above
  std::vector<std::vector<double>> points_;
  std::vector<std::vector<double>> unit_points_;
  std::vector<double> values_;
};

}  // namespace interlock::optimizers
