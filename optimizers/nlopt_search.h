// NloptSearch: a derivative-free search over a continuous DesignSpace, through NLopt's C++ API.
//
// What it adds to NLopt (DESIGN.md, optimizers/):
//  - the algorithm chosen by its NLopt name ("LN_COBYLA"), with every option that does not
//    apply to it refused by SearchOptions::Validate() rather than silently ignored;
//  - points clipped to the bounds before the objective sees them (COBYLA, PRAXIS and the
//    augmented Lagrangian can step a rounding error outside);
//  - the best point seen tracked here, evaluation by evaluation, so that a search that ends
//    by roundoff (nlopt::roundoff_limited), by a stop the objective asks for (StopSearch), by
//    its time limit or by the evaluation budget still returns a usable point: it is a result in
//    the SearchSummary, not an exception;
//  - an exception thrown by the objective or a constraint ends the search at once and reaches
//    the caller unchanged, type and message (NLopt's C++ wrapper would otherwise turn it into
//    a bare "nlopt failure");
//  - the evaluation budget enforced here as well, so that evaluations <= maxeval holds for
//    every algorithm, including those that finish a population or a local search past it.
//
// Minimization only: to maximize g, minimize -g, or call Maximize(), which does that and
// reports best_value as g's value.
//
// No gradients are ever supplied, so only derivative-free algorithms (LN_*, GN_*, and the
// G_MLSL / AUGLAG drivers over an LN_* local algorithm) are accepted.
//
// Reproducibility: the stochastic algorithms (CRS2, ISRES, ESCH, MLSL, PRAXIS, DIRECT_L_RAND)
// draw from NLopt's generator, which Minimize reseeds with SearchOptions::seed at every call.
// That generator belongs to NLopt, not to this code: it is thread-local in NLopt builds with
// thread-local storage (Debian's 2.7.1 is), process-wide otherwise. Two searches on the same
// thread do not interfere because each reseeds; run concurrent searches on separate threads.
//
// Noisy objectives (a DEM run is one: each replicate packs the stones differently):
//  - LN_COBYLA and LN_BOBYQA build a linear / quadratic model from few points and converge
//    fastest, but noise larger than the objective's change over one step fools the model.
//    Give them the mean of several replicates with common random numbers (the same seeds k at
//    every design point, so that the noise is correlated between nearby points and cancels in
//    their difference), and an xtol (xtol_rel, initial_step) no finer than the change in the
//    design the noise can resolve (see replicate_stats.h: standard error vs. sensitivity).
//    COBYLA is the one local algorithm that takes inequality constraints. LN_NEWUOA_BOUND is
//    BOBYQA's predecessor; LN_NEWUOA ignores bounds (it only ever sees clipped points here).
//  - LN_NELDERMEAD and LN_SBPLX (subplex, Nelder–Mead on subspaces) compare values only by
//    rank, so they tolerate moderate noise, at the price of more evaluations; they may stall
//    on a noise-made minimum, and a restart from the result is a cheap check.
//  - LN_PRAXIS assumes a smooth function (it estimates curvature along directions); avoid it
//    on noisy objectives.
//  - GN_CRS2_LM, GN_ISRES and GN_ESCH are population methods: robust to noise and to multiple
//    minima, but they need hundreds to thousands of evaluations, so they suit cheap objectives
//    or a coarse first pass. ISRES takes inequality constraints.
//  - GN_DIRECT and GN_DIRECT_L divide the box deterministically and assume a deterministic
//    function: a noisy value makes a box look better than it is and it is never revisited.
//    Use them on replicate means with common random numbers, or not at all. GN_DIRECT_L_RAND
//    breaks ties at random; GN_ORIG_DIRECT(_L), Gablonsky's original code, takes inequality
//    constraints (and may overrun maxeval inside NLopt; the budget here still holds).
//  - GN_AGS (Sergeyev's space-filling-curve method, dimension <= 10, needs NLopt's C++ build)
//    takes inequality constraints; like DIRECT it assumes a deterministic, Lipschitz function.
//  - G_MLSL / G_MLSL_LDS run a local search (local_algorithm) from many starting points
//    (random, or a low-discrepancy sequence): global but expensive; AUGLAG turns constraints
//    into penalties for an unconstrained local_algorithm; AUGLAG_EQ penalizes only equality
//    constraints (none are offered here) and passes inequalities to a local LN_COBYLA.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "optimizers/design_space.h"
#include "optimizers/nlopt_algorithms.h"

namespace interlock::optimizers {

// The objective to minimize, evaluated at an admissible point (clipped into the bounds).
using Objective = std::function<double(const std::vector<double>&)>;
// An inequality constraint: the point is feasible when c(x) <= 0 (within
// SearchOptions::constraint_tolerance). Constraints are assumed cheap beside the objective:
// each is evaluated at every point the objective is, to track the best feasible point.
using Constraint = std::function<double(const std::vector<double>&)>;

// An objective or constraint throws StopSearch to end the search early but normally: the
// summary reports kForcedStop and the best point seen so far (the call that threw does not
// count). Any other exception is passed on to the caller of Minimize.
class StopSearch : public std::runtime_error {
 public:
  explicit StopSearch(const std::string& why = "stop requested by the objective")
      : std::runtime_error(why) {}
};

// How a search ended: NLopt's result codes, less those (invalid arguments, out of memory)
// that are thrown as exceptions instead because they are not results.
enum class Termination {
  kSuccess,          // NLOPT_SUCCESS: the algorithm's own convergence test
  kStopvalReached,   // NLOPT_STOPVAL_REACHED
  kFtolReached,      // NLOPT_FTOL_REACHED: ftol_rel
  kXtolReached,      // NLOPT_XTOL_REACHED: xtol_rel
  kMaxevalReached,   // NLOPT_MAXEVAL_REACHED, or the budget enforced here
  kMaxtimeReached,   // NLOPT_MAXTIME_REACHED: maxtime_s
  kRoundoffLimited,  // NLOPT_ROUNDOFF_LIMITED: no further progress possible in floating point
  kForcedStop,       // NLOPT_FORCED_STOP: the objective threw StopSearch
  kFailure,          // NLOPT_FAILURE: NLopt gave up (its message is in SearchSummary::message)
};

// Human form: "success", "stopval reached", "ftol_rel reached", "xtol_rel reached",
// "maxeval reached", "maxtime reached", "roundoff limited", "forced stop", "failure".
const char* TerminationName(Termination termination);

struct SearchOptions {
  // NLopt's name of the algorithm (one of SupportedAlgorithms()).
  std::string algorithm = "LN_COBYLA";
  // Local algorithm driven by G_MLSL, G_MLSL_LDS, AUGLAG and AUGLAG_EQ (an LN_* name); must be
  // empty for
  // every other algorithm.
  std::string local_algorithm;
  // Budget of objective evaluations (> 0). Always required: the global algorithms have no
  // convergence test of their own.
  int maxeval = 200;
  double maxtime_s = 0.0;  // wall-clock limit [s]; 0 = none
  // Stop when a step changes every coordinate by less than xtol_rel × |x| [-]; 0 = off.
  double xtol_rel = 1e-4;
  // Stop when a step changes the objective by less than ftol_rel × |f| [-]; 0 = off.
  double ftol_rel = 0.0;
  // First step of the local algorithms, as a fraction of each variable's range (0, 1] [-].
  // It also sets the scale of each variable for COBYLA and BOBYQA, which is why it is relative.
  double initial_step = 0.1;
  // Population size of CRS2, ISRES, ESCH and MLSL (points per iteration); 0 = NLopt's default.
  // Must be 0 for the algorithms that have no population.
  int population = 0;
  // Seed of NLopt's generator for the stochastic algorithms, set before every search.
  std::uint64_t seed = 1;
  // A constraint value up to this counts as satisfied [constraint's unit] (>= 0).
  double constraint_tolerance = 1e-8;
  // How the summary's line names its best_value (the caller knows the metric, its unit and the
  // sense: "rut 5.725 mm"). Unset: "value <v>".
  std::function<std::string(double)> describe_value;

  // Throws std::invalid_argument naming the field: unknown or gradient-based algorithm, a
  // local_algorithm missing, unneeded or not local, constraints (constraint_count > 0) with an
  // algorithm that cannot take them, maxeval <= 0, negative or non-finite tolerances, times
  // and steps, initial_step > 1, a population for an algorithm without one, and a
  // local_algorithm with neither xtol_rel nor ftol_rel to end each local search.
  void Validate(std::size_t constraint_count = 0) const;
};

struct SearchSummary {
  Termination termination = Termination::kFailure;
  // The search produced a usable result: at least one evaluation, a finite best value and a
  // feasible best point, and the search ended by a stopping rule, by roundoff or by a
  // requested stop (not by kFailure).
  bool success = false;
  // best_point satisfies every constraint within constraint_tolerance (true without
  // constraints once a point has been evaluated).
  bool feasible = false;
  // Best feasible point evaluated (clipped, exactly what the objective saw); when no point was
  // feasible, the one with the smallest largest constraint value. Empty if none was evaluated.
  std::vector<double> best_point;
  double best_value = 0.0;      // objective at best_point (Maximize: the maximized function's)
  double max_constraint = 0.0;  // largest constraint value at best_point (0 without any)
  int evaluations = 0;          // objective calls that returned a value
  double elapsed_s = 0.0;       // wall-clock time of the search [s]
  std::string algorithm;        // e.g. "G_MLSL_LDS + LN_BOBYQA"
  // One line for logs: termination, NLopt's own message when it has one, best value.
  std::string message;
};

class NloptSearch {
 public:
  // Validates the options (without constraints; Minimize checks them against its own).
  explicit NloptSearch(SearchOptions options);

  const SearchOptions& options() const { return options_; }

  // Minimizes `objective` over `space` (which must be valid, non-empty and continuous) from
  // `initial_point` (empty: space.InitialPoint(); otherwise it must be admissible), subject to
  // constraints[i](x) <= 0. Throws std::invalid_argument for a bad space, point or
  // option/constraint combination; rethrows what the objective or a constraint throws (other
  // than StopSearch); throws std::domain_error when the objective or a constraint returns NaN.
  SearchSummary Minimize(const Objective& objective, const DesignSpace& space,
                         const std::vector<double>& initial_point = {},
                         const std::vector<Constraint>& constraints = {}) const;

  // Maximizes `objective` by minimizing its negative; best_value is the objective's own value.
  SearchSummary Maximize(const Objective& objective, const DesignSpace& space,
                         const std::vector<double>& initial_point = {},
                         const std::vector<Constraint>& constraints = {}) const;

 private:
  SearchOptions options_;
};

}  // namespace interlock::optimizers
