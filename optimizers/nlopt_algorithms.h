// The NLopt algorithms Interlock accepts, with the properties that decide which options apply:
// the one table both the NLopt adapter (nlopt_search.h) and the study checks
// (study/config/study_parser.cc) read. Header-only and free of nlopt.hpp, so that a study can be
// checked without linking NLopt.
//
// Only derivative-free algorithms are listed: a DEM study's objective has no gradient. The
// gradient-based names (LD_*, GD_*) are known separately so that a message can say why they are
// refused. Names are NLopt's own (nlopt_algorithm_from_string accepts them without "NLOPT_").
#pragma once

#include <algorithm>
#include <array>
#include <span>
#include <string_view>

namespace interlock::optimizers {

// What the adapter knows of each algorithm it accepts.
struct AlgorithmInfo {
  std::string_view name;                // NLopt's name, e.g. "LN_COBYLA"
  bool global = false;                  // explores the whole box; ignores the initial point
  bool needs_local = false;             // drives a local_algorithm (G_MLSL*, AUGLAG*)
  bool inequality_constraints = false;  // accepts constraints
  bool uses_population = false;         // SearchOptions::population applies
  bool stochastic = false;              // draws from NLopt's generator (seed applies)
  bool usable_as_local = false;         // may be a local_algorithm
};

namespace nlopt_tables {

// name, global, needs_local, inequality_constraints, uses_population, stochastic,
// usable_as_local. Properties from the NLopt 2.7 manual ("NLopt Algorithms"): inequality
// constraints are taken by COBYLA, ISRES, AGS, Gablonsky's ORIG_DIRECT (as unknown infeasible
// regions) and the augmented Lagrangian wrappers; population applies to the algorithms whose
// source reads nlopt_get_population (CRS, ISRES, ESCH, MLSL).
inline constexpr AlgorithmInfo kAlgorithms[] = {
    {"LN_COBYLA", false, false, true, false, false, true},
    {"LN_BOBYQA", false, false, false, false, false, true},
    {"LN_NELDERMEAD", false, false, false, false, false, true},
    {"LN_SBPLX", false, false, false, false, false, true},
    {"LN_PRAXIS", false, false, false, false, true, true},
    {"LN_NEWUOA_BOUND", false, false, false, false, false, true},
    // NEWUOA proper ignores bounds; the objective still sees only clipped points.
    {"LN_NEWUOA", false, false, false, false, false, true},
    {"GN_DIRECT", true, false, false, false, false, false},
    {"GN_DIRECT_L", true, false, false, false, false, false},
    {"GN_DIRECT_L_RAND", true, false, false, false, true, false},
    {"GN_ORIG_DIRECT", true, false, true, false, false, false},
    {"GN_ORIG_DIRECT_L", true, false, true, false, false, false},
    {"GN_AGS", true, false, true, false, false, false},
    {"GN_CRS2_LM", true, false, false, true, true, false},
    {"GN_ISRES", true, false, true, true, true, false},
    {"GN_ESCH", true, false, false, true, true, false},
    {"G_MLSL_LDS", true, true, false, true, false, false},
    {"G_MLSL", true, true, false, true, true, false},
    {"AUGLAG", false, true, true, false, false, false},
    // Penalizes equality constraints only (none are offered here) and hands inequality
    // constraints to its local algorithm, which must take them.
    {"AUGLAG_EQ", false, true, true, false, false, false},
};

// clang-format off
inline constexpr std::array<std::string_view, 17> kGradientAlgorithms = {
    "LD_LBFGS", "LD_LBFGS_NOCEDAL", "LD_VAR1", "LD_VAR2", "LD_TNEWTON", "LD_TNEWTON_RESTART",
    "LD_TNEWTON_PRECOND", "LD_TNEWTON_PRECOND_RESTART", "LD_MMA", "LD_CCSAQ", "LD_SLSQP",
    "LD_AUGLAG", "LD_AUGLAG_EQ", "GD_STOGO", "GD_STOGO_RAND", "GD_MLSL", "GD_MLSL_LDS"};
// clang-format on

}  // namespace nlopt_tables

// Every algorithm SearchOptions accepts, in a fixed order (the order of messages listing them).
inline std::span<const AlgorithmInfo> SupportedAlgorithms() { return nlopt_tables::kAlgorithms; }

// The entry for `name`, or nullptr when it is not an accepted (derivative-free) algorithm.
inline const AlgorithmInfo* FindAlgorithm(std::string_view name) {
  for (const AlgorithmInfo& info : nlopt_tables::kAlgorithms) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

// True for NLopt's gradient-based names (LD_LBFGS, LD_MMA, GD_STOGO, ...).
inline bool IsGradientAlgorithm(std::string_view name) {
  return std::find(nlopt_tables::kGradientAlgorithms.begin(),
                   nlopt_tables::kGradientAlgorithms.end(),
                   name) != nlopt_tables::kGradientAlgorithms.end();
}

}  // namespace interlock::optimizers
