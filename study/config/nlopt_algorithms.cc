#include "study/config/nlopt_algorithms.h"

#include <algorithm>
#include <array>

namespace interlock {
namespace {

// From the NLopt 2.7 reference (nlopt.h, "NLopt Algorithms"). Inequality-constraint support:
// COBYLA, ISRES, AGS and the augmented Lagrangian wrappers; ORIG_DIRECT also accepts
// inequality constraints (as unknown infeasible regions).
constexpr std::array<NloptAlgorithmInfo, 20> kAlgorithms = {{
    {"LN_COBYLA", false, false, true},      {"LN_BOBYQA", false, false, false},
    {"LN_NEWUOA", false, false, false},     {"LN_NEWUOA_BOUND", false, false, false},
    {"LN_NELDERMEAD", false, false, false}, {"LN_SBPLX", false, false, false},
    {"LN_PRAXIS", false, false, false},     {"GN_DIRECT", true, false, false},
    {"GN_DIRECT_L", true, false, false},    {"GN_DIRECT_L_RAND", true, false, false},
    {"GN_ORIG_DIRECT", true, false, true},  {"GN_ORIG_DIRECT_L", true, false, true},
    {"GN_CRS2_LM", true, false, false},     {"GN_ISRES", true, false, true},
    {"GN_ESCH", true, false, false},        {"GN_AGS", true, false, true},
    {"G_MLSL_LDS", true, true, false},      {"G_MLSL", true, true, false},
    {"AUGLAG", false, true, true},          {"AUGLAG_EQ", false, true, true},
}};

// clang-format off
constexpr std::array<const char*, 17> kGradientAlgorithms = {
    "LD_LBFGS", "LD_LBFGS_NOCEDAL", "LD_VAR1", "LD_VAR2", "LD_TNEWTON", "LD_TNEWTON_RESTART",
    "LD_TNEWTON_PRECOND", "LD_TNEWTON_PRECOND_RESTART", "LD_MMA", "LD_CCSAQ", "LD_SLSQP",
    "LD_AUGLAG", "LD_AUGLAG_EQ", "GD_STOGO", "GD_STOGO_RAND", "GD_MLSL", "GD_MLSL_LDS"};
// clang-format on

}  // namespace

const NloptAlgorithmInfo* FindNloptAlgorithm(std::string_view name) {
  for (const NloptAlgorithmInfo& info : kAlgorithms) {
    if (name == info.name) return &info;
  }
  return nullptr;
}

std::vector<std::string> NloptAlgorithmNames() {
  std::vector<std::string> names;
  for (const NloptAlgorithmInfo& info : kAlgorithms) names.emplace_back(info.name);
  return names;
}

bool IsGradientNloptAlgorithm(std::string_view name) {
  return std::any_of(kGradientAlgorithms.begin(), kGradientAlgorithms.end(),
                     [&](const char* known) { return name == known; });
}

}  // namespace interlock
