// The study's design space as the optimizers see it: the config's design variables mapped to
// optimizers::DesignSpace, the start point, the search options, and a design point written back
// into the test's parameters (what one evaluation runs).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "optimizers/design_space.h"
#include "optimizers/nlopt_search.h"
#include "study/config/study_spec.h"

namespace interlock {

// The JSON pointer a variable sets: its `path`, or /test/parameters/NAME.
std::string VariablePath(const VariableSpec& v);

optimizers::DesignSpace ToDesignSpace(const StudySpec& spec);

// Each variable's `initial` value, else the middle of its bounds (the first choice of a
// categorical one).
std::vector<double> StartPoint(const StudySpec& spec);

optimizers::SearchOptions ToSearchOptions(const SearchSpec& s);

// The design point written into a copy of the study document (each variable at its path) and
// the test's parameters taken from it: what one evaluation runs.
nlohmann::json ParametersAt(const StudySpec& spec, const std::vector<double>& point);

}  // namespace interlock
