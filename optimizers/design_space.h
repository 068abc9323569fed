// DesignSpace: the variables a search or a design of experiments moves, with their bounds.
//
// The optimizers layer sees a study only through this and a callable objective (DESIGN.md):
// the study maps its JSON design variables onto DesignVariable and reads points back as plain
// std::vector<double>, one entry per variable in declaration order.
//
// Kinds:
//  - continuous: any value in [lower, upper];
//  - integer: whole numbers in [lower, upper] (lower and upper are whole numbers themselves);
//  - categorical: one of `choices`; a point holds the choice's index 0..choices.size()-1 as a
//    double, and lower/upper are not read (LowerBound()/UpperBound() give the index range).
//
// NLopt searches (nlopt_search.h) take continuous spaces only; integer and categorical
// variables are for designs of experiments (doe.h), where rounding does not mislead a local
// model of the objective.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "optimizers/variable_kind.h"

namespace interlock::optimizers {

struct DesignVariable {
  std::string name;  // unique within its space; used in every message about it
  VariableKind kind = VariableKind::kContinuous;
  double lower = 0.0;  // [variable's unit]; not read for categorical variables
  double upper = 1.0;  // [variable's unit]; not read for categorical variables
  // Starting value for local searches [variable's unit; choice index for categorical]; unset
  // takes the middle of the range (rounded down to a level for discrete kinds).
  std::optional<double> initial;
  std::vector<std::string> choices;  // categorical only: at least one, all distinct

  // Effective bounds: lower/upper, or 0 and choices.size()-1 for a categorical variable.
  double LowerBound() const;
  double UpperBound() const;
  // Number of admissible values of a discrete variable (0 for a continuous one).
  std::size_t LevelCount() const;
  bool IsDiscrete() const { return kind != VariableKind::kContinuous; }

  // Throws std::invalid_argument naming the variable and the field: empty name, non-finite or
  // crossed bounds, non-integral bounds of an integer variable, choices on a non-categorical
  // variable, missing or repeated choices, an initial value outside the bounds or off a level.
  void Validate() const;
};

struct DesignSpace {
  std::vector<DesignVariable> variables;

  std::size_t Dimension() const { return variables.size(); }
  // True when every variable is continuous (what an NLopt search needs).
  bool IsContinuous() const;
  // Index of the variable called `name`; throws std::invalid_argument when there is none.
  std::size_t IndexOf(std::string_view name) const;

  std::vector<double> LowerBounds() const;
  std::vector<double> UpperBounds() const;
  // Each variable's `initial`, or the middle of its range (discrete: the level at or below it).
  std::vector<double> InitialPoint() const;

  // Clamps each coordinate into its bounds and rounds discrete coordinates to the nearest
  // level, so that the result is always an admissible point. NaN coordinates stay NaN.
  std::vector<double> Clip(const std::vector<double>& point) const;

  // Maps to and from the unit cube [0, 1]^n. Continuous variables map linearly. A discrete
  // variable with k levels owns k equal cells of [0, 1): level i maps to the centre
  // (i + 0.5)/k and any u in [i/k, (i+1)/k) maps back to level i, so a uniform u gives each
  // level the same probability (what Latin hypercube sampling needs). FromUnit(ToUnit(x)) == x
  // for admissible x up to rounding of continuous coordinates.
  std::vector<double> ToUnit(const std::vector<double>& point) const;
  std::vector<double> FromUnit(const std::vector<double>& unit_point) const;

  // Throws std::invalid_argument when `point` has the wrong dimension, or a coordinate is
  // non-finite, outside its bounds or off a level; `what` starts the message.
  void CheckPoint(const std::vector<double>& point, std::string_view what) const;

  // Each variable's Validate(), plus unique names. An empty space is valid (Dimension() 0) but
  // is refused by the searches and designs, which say so.
  void Validate() const;
};

}  // namespace interlock::optimizers
