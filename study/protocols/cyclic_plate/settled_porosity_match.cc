#include "study/protocols/cyclic_plate/settled_porosity_match.h"

#include <algorithm>
#include <cmath>

namespace interlock::cyclic {

SettledPorosityMatch::SettledPorosityMatch(double target, double tolerance, int max_tries,
                                           double poured_porosity)
    : target_(target),
      tolerance_(tolerance),
      max_tries_(std::max(1, max_tries)),
      poured_porosity_(poured_porosity),
      next_stop_(target) {}

bool SettledPorosityMatch::Add(const SettledTry& t) {
  tries_.push_back(t);
  const double miss = t.settled_porosity - target_;  // > 0: too loose
  if (std::abs(miss) <= tolerance_) {
    outcome_ = "matched";
    return false;
  }
  if (miss < 0.0 && !t.compacted) {
    outcome_ = "poured denser";  // a looser layer than the uncompacted one is out of reach
    return false;
  }
  if (miss > 0.0 && t.refused) {
    outcome_ = "refused looser";  // the surcharge can compact it no further
    return false;
  }
  if (static_cast<int>(tries_.size()) >= max_tries_) {
    outcome_ = "tries exhausted";
    return false;
  }
  // Next stop: shifted by the miss (the settling's shift taken as constant), or by the secant
  // through the last two tries when it has a sane slope (settled porosity rising with the stop).
  double next = t.stop_porosity - miss;
  if (tries_.size() >= 2) {
    const SettledTry& a = tries_[tries_.size() - 2];
    const double ds = t.stop_porosity - a.stop_porosity;
    const double dp = t.settled_porosity - a.settled_porosity;
    if (ds != 0.0) {
      const double slope = dp / ds;
      if (slope >= 0.2 && slope <= 5.0) next = t.stop_porosity - miss / slope;
    }
  }
  // A stop at or above the poured porosity means no compaction at all: try it once.
  next = std::min(next, poured_porosity_);
  for (const SettledTry& before : tries_) {
    const bool both_uncompacted = next >= poured_porosity_ && !before.compacted;
    if (std::abs(before.stop_porosity - next) < 1e-6 || both_uncompacted) {
      outcome_ = "stop repeated";
      return false;
    }
  }
  next_stop_ = next;
  return true;
}

std::size_t SettledPorosityMatch::BestTry() const {
  std::size_t best = 0;
  for (std::size_t k = 1; k < tries_.size(); ++k) {
    if (std::abs(tries_[k].settled_porosity - target_) <
        std::abs(tries_[best].settled_porosity - target_)) {
      best = k;
    }
  }
  return best;
}

}  // namespace interlock::cyclic
