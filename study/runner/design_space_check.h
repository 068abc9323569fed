// The test's own check of every point a study can visit, before any run.
//
// Checking only the start point lets a design variable's range carry the test outside what it
// accepts: a sweep of radius_multiplier over [-3, 5] passed `interlock check` and ran λ = -3
// with whatever a run does with bad input. So each design variable is written, one at a time
// (the others at the start point), at every value the study can give it, and the test's
// Check() runs there:
//  - a continuous variable: its lower and upper bound, and each interior level of a grid sweep
//    (a Latin hypercube's points lie between the bounds);
//  - an integer variable: every whole number in its bounds (a grid and a rounded Latin
//    hypercube can visit each), the bounds alone beyond kMaxWholeNumbersChecked;
//  - a categorical variable: every choice (numbers, strings, booleans alike).
// An issue the value raises (one the start point does not) is reported at the variable's own
// pointer — /design/variables/0/lower, /design/variables/2/choices/1, /design/variables/0 for a
// grid level — naming the variable, where its value goes and the test's rule:
//   /design/variables/0/lower = -3: the value of design variable "radius_multiplier" at
//   /test/parameters/radius_multiplier must be > 0
// The start point's own issues at a variable's parameter are said at the variable too (its
// `initial`, its first choice, or the variable for the middle of its bounds).
// The check assumes no more than the test's Check() states: interval rules are caught at the
// bounds, a rule over a set of values (an integer's parity, a choice's type) at the values.
#pragma once

#include <cstddef>
#include <vector>

#include "study/config/config_error.h"
#include "study/config/study_spec.h"

namespace interlock {

class VirtualTest;

// An integer variable with more whole numbers than this is checked at its bounds only.
inline constexpr std::size_t kMaxWholeNumbersChecked = 1000;

// Every issue of the test parameters of `spec`: the test is known, every variable's path lies
// under /test/parameters, the test accepts its parameters at the start point and at every value
// of every design variable (above). Does not throw.
std::vector<ConfigIssue> CheckTestParameters(const StudySpec& spec);

// Only the design-space part, for a test already made: the issues the values of the design
// variables raise beyond those of the start point (`start_issues`, the test's Check() there).
std::vector<ConfigIssue> CheckDesignSpace(const StudySpec& spec, const VirtualTest& test,
                                          const std::vector<ConfigIssue>& start_issues);

}  // namespace interlock
