// The linear contact model's force-displacement law for one contact (Itasca PFC 5.0, Linear
// Model; thesis §4.2, pp. 73-78, steps 1-5). Inline, branch-light, no allocation: it is the
// innermost call of the contact stage and of the wall stage.
//
// Conventions: `normal` is the unit vector from body i's centre towards body j (or from the
// sphere towards the wall); `relative_velocity` is the velocity of j's contact point minus i's;
// `shear_force` is the stored shear spring force acting on i, in global axes; `inv_mass_sum`
// is 1/m_i + 1/m_j (1/m* of the pair; 1/m for a wall contact); `spin_i` and `spin_j` are the
// two bodies' angular velocities (a wall's is zero), read only by ShearRotation::kRotate. The
// function returns the total force on i (j receives its negative).
//
// kMayRotateShear: false compiles the law without the kRotate branch (a world whose pair kinds
// all project: the default, at no cost); true reads each contact's c.rotate_shear.
#pragma once

#include <cmath>

#include "engine/contact_properties.h"
#include "engine/vec3.h"

namespace interlock {

// Dissipation increments of one contact in one step (energy ledger, J).
struct ContactDissipation {
  double dashpot = 0.0;
  double slip = 0.0;
};

// ShearRotation::kRotate: the stored shear force `old` (in the previous step's contact plane),
// already stripped of its component along the current normal (`projected`), turned into the
// current plane as a rigid rotation would carry it:
//   1. the rotation of the plane by the change of the normal (PFC 5.0 Linear Model, "shear
//      force update", after Cundall & Strack 1979): to first order in the step this is the
//      projection's direction; LIGGGHTS' tangential_history then rescales the projected force
//      to its old magnitude, which makes the step an exact rotation in magnitude;
//   2. the twist, the rotation of the plane about the normal with the pair's mean spin (PFC:
//      F_s := F_s - (F_s × n)·θ, θ = ½(ω_i + ω_j)·n·dt): a first-order turn by θ,
//        turned = projected + θ·(n × projected),
//   and one rescale for both, to |old|:  F_s = |old| / |turned| · turned.
// The result is a rotation of `old` by the angle atan θ about n, after the plane's turn: |Fs|
// is kept to rounding, whatever the rotation per step, where the projection alone loses
// |Fs|·(1 - cos φ) for a turn φ of the normal. A zero force stays zero.
inline Vec3 ShearIntoNewPlane(const Vec3& old, const Vec3& projected, const Vec3& normal,
                              double twist) {
  const Vec3 turned = projected + twist * Cross(normal, projected);
  const double turned_sq = SquaredNorm(turned);
  if (!(turned_sq > 0.0)) return projected;
  return std::sqrt(SquaredNorm(old) / turned_sq) * turned;
}

template <bool kTrackEnergy, bool kMayRotateShear>
inline Vec3 LinearContactForce(const LinearCoefficients& c, const Vec3& normal, double overlap,
                               const Vec3& relative_velocity, const Vec3& spin_i,
                               const Vec3& spin_j, double inv_mass_sum, double dt,
                               Vec3& shear_force, ContactDissipation* dissipation) {
  const double vn = Dot(relative_velocity, normal);  // < 0 while approaching
  const Vec3 vt = relative_velocity - vn * normal;

  // Step 1: linear normal force from the overlap, no tension (PFC: F_n^l = kn·g_s, g_s < 0).
  const double fn_linear = c.kn * overlap;

  // Step 2: carry the old shear force into the current contact plane by removing its normal
  // component (kProject, the default: the rotation of the contact plane to first order in the
  // step; the magnitude lost is second order in the rotation per step), or by a rotation that
  // keeps its magnitude and follows the pair's spin about the normal (kRotate,
  // ShearIntoNewPlane); then add the shear increment ks·dDelta_s with dDelta_s = v_t·dt.
  Vec3 fs = shear_force - Dot(shear_force, normal) * normal;
  if constexpr (kMayRotateShear) {
    if (c.rotate_shear) {
      const double twist = (0.5 * Dot(spin_i + spin_j, normal)) * dt;
      fs = ShearIntoNewPlane(shear_force, fs, normal, twist);
    }
  }
  fs += (c.ks * dt) * vt;

  // Steps 3-5: Coulomb limit F_s^mu = mu·F_n^l; slip rescales the shear force onto the limit.
  const double limit = c.friction * fn_linear;
  const double fs_sq = SquaredNorm(fs);
  bool sliding = false;
  if (fs_sq > limit * limit) {
    sliding = true;
    const double fs_norm = std::sqrt(fs_sq);
    const double scale = fs_norm > 0.0 ? limit / fs_norm : 0.0;
    if constexpr (kTrackEnergy) {
      // Slip displacement (|Fs_trial| - limit)/ks against the friction force `limit`.
      dissipation->slip += limit * (fs_norm - limit) / c.ks;
    }
    fs *= scale;
  }
  shear_force = fs;

  // Dashpots: c = c_abs, or 2·beta·sqrt(m*·k) (PFC Linear Model, "Dashpot Force Update").
  double cn = c.cn_absolute;
  double cs = c.cs_absolute;
  if (c.cn_per_sqrt_mass != 0.0 || c.cs_per_sqrt_mass != 0.0) {
    const double root_mass = 1.0 / std::sqrt(inv_mass_sum);  // sqrt(m*)
    cn += c.cn_per_sqrt_mass * root_mass;
    cs += c.cs_per_sqrt_mass * root_mass;
  }
  if (sliding && c.shear_dashpot_off_when_sliding) cs = 0.0;

  // Repulsive normal magnitude: spring plus dashpot opposing the approach rate -vn.
  double fn_total = fn_linear - cn * vn;
  if (c.no_tension && fn_total < 0.0) fn_total = 0.0;
  const Vec3 fs_dashpot = cs * vt;

  if constexpr (kTrackEnergy) {
    // Power of the dashpot forces against the relative motion, over one step.
    const double fn_dashpot = fn_total - fn_linear;
    dissipation->dashpot += (-fn_dashpot * vn + Dot(fs_dashpot, vt)) * dt;
  }
  // Force on i: pushed away from j along -normal, dragged along j's tangential motion.
  return (-fn_total) * normal + fs + fs_dashpot;
}

}  // namespace interlock
