// The NLopt algorithms a study may name, with the properties the config checks need. Kept
// apart from optimizers/ so that a config can be checked without linking NLopt; the names
// are NLopt's own (nlopt_algorithm_from_string accepts them without the "NLOPT_" prefix).
//
// Only derivative-free algorithms are listed: a DEM study's objective has no gradient. The
// gradient-based names (LD_*, GD_*) are known separately so that the message can say why.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace interlock {

struct NloptAlgorithmInfo {
  const char* name;             // NLopt's name, e.g. "LN_COBYLA"
  bool global;                  // needs finite bounds on every variable (all are bounded)
  bool needs_local;             // a subsidiary local_algorithm is required (MLSL, AUGLAG)
  bool inequality_constraints;  // supports fc(x) <= 0 (nlopt_add_inequality_constraint)
};

// The entry for `name`, or nullptr when it is not a derivative-free NLopt algorithm.
const NloptAlgorithmInfo* FindNloptAlgorithm(std::string_view name);

// All derivative-free algorithm names, for messages and "did you mean".
std::vector<std::string> NloptAlgorithmNames();

// True for NLopt's gradient-based names (LD_LBFGS, LD_MMA, GD_STOGO, ...).
bool IsGradientNloptAlgorithm(std::string_view name);

}  // namespace interlock
