// Local non-viscous damping (Cundall 1987; PFC "local damping"), shared by the sphere and the
// clump integrators: per component, F <- F - alpha·|F|·sign(v), and likewise for the moment
// with the angular velocity.
#pragma once

#include <cmath>

#include "engine/vec3.h"

namespace interlock {

// magnitude·sign(v) for magnitude >= 0 (sign(0) = 0). A velocity's sign is a coin toss from
// one body to the next: the branches of `v > 0 ? 1 : (v < 0 ? -1 : 0)` mispredicted often
// enough to make damping half of the integrate stage (perf, the cyclic plate test), and the
// bool-to-double conversions that replaced them were a quarter of it. Copying the sign takes
// no branch and is exact (magnitude·±1 is ±magnitude); only v == 0, which is rare and so well
// predicted, is a branch (masking the bits instead measured slower).
inline double TimesSign(double magnitude, double v) {
  return v != 0.0 ? std::copysign(magnitude, v) : 0.0;
}

// Damps force f and torque tq of a body moving with v and w; returns the power the damping
// forces dissipate [W] (multiply by the step for the energy ledger).
inline double ApplyLocalDamping(double alpha, const Vec3& v, const Vec3& w, Vec3& f, Vec3& tq) {
  double power = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double df = alpha * std::abs(f[a]);
    const double dm = alpha * std::abs(tq[a]);
    f[a] -= TimesSign(df, v[a]);
    tq[a] -= TimesSign(dm, w[a]);
    power += df * std::abs(v[a]) + dm * std::abs(w[a]);
  }
  return power;
}

}  // namespace interlock
