// The rolling resistance moment of one contact (Itasca PFC 5.0, "Rolling Resistance Linear
// Model", rrlinear; Ai, Chen, Rotter and Ooi 2011, Powder Technology 206, "type A": an
// elastic-plastic spring on the relative rolling, without its optional viscous part).
//
// The relative rotation of the two pieces in the contact plane (their rolling, not their twist
// about the normal) loads a spring of stiffness kr = ratio·ks·R̄²; like the shear spring it is
// incremental, carried into the current contact plane each step, and it slips on a limit,
// |M_r| ≤ μr·R̄·Fn (Fn the linear normal force). R̄ = R1·R2/(R1 + R2), R for a wall contact.
// Spheres then resist rolling as angular grains do, which is why DEM studies of granular
// layers use it when the particles are spheres (Ai et al. 2011, §1; Iwashita and Oda 1998).
//
// Conventions as engine/linear_contact.h: `normal` from piece i towards j;
// `relative_angular_velocity` = w_j - w_i (a wall: -w_i); `moment` is the stored rolling moment
// acting on i (j gets its negative). Returns the moment on i.
#pragma once

#include <cmath>

#include "engine/contact_properties.h"
#include "engine/linear_contact.h"
#include "engine/vec3.h"

namespace interlock {

inline double RollingStiffness(const LinearCoefficients& c, double effective_radius) {
  return c.rolling_stiffness_per_r2 * effective_radius * effective_radius;
}

template <bool kTrackEnergy>
inline Vec3 RollingResistanceMoment(const LinearCoefficients& c, const Vec3& normal,
                                    double normal_force, const Vec3& relative_angular_velocity,
                                    double effective_radius, double dt, Vec3& moment,
                                    ContactDissipation* dissipation) {
  const double kr = RollingStiffness(c, effective_radius);
  // Carry the old moment into the current plane, then add kr·Δθ_b with Δθ_b the rolling part
  // of the relative rotation over the step: the spring drives i to follow j's rolling.
  Vec3 m = moment - Dot(moment, normal) * normal;
  const Vec3 w = relative_angular_velocity;
  const Vec3 rolling = w - Dot(w, normal) * normal;
  m += (kr * dt) * rolling;
  const double limit = c.rolling_friction * effective_radius * std::max(normal_force, 0.0);
  const double m_sq = SquaredNorm(m);
  if (m_sq > limit * limit) {
    const double m_norm = std::sqrt(m_sq);
    if constexpr (kTrackEnergy) {
      // Rolling slip (|M trial| - limit)/kr against the limiting moment, booked with friction.
      dissipation->slip += limit * (m_norm - limit) / kr;
    }
    m *= m_norm > 0.0 ? limit / m_norm : 0.0;
  }
  moment = m;
  return m;
}

}  // namespace interlock
