// The linear contact law of engine/linear_contact.h on two contacts at once, one per lane
// (engine/vec3x2.h says why). Same conventions and same steps (Itasca PFC 5.0, Linear Model;
// thesis §4.2, pp. 73-78), written lane-wise so that each lane gives the bits of
// LinearContactForce: the branches of the scalar law become lane selects, and each select
// keeps the value the scalar branch would have produced (a non-sliding lane is scaled by
// exactly 1, a lane without effective-mass damping adds exactly 0).
// The two lanes may use different coefficients (two pair kinds).
#pragma once

#include "engine/contact_properties.h"
#include "engine/vec3x2.h"

namespace interlock {

// The coefficients of two contacts, one per lane.
struct LinearCoefficientsX2 {
  Double2 kn, ks, friction, cn_absolute, cn_per_sqrt_mass, cs_absolute, cs_per_sqrt_mass;
  Mask2 no_tension, shear_dashpot_off_when_sliding, rotate_shear;
  bool uses_effective_mass;  // either lane
  bool any_rotate_shear;     // either lane

  static LinearCoefficientsX2 Pack(const LinearCoefficients& a, const LinearCoefficients& b) {
    const auto flag = [](bool fa, bool fb) { return Mask2{fa ? -1LL : 0LL, fb ? -1LL : 0LL}; };
    return {Double2{a.kn, b.kn},
            Double2{a.ks, b.ks},
            Double2{a.friction, b.friction},
            Double2{a.cn_absolute, b.cn_absolute},
            Double2{a.cn_per_sqrt_mass, b.cn_per_sqrt_mass},
            Double2{a.cs_absolute, b.cs_absolute},
            Double2{a.cs_per_sqrt_mass, b.cs_per_sqrt_mass},
            flag(a.no_tension, b.no_tension),
            flag(a.shear_dashpot_off_when_sliding, b.shear_dashpot_off_when_sliding),
            flag(a.rotate_shear, b.rotate_shear),
            a.uses_effective_mass() || b.uses_effective_mass(),
            a.rotate_shear || b.rotate_shear};
  }
};

// Each lane's dissipation increments; the caller adds them to the ledger lane 0 first, and a
// lane's slip only where it slid, as the scalar law does contact by contact.
struct ContactDissipationX2 {
  Double2 dashpot;
  Double2 slip;
  Mask2 sliding;
};

// kMayRotateShear as in LinearContactForce.
template <bool kTrackEnergy, bool kMayRotateShear>
inline Vec3x2 LinearContactForceX2(const LinearCoefficientsX2& c, const Vec3x2& normal,
                                   Double2 overlap, const Vec3x2& relative_velocity,
                                   const Vec3x2& spin_i, const Vec3x2& spin_j,
                                   Double2 inv_mass_sum, double dt, Vec3x2& shear_force,
                                   ContactDissipationX2* dissipation) {
  const Double2 vn = Dot(relative_velocity, normal);
  const Vec3x2 vt = relative_velocity - vn * normal;

  // Step 1: normal spring, no tension.
  const Double2 fn_linear = c.kn * overlap;

  // Step 2: old shear force into the current plane (projected, or rotated keeping |Fs| with the
  // twist: ShearIntoNewPlane in engine/linear_contact.h, the same operations in the same
  // order; a lane that projects, or whose turned force is zero, keeps the projection), plus
  // the increment ks·v_t·dt.
  Vec3x2 fs = shear_force - Dot(shear_force, normal) * normal;
  if (kMayRotateShear && c.any_rotate_shear) {
    const Double2 twist = (0.5 * Dot(spin_i + spin_j, normal)) * dt;
    const Vec3x2 turned = fs + twist * Cross(normal, fs);
    const Double2 turned_sq = Dot(turned, turned);
    const Mask2 rotate = c.rotate_shear & (turned_sq > 0.0);
    // A discarded lane's quotient may be 0/0: it is never selected.
    const Double2 scale = Sqrt(Dot(shear_force, shear_force) / turned_sq);
    fs = Select(rotate, scale * turned, fs);
  }
  fs = fs + (c.ks * dt) * vt;

  // Steps 3-5: Coulomb limit. A sliding lane has |Fs|² > limit² ≥ 0, so its |Fs| > 0 and the
  // quotient is finite; the other lane's quotient is discarded.
  const Double2 limit = c.friction * fn_linear;
  const Double2 fs_sq = Dot(fs, fs);
  const Mask2 sliding = fs_sq > limit * limit;
  const Double2 fs_norm = Sqrt(fs_sq);
  const Double2 scale = sliding ? limit / fs_norm : Broadcast(1.0);
  fs = scale * fs;
  shear_force = fs;

  // Dashpots: c = c_abs, or 2·beta·sqrt(m*·k).
  Double2 cn = c.cn_absolute;
  Double2 cs = c.cs_absolute;
  if (c.uses_effective_mass) {
    const Double2 root_mass = 1.0 / Sqrt(inv_mass_sum);
    cn = cn + c.cn_per_sqrt_mass * root_mass;
    cs = cs + c.cs_per_sqrt_mass * root_mass;
  }
  cs = (sliding & c.shear_dashpot_off_when_sliding) ? Broadcast(0.0) : cs;

  Double2 fn_total = fn_linear - cn * vn;
  fn_total = (c.no_tension & (fn_total < 0.0)) ? Broadcast(0.0) : fn_total;
  const Vec3x2 fs_dashpot = cs * vt;

  if constexpr (kTrackEnergy) {
    const Double2 fn_dashpot = fn_total - fn_linear;
    dissipation->dashpot = (-fn_dashpot * vn + Dot(fs_dashpot, vt)) * dt;
    dissipation->slip = limit * (fs_norm - limit) / c.ks;
    dissipation->sliding = sliding;
  }
  return (-fn_total) * normal + fs + fs_dashpot;
}

}  // namespace interlock
