// The search stage of an optimize study whose /search/algorithm is "gp_ei": Interlock's
// noise-aware Bayesian optimization (optimizers/surrogate_search.h) driven by ask/tell, every
// batch it proposes evaluated through the Evaluator (so MPI ranks and --jobs share it, the
// store keeps it, and a resumed study answers it from the store).
//
// Budget: with /search/initial_design, that Latin hypercube is the optimizer's initial design
// and maxeval more evaluations follow it (as with NLopt); without one, the optimizer draws its
// own (SurrogateSearchOptions::initial_points' automatic size) within maxeval.
//
// Replay: SurrogateSearch::Ask is a pure function of the evaluations told so far, and a new
// search is built and told every evaluation, in order, before each round. A study resumed
// after a kill therefore proposes exactly what the interrupted one did, the evaluator answers
// those points from the store, and the search goes on where it stopped.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "optimizers/surrogate_search.h"
#include "study/config/config_error.h"
#include "study/config/study_spec.h"
#include "study/runner/evaluator.h"
#include "study/runner/prerun_constraints.h"

namespace interlock {

// The optimizer's options for the study's search section.
optimizers::SurrogateSearchOptions ToSurrogateOptions(const StudySpec& spec);

// The points of the initial design the stage will evaluate, in order: the study's
// initial_design when it has one, else the optimizer's own (pre-run constraints met).
optimizers::DesignPoints SurrogateInitialDesign(const StudySpec& spec,
                                                const PrerunConstraints& prerun);

// gp_ei proposes only designs it can rule out before running them: a constraint on a measured
// metric (one the test does not estimate) would need a model of that metric too, and is an
// issue at /search/constraints/N/metric. Nothing for an NLopt search.
void CheckSurrogateConstraints(const StudySpec& spec, const PrerunConstraints& prerun,
                               std::vector<ConfigIssue>& issues);

// What a failed or skipped evaluation is told as: the optimizer takes finite values only, and
// leaving the point out would have it proposed again. The worst value among the evaluations
// that ran is raised by a tenth of their range (at least a relative 1e-9), so that it is finite,
// never better than a design that ran, and no spike that would wreck the model's length scales.
// `ok_values` are the minimized values of the evaluations that succeeded (at least one).
double FailedStandIn(const std::vector<double>& ok_values);

// Evaluates a batch of points in a phase ("design" or "search") and returns their store
// indices, in order: the Evaluator's EvaluateBatch while a study runs, a look-up of its records
// when a report replays it. Fewer indices than points (a prefix) where the rest cannot be had.
using SurrogateBatch = std::function<std::vector<std::int64_t>(
    const std::vector<std::vector<double>>& points, const std::string& phase)>;

// The search after its stage: told every evaluation, in the order the study ran them.
struct SurrogateReplay {
  optimizers::SurrogateSearch search;
  std::vector<std::int64_t> indices;  // the store record of each evaluation told, in order
  bool complete = true;  // false: the batches stopped short (a study not finished)
};

// The ask/tell loop of the stage: builds a new search before every round, tells it every
// evaluation so far (failures as FailedStandIn), asks for the next batch and has `evaluate`
// run it, until the budget is spent or `evaluate` stops short. Throws std::runtime_error when
// every evaluation of the initial design failed or was skipped.
SurrogateReplay DriveSurrogateSearch(const StudySpec& spec, const PrerunConstraints& prerun,
                                     const ResultStore& store, const SurrogateBatch& evaluate);

// The search of a study that ran (or part-ran) into `store`, rebuilt by the same loop with the
// store's screening records answering every point: the same proposals, the same evaluations in
// the same order, hence the same model, bit for bit, as the study's last one (a resumed study
// relies on the same replay). What a report of a gp_ei study draws its model from.
SurrogateReplay ReplaySurrogateSearch(const StudySpec& spec, const PrerunConstraints& prerun,
                                      const ResultStore& store);

// The store indices of the evaluations told to `replay` that succeeded, each point once, lowest
// posterior mean of the final model first (ties: the earliest): the order in which the
// confirmation stage takes a gp_ei study's designs.
std::vector<std::int64_t> RankByPosteriorMean(const SurrogateReplay& replay,
                                              const ResultStore& store);

struct SurrogateStageResult {
  std::string termination;  // what stopped it and which design it recommends, and why
  // The store index of the recommended evaluation (the lowest posterior mean among the
  // evaluated points that succeeded), or -1 when none succeeded.
  std::int64_t best_index = -1;
  // RankByPosteriorMean of the final search: the designs the confirmation stage confirms.
  std::vector<std::int64_t> ranked;
};

// Runs the stage: phase "design" for the initial design, "search" for the rest. The pre-run
// constraints are the optimizer's feasibility test, so that it never proposes a design they
// rule out. Throws std::runtime_error when every evaluation of the initial design failed.
SurrogateStageResult RunSurrogateStage(const StudySpec& spec, Evaluator& evaluator,
                                       const PrerunConstraints& prerun, const ResultStore& store);

}  // namespace interlock
