// When the surcharge's compaction of a finished layer ends (thesis §5.3.2: "the surcharge clump
// was not removed until a target porosity was attained").
//
// Two rules, either or both:
//   - a porosity to reach (stop_porosity > 0): compaction ends as soon as the layer is at or
//     below it;
//   - refusal (refusal_change > 0): compaction ends when the porosity fell by less than
//     refusal_change over the last refusal_window of simulated time with the surcharge resting
//     on the layer — the surcharge can do no more. It is the laboratory's "compaction to
//     refusal" (e.g. BS EN 13286-4, vibrating hammer: compact until no further settlement),
//     and it gives a stabilized specimen and its twin the same compactive effort rather than
//     the same density.
// Readings taken while the surcharge is still falling onto the layer (not resting) do not count
// towards refusal: its first tens of milliseconds change nothing and would read as refusal.
#pragma once

#include <deque>
#include <string>

namespace interlock::cyclic {

struct CompactionRule {
  double stop_porosity = 0.0;   // end at or below this porosity [-] (0: no such target)
  double refusal_change = 0.0;  // refusal: less porosity decrease than this ... [-] (0: off)
  double refusal_window = 0.05;  // ... over this simulated time, surcharge resting [s]
};

enum class CompactionState {
  kCompacting,  // go on
  kReached,     // at or below stop_porosity
  kRefused,     // the porosity stopped falling
};

std::string ToString(CompactionState state);

class CompactionMonitor {
 public:
  explicit CompactionMonitor(const CompactionRule& rule) : rule_(rule) {}

  // One reading: simulated time [s], the layer's porosity, and whether the surcharge rests on
  // the layer (carries most of its weight). Readings come in increasing time.
  CompactionState Add(double time, double porosity, bool surcharge_resting);

 private:
  struct Reading {
    double time;
    double porosity;
  };
  CompactionRule rule_;
  std::deque<Reading> resting_;  // readings since the surcharge came to rest, oldest first
};

}  // namespace interlock::cyclic
