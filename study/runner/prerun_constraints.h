// Constraints on figures a virtual test knows before it runs (VirtualTest::Estimates(): particle
// counts, cost), and the designs chosen with them: the initial design spread over the points
// that meet them, and the sample that tells whether any design does.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "optimizers/doe.h"
#include "study/config/study_spec.h"
#include "study/virtual_test/interface.h"

namespace interlock {

// The constraints on figures the test knows before running: checked at any point without
// simulating it.
class PrerunConstraints {
 public:
  PrerunConstraints(const StudySpec& spec, const VirtualTest& test);
  bool empty() const { return which_.empty(); }
  // Whether /search/constraints/`constraint` is on an estimate (checked here, not by running).
  bool Covers(std::size_t constraint) const;

  // The constraint's value at x: <= 0 when met; relative to the bound's magnitude, NaN when the
  // test has no estimate there.
  double RelativeViolation(std::size_t constraint, const std::vector<double>& x) const;
  // The estimated metric of the constraint at x (NaN when the test has none).
  double Value(std::size_t constraint, const std::vector<double>& x) const;
  // "" when x meets every pre-run constraint, else which one it breaks and by how much (the
  // test estimates x once); `worst` receives the largest relative violation.
  std::string Why(const std::vector<double>& x, double* worst = nullptr) const;
  // The constraint's bounds as text (">= 1, <= 2").
  static std::string Bounds(const ConstraintSpec& c);

 private:
  std::map<std::string, double> Estimate(const std::vector<double>& x) const;

  const StudySpec& spec_;
  const VirtualTest& test_;
  std::vector<std::size_t> which_;  // indices of the constraints on estimates
};

// The initial design: a Latin hypercube of `points`, or (feasible_only) the maximin subset of
// the feasible points of a Latin hypercube 4, 8, 16, 32 or 64 times larger, the first that
// holds enough of them (the largest's, however few, when none does). The same seed gives the
// same design.
optimizers::DesignPoints InitialDesign(const StudySpec& spec, const PrerunConstraints& prerun);

// Points spread over the design space (its corners and a Latin hypercube) to tell whether any
// design meets the pre-run constraints.
optimizers::DesignPoints FeasibilitySample(const StudySpec& spec);

}  // namespace interlock
