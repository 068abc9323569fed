// Matching a porosity at rest: the unstabilized twin of a stabilized specimen is to have the
// same layer porosity as the stabilized one once both have settled (thesis §5.3.2 gives one
// target porosity for all its specimens).
//
// Why a search: the surcharge's compaction can be stopped at a porosity, but the final settling
// (surcharge lifted, friction raised to its loading value) still moves the layer by a few
// thousandths, and not the same way for both cases. A layer stopped mid-compaction goes on
// packing as it comes to rest (a BM50 twin: 0.3704 stopped, 0.3690 settled), while one
// compacted to refusal rebounds (its stabilized specimen: 0.3709 → 0.3715). A rut that moves
// by ~45 % per 0.003 of porosity cannot be compared across such a bias.
//
// So the preparation keeps the state before compaction, and tries stop porosities from it until
// the settled porosity is within tolerance of the target. SettledPorosityMatch proposes them:
// the first at the target itself, the next shifted by the last miss (the settling's shift is
// nearly constant), then by the secant through the last two tries; it gives up when a try
// cannot be improved on (poured denser than the target and not compacted at all, or refused
// looser than it), when a stop repeats, or after max_tries.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace interlock::cyclic {

struct SettledTry {
  double stop_porosity = 0.0;     // the compaction was to end at or below this [-]
  double settled_porosity = 0.0;  // the layer's porosity at rest afterwards [-]
  bool compacted = false;         // the surcharge went on at all
  bool refused = false;           // it ended by refusal (or the time limit), above the stop
};

class SettledPorosityMatch {
 public:
  // `poured_porosity`: the layer's porosity before compaction (a stop at or above it means no
  // compaction). max_tries >= 1.
  SettledPorosityMatch(double target, double tolerance, int max_tries, double poured_porosity);

  double FirstStop() const { return target_; }
  // Records a try; true when another should be made, from the same state, at NextStop().
  bool Add(const SettledTry& t);
  double NextStop() const { return next_stop_; }

  std::size_t BestTry() const;  // the try closest to the target
  const std::vector<SettledTry>& tries() const { return tries_; }
  // Why the search ended: "matched", "poured denser" (not compacted, already below the target),
  // "refused looser" (compacted as far as it goes, still above), "stop repeated" or
  // "tries exhausted".
  const std::string& outcome() const { return outcome_; }

 private:
  double target_;
  double tolerance_;
  int max_tries_;
  double poured_porosity_;
  std::vector<SettledTry> tries_;
  double next_stop_;
  std::string outcome_;
};

}  // namespace interlock::cyclic
