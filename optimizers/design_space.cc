#include "optimizers/design_space.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace interlock::optimizers {

double DesignVariable::LowerBound() const {
  return kind == VariableKind::kCategorical ? 0.0 : lower;
}

double DesignVariable::UpperBound() const {
  if (kind == VariableKind::kCategorical) {
    return choices.empty() ? 0.0 : static_cast<double>(choices.size() - 1);
  }
  return upper;
}

std::size_t DesignVariable::LevelCount() const {
  switch (kind) {
    case VariableKind::kContinuous:
      return 0;
    case VariableKind::kInteger:
      return static_cast<std::size_t>(upper - lower) + 1;
    case VariableKind::kCategorical:
      return choices.size();
  }
  return 0;
}

void DesignVariable::Validate() const {
  if (name.empty()) throw std::invalid_argument("design variable: name must not be empty");
  const auto fail = [this](const std::string& rule) {
    throw std::invalid_argument(fmt::format("design variable '{}': {}", name, rule));
  };
  if (kind == VariableKind::kCategorical) {
    if (choices.empty()) fail("choices must list at least one choice for a categorical variable");
    std::set<std::string> seen;
    for (const std::string& choice : choices) {
      if (!seen.insert(choice).second) fail(fmt::format("choices: '{}' appears twice", choice));
    }
  } else {
    if (!choices.empty()) {
      fail(fmt::format("choices are only for categorical variables, not {} ones",
                       VariableKindName(kind)));
    }
    if (!std::isfinite(lower)) fail(fmt::format("lower ({}) must be finite", lower));
    if (!std::isfinite(upper)) fail(fmt::format("upper ({}) must be finite", upper));
    if (!(lower < upper)) {
      fail(fmt::format("lower ({}) must be below upper ({})", lower, upper));
    }
    if (kind == VariableKind::kInteger) {
      if (lower != std::floor(lower)) {
        fail(fmt::format("lower ({}) must be a whole number for an integer variable", lower));
      }
      if (upper != std::floor(upper)) {
        fail(fmt::format("upper ({}) must be a whole number for an integer variable", upper));
      }
      // Levels are counted in a size_t and enumerated by grids; 2^53 keeps every level exact.
      if (upper - lower > 9007199254740992.0) fail("the range upper - lower is above 2^53");
    }
  }
  if (initial) {
    const double x = *initial;
    if (!std::isfinite(x) || x < LowerBound() || x > UpperBound()) {
      fail(fmt::format("initial ({}) must lie in [{}, {}]", x, LowerBound(), UpperBound()));
    }
    if (IsDiscrete() && x != std::floor(x)) {
      fail(fmt::format("initial ({}) must be a whole number for a {} variable", x,
                       VariableKindName(kind)));
    }
  }
}

bool DesignSpace::IsContinuous() const {
  return std::all_of(variables.begin(), variables.end(),
                     [](const DesignVariable& v) { return !v.IsDiscrete(); });
}

std::size_t DesignSpace::IndexOf(std::string_view name) const {
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (variables[i].name == name) return i;
  }
  throw std::invalid_argument(fmt::format("design space has no variable '{}'", name));
}

std::vector<double> DesignSpace::LowerBounds() const {
  std::vector<double> result;
  result.reserve(variables.size());
  for (const DesignVariable& v : variables) result.push_back(v.LowerBound());
  return result;
}

std::vector<double> DesignSpace::UpperBounds() const {
  std::vector<double> result;
  result.reserve(variables.size());
  for (const DesignVariable& v : variables) result.push_back(v.UpperBound());
  return result;
}

std::vector<double> DesignSpace::InitialPoint() const {
  std::vector<double> result;
  result.reserve(variables.size());
  for (const DesignVariable& v : variables) {
    if (v.initial) {
      result.push_back(*v.initial);
      continue;
    }
    const double middle = 0.5 * (v.LowerBound() + v.UpperBound());
    result.push_back(v.IsDiscrete() ? std::floor(middle) : middle);
  }
  return result;
}

std::vector<double> DesignSpace::Clip(const std::vector<double>& point) const {
  std::vector<double> result(point);
  const std::size_t n = std::min(point.size(), variables.size());
  for (std::size_t i = 0; i < n; ++i) {
    const DesignVariable& v = variables[i];
    double x = result[i];
    if (std::isnan(x)) continue;
    if (v.IsDiscrete()) x = std::round(x);
    result[i] = std::clamp(x, v.LowerBound(), v.UpperBound());
  }
  return result;
}

std::vector<double> DesignSpace::ToUnit(const std::vector<double>& point) const {
  CheckPoint(point, "ToUnit");
  std::vector<double> result(point.size());
  for (std::size_t i = 0; i < point.size(); ++i) {
    const DesignVariable& v = variables[i];
    const double lo = v.LowerBound();
    if (v.IsDiscrete()) {
      const double levels = static_cast<double>(v.LevelCount());
      result[i] = (point[i] - lo + 0.5) / levels;
    } else {
      result[i] = (point[i] - lo) / (v.UpperBound() - lo);
    }
  }
  return result;
}

std::vector<double> DesignSpace::FromUnit(const std::vector<double>& unit_point) const {
  if (unit_point.size() != variables.size()) {
    throw std::invalid_argument(fmt::format("FromUnit: point has {} coordinates, the space {}",
                                            unit_point.size(), variables.size()));
  }
  std::vector<double> result(unit_point.size());
  for (std::size_t i = 0; i < unit_point.size(); ++i) {
    const DesignVariable& v = variables[i];
    const double u = std::clamp(unit_point[i], 0.0, 1.0);
    const double lo = v.LowerBound();
    if (v.IsDiscrete()) {
      const double levels = static_cast<double>(v.LevelCount());
      // u == 1 would open a cell past the last level; it belongs to the last one.
      const double cell = std::min(std::floor(u * levels), levels - 1.0);
      result[i] = lo + cell;
    } else {
      // lo + u*(hi - lo) can overshoot hi by an ulp; clamp keeps the point admissible.
      result[i] = std::clamp(lo + u * (v.UpperBound() - lo), lo, v.UpperBound());
    }
  }
  return result;
}

void DesignSpace::CheckPoint(const std::vector<double>& point, std::string_view what) const {
  if (point.size() != variables.size()) {
    throw std::invalid_argument(fmt::format("{}: point has {} coordinates, the design space {}",
                                            what, point.size(), variables.size()));
  }
  for (std::size_t i = 0; i < point.size(); ++i) {
    const DesignVariable& v = variables[i];
    const double x = point[i];
    if (!std::isfinite(x) || x < v.LowerBound() || x > v.UpperBound()) {
      throw std::invalid_argument(fmt::format("{}: '{}' = {} lies outside [{}, {}]", what, v.name,
                                              x, v.LowerBound(), v.UpperBound()));
    }
    if (v.IsDiscrete() && x != std::floor(x)) {
      throw std::invalid_argument(fmt::format("{}: '{}' = {} is not a level of a {} variable", what,
                                              v.name, x, VariableKindName(v.kind)));
    }
  }
}

void DesignSpace::Validate() const {
  std::set<std::string> names;
  for (const DesignVariable& v : variables) {
    v.Validate();
    if (!names.insert(v.name).second) {
      throw std::invalid_argument(
          fmt::format("design variable '{}': name appears twice in the design space", v.name));
    }
  }
}

}  // namespace interlock::optimizers
