#include "study/runner/study_design.h"

#include <cmath>

namespace interlock {

namespace opt = interlock::optimizers;

std::string VariablePath(const VariableSpec& v) {
  return v.path.empty() ? "/test/parameters/" + v.name : v.path;
}

opt::DesignSpace ToDesignSpace(const StudySpec& spec) {
  opt::DesignSpace space;
  for (const VariableSpec& v : spec.design.variables) {
    opt::DesignVariable d;
    d.name = v.name;
    d.kind = v.kind;  // the same enum (optimizers/variable_kind.h)
    d.lower = v.lower;
    d.upper = v.upper;
    d.initial = v.initial;
    for (const nlohmann::json& c : v.choices)
      d.choices.push_back(c.is_string() ? c.get<std::string>() : c.dump());
    space.variables.push_back(d);
  }
  return space;
}

std::vector<double> StartPoint(const StudySpec& spec) {
  std::vector<double> x;
  for (const VariableSpec& v : spec.design.variables) {
    x.push_back(v.initial
                    ? *v.initial
                    : (v.kind == VariableKind::kCategorical ? 0.0 : 0.5 * (v.lower + v.upper)));
  }
  return x;
}

opt::SearchOptions ToSearchOptions(const SearchSpec& s) {
  opt::SearchOptions o;
  o.algorithm = s.algorithm;
  o.local_algorithm = s.local_algorithm;
  o.maxeval = s.maxeval;
  o.maxtime_s = s.maxtime_s;
  o.xtol_rel = s.xtol_rel;
  o.ftol_rel = s.ftol_rel;
  if (s.initial_step) o.initial_step = *s.initial_step;
  o.population = s.population;
  o.seed = s.seed;
  return o;
}

nlohmann::json ParametersAt(const StudySpec& spec, const std::vector<double>& point) {
  nlohmann::json document = spec.document;
  for (std::size_t i = 0; i < spec.design.variables.size() && i < point.size(); ++i) {
    const VariableSpec& v = spec.design.variables[i];
    const nlohmann::json::json_pointer where(VariablePath(v));
    switch (v.kind) {
      case VariableKind::kContinuous:
        document[where] = point[i];
        break;
      case VariableKind::kInteger:
        document[where] = std::llround(point[i]);
        break;
      case VariableKind::kCategorical:
        document[where] = v.choices.at(static_cast<std::size_t>(std::llround(point[i])));
        break;
    }
  }
  return document.at("test").value("parameters", nlohmann::json::object());
}

}  // namespace interlock
