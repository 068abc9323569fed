// The free rotation of a rigid body over one step, written once for one body (double, Vec3,
// Quat) and for two bodies in the two lanes of a SIMD register (Double2, Vec3x2, Quat2), so
// that the clump pass can turn two clumps with one instruction stream and the same bits.
//
// The scheme: the symplectic splitting of Dullweber, Leimkuhler & McLachlan (1997, "NO_SQUISH"
// with Miller et al. 2002), sub-flows x(h/2) y(h/2) z(h) y(h/2) x(h/2), each a rotation about
// one principal axis whose angle comes through the Cayley map (clumps.h, RotateFree).
//
// Why two lanes: each sub-flow needs two divisions that depend on the one before, so one clump's
// five sub-flows are a chain of ten divisions (about 140 cycles) that the out-of-order window
// cannot overlap with the next clump's. Two clumps per instruction put two chains in flight.
//
// Why the axis is a template argument: the sub-flow's quaternion is (1, tan(θ/2)·e_a), two of
// whose components are zero. The general product (quaternion.h) multiplies by those zeros and
// adds the ±0 results; the product written for the axis leaves them out. For finite operands
// adding ±0 changes nothing but, where a sum is exactly zero, the sign of that zero, so the
// orientation keeps its bits (the engine builds with -ffp-contract=off: nothing is fused).
#pragma once

#include <cmath>

#include "engine/quaternion.h"
#include "engine/vec3.h"
#include "engine/vec3x2.h"

namespace interlock {

// Two quaternions, one per lane.
struct Quat2 {
  Double2 w, x, y, z;

  static Quat2 Pack(const Quat& a, const Quat& b) {
    return {Double2{a.w, b.w}, Double2{a.x, b.x}, Double2{a.y, b.y}, Double2{a.z, b.z}};
  }
  Quat Lane(int lane) const { return {w[lane], x[lane], y[lane], z[lane]}; }
};

namespace free_rotation_detail {

inline double SquareRoot(double a) { return std::sqrt(a); }
inline Double2 SquareRoot(Double2 a) { return Sqrt(a); }

template <int kAxis, typename V>
auto& Component(V& v) {
  if constexpr (kAxis == 0) return v.x;
  else if constexpr (kAxis == 1) return v.y;
  else return v.z;
}

// q ← q ⊗ (1, t·e_a): the general product of quaternion.h with the zero terms left out.
template <int kAxis, typename Q, typename R>
void TimesAxisQuaternion(Q& q, R t) {
  const R w = q.w, x = q.x, y = q.y, z = q.z;
  if constexpr (kAxis == 0) {
    q = {w - x * t, w * t + x, y + z * t, z - y * t};
  } else if constexpr (kAxis == 1) {
    q = {w - y * t, x - z * t, w * t + y, x * t + z};
  } else {
    q = {w - z * t, x + y * t, y - x * t, w * t + z};
  }
}

// One sub-flow: free rotation about principal axis a for time t. The body turns about its own
// axis a (q ← q ⊗ rot(e_a, θ)); the body-frame momentum, fixed in the world, turns by −θ
// (π ← rot(e_a, −θ)·π). The angle is taken through the Cayley map, tan(θ/2) = t·π_a/(2·I_a),
// so that both rotations are exactly orthogonal and exactly the same without any sine or
// cosine; θ differs from t·π_a/I_a by O(θ³), within the second-order error of the scheme (the
// splitting stays symmetric, hence time-reversible).
template <int kAxis, typename R, typename V, typename Q>
void SubFlow(Q& q, V& pi, const V& inertia, R t) {
  constexpr int kB = (kAxis + 1) % 3, kD = (kAxis + 2) % 3;
  const R half_tan = 0.5 * t * Component<kAxis>(pi) / Component<kAxis>(inertia);  // tan(θ/2)
  const R inv = 1.0 / (1.0 + half_tan * half_tan);
  const R c = (1.0 - half_tan * half_tan) * inv, s = 2.0 * half_tan * inv;  // cos θ, sin θ
  const R pb = Component<kB>(pi), pd = Component<kD>(pi);
  Component<kB>(pi) = c * pb + s * pd;
  Component<kD>(pi) = -s * pb + c * pd;
  // rot(e_a, θ) = (cos θ/2, sin θ/2·e_a) ∝ (1, tan(θ/2)·e_a): composed unnormalized, the
  // product is normalized once at the end.
  TimesAxisQuaternion<kAxis>(q, half_tan);
}

template <typename R, typename V, typename Q>
void RotateFreeAny(Q& q, V& pi, const V& inertia, R h) {
  const R half_h = 0.5 * h;
  SubFlow<0>(q, pi, inertia, half_h);
  SubFlow<1>(q, pi, inertia, half_h);
  SubFlow<2>(q, pi, inertia, h);
  SubFlow<1>(q, pi, inertia, half_h);
  SubFlow<0>(q, pi, inertia, half_h);
  // Normalized() of quaternion.h.
  const R scale = 1.0 / SquareRoot(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  q = {scale * q.w, scale * q.x, scale * q.y, scale * q.z};
}

}  // namespace free_rotation_detail

// Two bodies' RotateFree (clumps.h) at once, lane by lane, with the same bits as one at a time.
// Both must be turning (a non-zero body-frame momentum): the clump pass skips the rotation of a
// clump at rest, whose orientation normalized again would change its last bits.
inline void RotateFreeX2(Quat2& orientation, Vec3x2& pi, const Vec3x2& inertia, double h) {
  free_rotation_detail::RotateFreeAny(orientation, pi, inertia, Broadcast(h));
}

}  // namespace interlock
