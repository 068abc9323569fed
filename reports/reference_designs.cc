#include "reports/reference_designs.h"

#include <fmt/format.h>

namespace interlock {

std::string ReferenceNameOf(const EvaluationRecord& e) {
  static const std::string kPrefix = "reference:";
  return e.phase.rfind(kPrefix, 0) == 0 ? e.phase.substr(kPrefix.size()) : "";
}

std::string DesignVariablesText(const StudySpec& spec, const EvaluationRecord& e) {
  std::string text;
  for (std::size_t i = 0; i < e.point.size(); ++i) {
    const std::string name =
        i < spec.design.variables.size() ? spec.design.variables[i].name : fmt::format("x{}", i);
    const std::string value = i < e.labels.size() && !e.labels[i].empty()
                                  ? e.labels[i]
                                  : fmt::format("{:.3g}", e.point[i]);
    text += fmt::format("{}{} {}", i ? ", " : "", name, value);
  }
  return text;
}

std::vector<NamedDesign> ReportedDesigns(const ResultStore& store, const StudySpec& spec) {
  std::vector<NamedDesign> designs;
  const std::vector<EvaluationRecord>& all = store.evaluations();
  const std::int64_t best = store.best_index();
  if (best >= 0 && best < static_cast<std::int64_t>(all.size())) {
    const EvaluationRecord& e = all[static_cast<std::size_t>(best)];
    designs.push_back({&e, fmt::format("best design (evaluation {})", e.index), true});
  }
  for (const ReferenceDesignSpec& r : spec.confirm.references) {
    const EvaluationRecord* latest = nullptr;
    for (const EvaluationRecord& e : all) {
      // "reference:NAME"; a store written before the phase carried the name says "reference"
      // and the reference is known by its point.
      const bool named = ReferenceNameOf(e) == r.name;
      const bool by_point = e.phase == "reference" && e.point == r.point;
      if (named || by_point) latest = &e;
    }
    if (latest) designs.push_back({latest, r.name, false});
  }
  return designs;
}

}  // namespace interlock
