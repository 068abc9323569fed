// RunStatus: how a run of steps ended (DESIGN.md tier 3: numerical anomalies).
#pragma once

#include <cstdint>
#include <string>

#include "engine/bodies.h"

namespace interlock {

enum class Anomaly {
  kNone,
  kNotFinite,         // a position, velocity or force became NaN or infinite
  kRunaway,           // a body moved more than max_step_travel_ratio × its radius in one step
  kExcessiveOverlap,  // an overlap beyond max_overlap_ratio × the smaller radius
};

struct RunStatus {
  Anomaly anomaly = Anomaly::kNone;
  std::int64_t step = 0;  // step at which it was detected
  BodyId body = 0;        // the body concerned (first one found)
  std::string message;    // what happened and what to change

  bool ok() const { return anomaly == Anomaly::kNone; }
};

}  // namespace interlock
