// The kinds of design variable, shared by the optimizers (DesignVariable) and the study specs
// (study/config/study_spec.h VariableSpec), so that a study's variable maps onto a search's
// without a translation table. Header-only: the config layer uses it without linking this one.
#pragma once

namespace interlock::optimizers {

enum class VariableKind { kContinuous, kInteger, kCategorical };

// "continuous", "integer", "categorical": the spelling of the study documents' "kind".
constexpr const char* VariableKindName(VariableKind kind) {
  switch (kind) {
    case VariableKind::kContinuous:
      return "continuous";
    case VariableKind::kInteger:
      return "integer";
    case VariableKind::kCategorical:
      return "categorical";
  }
  return "unknown";
}

}  // namespace interlock::optimizers
