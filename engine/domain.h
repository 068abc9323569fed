// Domain: the simulation box and which of its axes are periodic.
//
// Periodic axes wrap positions into [lower, upper) and contacts use the minimum image. A
// non-periodic axis is open: its bounds only limit where bodies may be placed (checked before
// a run) and walls, not the domain, confine the bodies along it.
#pragma once

#include <array>

#include "engine/vec3.h"

namespace interlock {

struct Domain {
  Vec3 lower{0.0, 0.0, 0.0};  // m
  Vec3 upper{1.0, 1.0, 1.0};  // m
  std::array<bool, 3> periodic{false, false, false};

  Vec3 Lengths() const { return upper - lower; }
  bool AnyPeriodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  // Wraps a position into the box along the periodic axes.
  Vec3 Wrap(Vec3 p) const {
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const double length = upper[a] - lower[a];
      double t = p[a] - lower[a];
      t -= length * std::floor(t / length);
      if (t >= length) t = 0.0;  // floor rounding at the top edge
      p[a] = lower[a] + t;
      if (p[a] >= upper[a]) p[a] = lower[a];  // lower + t can round up to upper
    }
    return p;
  }

  // Minimum-image separation b - a along the periodic axes.
  Vec3 MinimumImage(Vec3 d) const {
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const double length = upper[a] - lower[a];
      d[a] -= length * std::round(d[a] / length);
    }
    return d;
  }
};

}  // namespace interlock
