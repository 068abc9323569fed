#include "study/protocols/cyclic_plate/compaction_monitor.h"

namespace interlock::cyclic {

std::string ToString(CompactionState state) {
  switch (state) {
    case CompactionState::kCompacting: return "compacting";
    case CompactionState::kReached: return "porosity reached";
    case CompactionState::kRefused: return "refusal";
  }
  return "?";
}

CompactionState CompactionMonitor::Add(double time, double porosity, bool surcharge_resting) {
  if (rule_.stop_porosity > 0.0 && porosity <= rule_.stop_porosity) {
    return CompactionState::kReached;
  }
  if (!surcharge_resting) {  // falling, or bouncing: the window starts again
    resting_.clear();
    return CompactionState::kCompacting;
  }
  resting_.push_back({time, porosity});
  if (!(rule_.refusal_change > 0.0)) return CompactionState::kCompacting;
  // Keep exactly one reading at or before time - window: the start of the window.
  // (1 ns of slack: readings every 10 ms land on the window's edge up to round-off.)
  const double window_start = time - rule_.refusal_window + 1e-9;
  while (resting_.size() >= 2 && resting_[1].time <= window_start) resting_.pop_front();
  const Reading& oldest = resting_.front();
  if (oldest.time <= window_start && oldest.porosity - porosity < rule_.refusal_change) {
    return CompactionState::kRefused;
  }
  return CompactionState::kCompacting;
}

}  // namespace interlock::cyclic
