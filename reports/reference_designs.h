// The designs a report puts side by side: the study's best one and each named reference design
// (an optimize study's confirmation stage runs them as phase "reference:NAME"), with the names a
// person reads them by — a reference's name, a design's variables with their names — rather
// than an evaluation number.
#pragma once

#include <string>
#include <vector>

#include "study/config/study_spec.h"
#include "study/store/result_store.h"

namespace interlock {

struct NamedDesign {
  const EvaluationRecord* record = nullptr;
  std::string label;  // "best (evaluation 7)", "BM70"
  bool best = false;
};

// The best evaluation first (when there is one), then the latest evaluation of each reference,
// in the order the study names them.
std::vector<NamedDesign> ReportedDesigns(const ResultStore& store, const StudySpec& spec);

// The reference's name when `e` is one ("reference:BM70" -> "BM70"), else "".
std::string ReferenceNameOf(const EvaluationRecord& e);

// The design's variables with their names, to 3 significant digits:
// "dmax_over_rib 0.7, size_ratio 2.1, fines_mass_fraction 0.4".
std::string DesignVariablesText(const StudySpec& spec, const EvaluationRecord& e);

}  // namespace interlock
