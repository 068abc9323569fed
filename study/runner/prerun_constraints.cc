#include "study/runner/prerun_constraints.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "study/runner/study_design.h"

namespace interlock {
namespace {

namespace opt = interlock::optimizers;

template <typename T>
bool Contains(const std::vector<T>& list, const T& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

double Lookup(const std::map<std::string, double>& estimate, const std::string& metric) {
  const auto it = estimate.find(metric);
  return it == estimate.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

// c(x) relative to the bound: <= 0 when met (NaN when the value is).
double Violation(const ConstraintSpec& c, double value) {
  if (std::isnan(value)) return value;
  double v = -std::numeric_limits<double>::infinity();
  if (c.upper) v = std::max(v, (value - *c.upper) / std::max(std::abs(*c.upper), 1e-300));
  if (c.lower) v = std::max(v, (*c.lower - value) / std::max(std::abs(*c.lower), 1e-300));
  return v;
}

}  // namespace

PrerunConstraints::PrerunConstraints(const StudySpec& spec, const VirtualTest& test)
    : spec_(spec), test_(test) {
  const std::vector<std::string> estimates = test.Estimates();
  for (std::size_t c = 0; c < spec.search.constraints.size(); ++c) {
    if (Contains(estimates, spec.search.constraints[c].metric)) which_.push_back(c);
  }
}

bool PrerunConstraints::Covers(std::size_t constraint) const {
  return Contains(which_, constraint);
}

double PrerunConstraints::RelativeViolation(std::size_t constraint,
                                            const std::vector<double>& x) const {
  return Violation(spec_.search.constraints[constraint], Value(constraint, x));
}

double PrerunConstraints::Value(std::size_t constraint, const std::vector<double>& x) const {
  return Lookup(Estimate(x), spec_.search.constraints[constraint].metric);
}

std::string PrerunConstraints::Why(const std::vector<double>& x, double* worst) const {
  const std::map<std::string, double> estimate = Estimate(x);
  std::string why;
  double largest = 0.0;
  for (std::size_t c : which_) {
    const ConstraintSpec& spec = spec_.search.constraints[c];
    const double value = Lookup(estimate, spec.metric);
    const double v = Violation(spec, value);
    if (!(v <= 0.0)) {
      why += fmt::format("{}{} = {:.6g} breaks /search/constraints/{} ({})",
                         why.empty() ? "" : "; ", spec.metric, value, c, Bounds(spec));
      largest = std::max(largest, std::isnan(v) ? 1.0 : v);
    }
  }
  if (worst) *worst = largest;
  return why;
}

std::string PrerunConstraints::Bounds(const ConstraintSpec& c) {
  std::string b;
  if (c.lower) b += fmt::format(">= {:.6g}", *c.lower);
  if (c.upper) b += fmt::format("{}<= {:.6g}", b.empty() ? "" : ", ", *c.upper);
  return b;
}

std::map<std::string, double> PrerunConstraints::Estimate(const std::vector<double>& x) const {
  return test_.Estimate(ParametersAt(spec_, x));
}

opt::DesignPoints InitialDesign(const StudySpec& spec, const PrerunConstraints& prerun) {
  const opt::DesignSpace space = ToDesignSpace(spec);
  opt::LatinHypercubeOptions lhs;
  lhs.points = spec.search.initial_design.points;
  lhs.seed = spec.search.seed;
  if (!spec.search.initial_design.feasible_only || prerun.empty()) {
    return opt::LatinHypercube(space, lhs);
  }
  const int wanted = spec.search.initial_design.points;
  opt::DesignPoints feasible;
  for (int factor = 4; factor <= 64; factor *= 2) {
    lhs.points = wanted * factor;
    feasible.clear();
    for (const std::vector<double>& x : opt::LatinHypercube(space, lhs)) {
      if (prerun.Why(x).empty()) feasible.push_back(x);
    }
    if (feasible.size() >= static_cast<std::size_t>(wanted)) break;
  }
  return opt::MaximinSubset(space, feasible, wanted);
}

opt::DesignPoints FeasibilitySample(const StudySpec& spec) {
  const opt::DesignSpace space = ToDesignSpace(spec);
  opt::LatinHypercubeOptions lhs;
  lhs.points = 256;
  lhs.seed = 1;
  opt::DesignPoints points = opt::LatinHypercube(space, lhs);
  const std::size_t d = spec.design.variables.size();
  if (d <= 10) {
    for (std::size_t mask = 0; mask < (std::size_t{1} << d); ++mask) {
      std::vector<double> corner;
      for (std::size_t i = 0; i < d; ++i) {
        const VariableSpec& v = spec.design.variables[i];
        const double hi =
            v.kind == VariableKind::kCategorical ? double(v.choices.size()) - 1.0 : v.upper;
        const double lo = v.kind == VariableKind::kCategorical ? 0.0 : v.lower;
        corner.push_back((mask >> i) & 1u ? hi : lo);
      }
      points.push_back(corner);
    }
  }
  points.push_back(StartPoint(spec));
  return points;
}

}  // namespace interlock
