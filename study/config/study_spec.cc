#include "study/config/study_spec.h"

namespace interlock {

const char* ToString(StudyKind kind) {
  switch (kind) {
    case StudyKind::kSingle:
      return "single";
    case StudyKind::kSweep:
      return "sweep";
    case StudyKind::kOptimize:
      return "optimize";
    case StudyKind::kCalibrate:
      return "calibrate";
  }
  return "?";
}

const char* ToString(VariableKind kind) { return optimizers::VariableKindName(kind); }

const char* ToString(SweepMethod method) {
  switch (method) {
    case SweepMethod::kGrid:
      return "grid";
    case SweepMethod::kLatinHypercube:
      return "latin_hypercube";
  }
  return "?";
}

const char* ToString(ObjectiveSense sense) {
  switch (sense) {
    case ObjectiveSense::kMinimize:
      return "minimize";
    case ObjectiveSense::kMaximize:
      return "maximize";
  }
  return "?";
}

}  // namespace interlock
