#include "optimizers/nlopt_search.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <nlopt.hpp>
#include <utility>

namespace interlock::optimizers {
namespace {

std::string JoinNames(bool (*keep)(const AlgorithmInfo&)) {
  std::string names;
  for (const AlgorithmInfo& info : SupportedAlgorithms()) {
    if (!keep(info)) continue;
    if (!names.empty()) names += ", ";
    names += info.name;
  }
  return names;
}

std::string LocalNames() {
  return JoinNames([](const AlgorithmInfo& a) { return a.usable_as_local; });
}

std::string ConstrainedNames() {
  return JoinNames([](const AlgorithmInfo& a) { return a.inequality_constraints; });
}

[[noreturn]] void Fail(const std::string& field, const std::string& rule) {
  throw std::invalid_argument(fmt::format("SearchOptions.{}: {}", field, rule));
}

std::string FormatPoint(const std::vector<double>& point) {
  return fmt::format("[{}]", fmt::join(point, ", "));
}

Termination FromNlopt(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS:
      return Termination::kSuccess;
    case nlopt::STOPVAL_REACHED:
      return Termination::kStopvalReached;
    case nlopt::FTOL_REACHED:
      return Termination::kFtolReached;
    case nlopt::XTOL_REACHED:
      return Termination::kXtolReached;
    case nlopt::MAXEVAL_REACHED:
      return Termination::kMaxevalReached;
    case nlopt::MAXTIME_REACHED:
      return Termination::kMaxtimeReached;
    case nlopt::ROUNDOFF_LIMITED:
      return Termination::kRoundoffLimited;
    case nlopt::FORCED_STOP:
      return Termination::kForcedStop;
    default:
      return Termination::kFailure;
  }
}

// Everything the callbacks share during one search. NLopt hands it back through void*.
struct SearchState {
  const Objective* objective = nullptr;
  const std::vector<Constraint>* constraints = nullptr;
  const DesignSpace* space = nullptr;
  double sign = 1.0;  // -1 when maximizing: NLopt minimizes sign × objective
  int maxeval = 0;
  double constraint_tolerance = 0.0;

  nlopt::opt* opt = nullptr;  // to force the stop from inside a callback

  int evaluations = 0;
  // Once set, callbacks return at once without calling the user's functions: NLopt may ask
  // for a few more values before it notices the forced stop.
  bool stopping = false;
  bool budget_exhausted = false;
  bool stop_requested = false;
  bool roundoff = false;  // NLopt proposed a non-finite point, or a user function said so
  std::string stop_reason;
  std::exception_ptr error;  // what the objective or a constraint threw, rethrown at the end

  // Constraint values at the last point the objective saw, so that NLopt's own constraint
  // calls at that point (COBYLA, ISRES and AUGLAG evaluate f and c together) cost nothing.
  std::vector<double> last_x;
  std::vector<double> last_constraints;
  bool last_valid = false;

  bool have_best = false;
  bool best_feasible = false;
  std::vector<double> best_point;
  double best_value = std::numeric_limits<double>::infinity();  // sign × objective
  double best_max_constraint = 0.0;

  void Record(const std::vector<double>& point, double value,
              const std::vector<double>& constraint_values) {
    double max_constraint = 0.0;
    if (!constraint_values.empty()) {
      max_constraint = *std::max_element(constraint_values.begin(), constraint_values.end());
    }
    const bool feasible = constraint_values.empty() || max_constraint <= constraint_tolerance;
    bool better;
    if (!have_best) {
      better = true;
    } else if (feasible != best_feasible) {
      better = feasible;
    } else if (feasible) {
      better = value < best_value;
    } else {
      better = max_constraint < best_max_constraint ||
               (max_constraint == best_max_constraint && value < best_value);
    }
    if (!better) return;
    have_best = true;
    best_feasible = feasible;
    best_point = point;
    best_value = value;
    best_max_constraint = max_constraint;
  }

  // Ends the search the way NLopt's own stopping rules do: the flag is read by the algorithm,
  // which returns NLOPT_FORCED_STOP, and the callbacks answer with a finite value until then.
  // Throwing through NLopt's C++ wrapper instead makes it answer HUGE_VAL, on which
  // LN_NEWUOA_BOUND's bound-constrained subproblem spins for minutes before it looks at the
  // flag.
  void Stop() {
    stopping = true;
    opt->force_stop();
  }

  // The value handed back once stopping: finite, and no better than the best seen.
  double StopValue() const { return have_best && std::isfinite(best_value) ? best_value : 0.0; }

  // Records whatever a user function threw and stops the search.
  void StopOnException() {
    try {
      throw;
    } catch (const StopSearch& stop) {
      stop_requested = true;
      stop_reason = stop.what();
    } catch (const nlopt::forced_stop&) {
      stop_requested = true;
      stop_reason = "forced stop requested by the objective";
    } catch (const nlopt::roundoff_limited&) {
      // A user function may report roundoff itself.
      roundoff = true;
      stop_reason = "roundoff reported by the objective";
    } catch (...) {
      error = std::current_exception();
    }
    Stop();
  }
};

bool AllFinite(const std::vector<double>& x) {
  return std::all_of(x.begin(), x.end(), [](double c) { return std::isfinite(c); });
}

double CheckedValue(double value, const char* what, const std::vector<double>& point) {
  if (std::isnan(value)) {
    throw std::domain_error(fmt::format("{} returned NaN at {}", what, FormatPoint(point)));
  }
  return value;
}

double ObjectiveCallback(const std::vector<double>& x, std::vector<double>& /*gradient*/,
                         void* data) {
  SearchState& state = *static_cast<SearchState*>(data);
  if (state.stopping) return state.StopValue();
  // NLopt's own maxeval normally ends the search first; this catches algorithms that finish a
  // population or a local search past it.
  if (state.evaluations >= state.maxeval) {
    state.budget_exhausted = true;
    state.Stop();
    return state.StopValue();
  }
  // COBYLA run with tolerances too fine for double precision has been seen proposing NaN
  // coordinates: that is roundoff, and the best point so far is the result.
  if (!AllFinite(x)) {
    state.roundoff = true;
    state.stop_reason = "NLopt proposed a non-finite point";
    state.Stop();
    return state.StopValue();
  }
  try {
    const std::vector<double> point = state.space->Clip(x);
    const double value = state.sign * CheckedValue((*state.objective)(point), "objective", point);
    ++state.evaluations;
    std::vector<double> constraint_values;
    constraint_values.reserve(state.constraints->size());
    for (std::size_t i = 0; i < state.constraints->size(); ++i) {
      const std::string what = fmt::format("constraints[{}]", i);
      constraint_values.push_back(
          CheckedValue((*state.constraints)[i](point), what.c_str(), point));
    }
    state.last_x = x;
    state.last_constraints = constraint_values;
    state.last_valid = true;
    state.Record(point, value, constraint_values);
    return value;
  } catch (...) {
    state.StopOnException();
    return state.StopValue();
  }
}

struct ConstraintData {
  SearchState* state = nullptr;
  std::size_t index = 0;
};

double ConstraintCallback(const std::vector<double>& x, std::vector<double>& /*gradient*/,
                          void* data) {
  const ConstraintData& constraint = *static_cast<ConstraintData*>(data);
  SearchState& state = *constraint.state;
  // A finite value (see SearchState::Stop); what NLopt makes of it no longer matters.
  if (state.stopping) return 0.0;
  if (state.last_valid && x == state.last_x) return state.last_constraints[constraint.index];
  if (!AllFinite(x)) {
    state.roundoff = true;
    state.stop_reason = "NLopt proposed a non-finite point";
    state.Stop();
    return 0.0;
  }
  try {
    const std::vector<double> point = state.space->Clip(x);
    const std::string what = fmt::format("constraints[{}]", constraint.index);
    return CheckedValue((*state.constraints)[constraint.index](point), what.c_str(), point);
  } catch (...) {
    state.StopOnException();
    return 0.0;
  }
}

std::string AlgorithmLabel(const SearchOptions& options) {
  return options.local_algorithm.empty()
             ? options.algorithm
             : fmt::format("{} + {}", options.algorithm, options.local_algorithm);
}

// The arguments a search cannot start without: an objective, non-empty constraints, valid
// options for them, and a valid, non-empty, continuous space. Throws std::invalid_argument.
void CheckProblem(const SearchOptions& options, const Objective& objective,
                  const DesignSpace& space, const std::vector<Constraint>& constraints) {
  if (!objective) throw std::invalid_argument("NloptSearch: the objective is empty");
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    if (!constraints[i]) {
      throw std::invalid_argument(fmt::format("NloptSearch: constraints[{}] is empty", i));
    }
  }
  options.Validate(constraints.size());
  space.Validate();
  if (space.Dimension() == 0) {
    throw std::invalid_argument("NloptSearch: the design space has no variables");
  }
  for (const DesignVariable& v : space.variables) {
    if (v.IsDiscrete()) {
      throw std::invalid_argument(fmt::format(
          "NloptSearch: design variable '{}' is {}; NLopt searches take continuous variables "
          "only (sample discrete ones with a design of experiments, doe.h)",
          v.name, VariableKindName(v.kind)));
    }
  }
}

// The summary of a finished search: its best point and value (sign undone) and the log line.
SearchSummary Summarize(const SearchOptions& options, const SearchState& state,
                        Termination termination, const std::string& nlopt_message,
                        double elapsed_s, double sign) {
  SearchSummary summary;
  summary.termination = termination;
  summary.evaluations = state.evaluations;
  summary.elapsed_s = elapsed_s;
  summary.algorithm = AlgorithmLabel(options);
  if (state.have_best) {
    summary.best_point = state.best_point;
    summary.best_value = sign * state.best_value;
    summary.max_constraint = state.best_max_constraint;
    summary.feasible = state.best_feasible;
  }
  summary.success = state.have_best && summary.feasible && std::isfinite(state.best_value) &&
                    termination != Termination::kFailure;
  std::string text = fmt::format("{}: {} after {} evaluations", summary.algorithm,
                                 TerminationName(termination), summary.evaluations);
  if (!nlopt_message.empty()) text += fmt::format(" ({})", nlopt_message);
  if (state.have_best) {
    const std::string value = options.describe_value
                                  ? options.describe_value(summary.best_value)
                                  : fmt::format("value {}", summary.best_value);
    text += fmt::format("; best {} at {}", value, FormatPoint(summary.best_point));
    if (!summary.feasible) {
      text +=
          fmt::format("; no feasible point seen (largest constraint {})", summary.max_constraint);
    }
  } else {
    text += "; no point evaluated";
  }
  summary.message = std::move(text);
  return summary;
}

SearchSummary RunSearch(const SearchOptions& options, const Objective& objective,
                        const DesignSpace& space, const std::vector<double>& initial_point,
                        const std::vector<Constraint>& constraints, double sign) {
  CheckProblem(options, objective, space, constraints);
  std::vector<double> x = initial_point.empty() ? space.InitialPoint() : initial_point;
  space.CheckPoint(x, "NloptSearch: initial point");

  const unsigned n = static_cast<unsigned>(space.Dimension());
  const std::vector<double> lower = space.LowerBounds();
  const std::vector<double> upper = space.UpperBounds();
  std::vector<double> step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = options.initial_step * (upper[i] - lower[i]);

  SearchState state;
  state.objective = &objective;
  state.constraints = &constraints;
  state.space = &space;
  state.sign = sign;
  state.maxeval = options.maxeval;
  state.constraint_tolerance = options.constraint_tolerance;

  nlopt::opt opt(options.algorithm.c_str(), n);
  state.opt = &opt;
  if (!options.local_algorithm.empty()) {
    nlopt::opt local(options.local_algorithm.c_str(), n);
    local.set_xtol_rel(options.xtol_rel);
    local.set_ftol_rel(options.ftol_rel);
    local.set_initial_step(step);
    opt.set_local_optimizer(local);
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(ObjectiveCallback, &state);
  // Stable addresses: NLopt keeps the pointers for the whole search.
  std::vector<ConstraintData> constraint_data(constraints.size());
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    constraint_data[i] = {&state, i};
    opt.add_inequality_constraint(ConstraintCallback, &constraint_data[i],
                                  options.constraint_tolerance);
  }
  opt.set_maxeval(options.maxeval);
  if (options.maxtime_s > 0.0) opt.set_maxtime(options.maxtime_s);
  opt.set_xtol_rel(options.xtol_rel);
  opt.set_ftol_rel(options.ftol_rel);
  opt.set_initial_step(step);
  if (options.population > 0) opt.set_population(static_cast<unsigned>(options.population));
  nlopt::srand(static_cast<unsigned long>(options.seed));

  Termination termination = Termination::kFailure;
  std::string nlopt_message;
  const auto start = std::chrono::steady_clock::now();
  double nlopt_value = HUGE_VAL;
  try {
    termination = FromNlopt(opt.optimize(x, nlopt_value));
  } catch (const nlopt::roundoff_limited&) {
    termination = Termination::kRoundoffLimited;
  } catch (const nlopt::forced_stop&) {
    termination = Termination::kForcedStop;
  } catch (const std::invalid_argument& e) {
    if (state.error) std::rethrow_exception(state.error);
    // Validate() should have refused whatever NLopt refuses; say where it came from.
    throw std::invalid_argument(fmt::format("NloptSearch: NLopt refused the problem ({}): {}",
                                            AlgorithmLabel(options), e.what()));
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::runtime_error& e) {
    // NLOPT_FAILURE: NLopt's generic failure, a result the caller records.
    termination = Termination::kFailure;
    nlopt_message = e.what();
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (state.error) std::rethrow_exception(state.error);
  if (state.budget_exhausted) {
    termination = Termination::kMaxevalReached;
  } else if (state.stop_requested) {
    termination = Termination::kForcedStop;
    nlopt_message = state.stop_reason;
  } else if (state.roundoff) {
    termination = Termination::kRoundoffLimited;
    nlopt_message = state.stop_reason;
  }

  return Summarize(options, state, termination, nlopt_message, elapsed_s, sign);
}

}  // namespace

const char* TerminationName(Termination termination) {
  switch (termination) {
    case Termination::kSuccess:
      return "success";
    case Termination::kStopvalReached:
      return "stopval reached";
    case Termination::kFtolReached:
      return "ftol_rel reached";
    case Termination::kXtolReached:
      return "xtol_rel reached";
    case Termination::kMaxevalReached:
      return "maxeval reached";
    case Termination::kMaxtimeReached:
      return "maxtime reached";
    case Termination::kRoundoffLimited:
      return "roundoff limited";
    case Termination::kForcedStop:
      return "forced stop";
    case Termination::kFailure:
      return "failure";
  }
  return "unknown";
}

void SearchOptions::Validate(std::size_t constraint_count) const {
  const AlgorithmInfo* info = FindAlgorithm(algorithm);
  if (info == nullptr) {
    const std::string accepted = JoinNames([](const AlgorithmInfo&) { return true; });
    if (nlopt_algorithm_from_string(algorithm.c_str()) >= 0) {
      const bool gradient = algorithm.size() > 1 && algorithm[1] == 'D';
      Fail("algorithm",
           fmt::format("'{}' is an NLopt algorithm this adapter does not accept{}; accepted: {}",
                       algorithm, gradient ? " (it needs gradients, which are never supplied)" : "",
                       accepted));
    }
    Fail("algorithm", fmt::format("unknown algorithm '{}'; accepted: {}", algorithm, accepted));
  }
  if (info->needs_local) {
    if (local_algorithm.empty()) {
      Fail("local_algorithm",
           fmt::format("{} needs a local algorithm, one of {}", algorithm, LocalNames()));
    }
    const AlgorithmInfo* local = FindAlgorithm(local_algorithm);
    if (local == nullptr || !local->usable_as_local) {
      Fail("local_algorithm", fmt::format("'{}' cannot serve as the local algorithm of {}; use "
                                          "one of {}",
                                          local_algorithm, algorithm, LocalNames()));
    }
    if (xtol_rel == 0.0 && ftol_rel == 0.0) {
      Fail("xtol_rel", fmt::format("xtol_rel or ftol_rel must be positive to end each local "
                                   "search of {}",
                                   algorithm));
    }
  } else if (!local_algorithm.empty()) {
    Fail("local_algorithm",
         fmt::format("'{}' given, but {} drives no local algorithm (only G_MLSL, G_MLSL_LDS, "
                     "AUGLAG and AUGLAG_EQ do); leave it empty",
                     local_algorithm, algorithm));
  }
  if (constraint_count > 0 && algorithm == "AUGLAG_EQ" &&
      !FindAlgorithm(local_algorithm)->inequality_constraints) {
    Fail("local_algorithm",
         fmt::format("AUGLAG_EQ passes the {} inequality constraints to its local algorithm, "
                     "which must take them ({} does not); use LN_COBYLA",
                     constraint_count, local_algorithm));
  }
  if (constraint_count > 0 && !info->inequality_constraints) {
    Fail("algorithm", fmt::format("{} cannot take inequality constraints ({} given); use one "
                                  "of {}",
                                  algorithm, constraint_count, ConstrainedNames()));
  }
  if (maxeval <= 0) Fail("maxeval", fmt::format("{} must be positive", maxeval));
  if (!std::isfinite(maxtime_s) || maxtime_s < 0.0) {
    Fail("maxtime_s", fmt::format("{} must be finite and >= 0 (0: no limit)", maxtime_s));
  }
  if (!std::isfinite(xtol_rel) || xtol_rel < 0.0) {
    Fail("xtol_rel", fmt::format("{} must be finite and >= 0 (0: off)", xtol_rel));
  }
  if (!std::isfinite(ftol_rel) || ftol_rel < 0.0) {
    Fail("ftol_rel", fmt::format("{} must be finite and >= 0 (0: off)", ftol_rel));
  }
  if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    Fail("initial_step",
         fmt::format("{} must lie in (0, 1] (a fraction of each variable's range)", initial_step));
  }
  if (population < 0) Fail("population", fmt::format("{} must be >= 0", population));
  if (population > 0 && !info->uses_population) {
    Fail("population",
         fmt::format("{} has no population (set it to 0); only {} use one", algorithm,
                     JoinNames([](const AlgorithmInfo& a) { return a.uses_population; })));
  }
  if (!std::isfinite(constraint_tolerance) || constraint_tolerance < 0.0) {
    Fail("constraint_tolerance", fmt::format("{} must be finite and >= 0", constraint_tolerance));
  }
}

NloptSearch::NloptSearch(SearchOptions options) : options_(std::move(options)) {
  options_.Validate();
}

SearchSummary NloptSearch::Minimize(const Objective& objective, const DesignSpace& space,
                                    const std::vector<double>& initial_point,
                                    const std::vector<Constraint>& constraints) const {
  return RunSearch(options_, objective, space, initial_point, constraints, 1.0);
}

SearchSummary NloptSearch::Maximize(const Objective& objective, const DesignSpace& space,
                                    const std::vector<double>& initial_point,
                                    const std::vector<Constraint>& constraints) const {
  return RunSearch(options_, objective, space, initial_point, constraints, -1.0);
}

}  // namespace interlock::optimizers
