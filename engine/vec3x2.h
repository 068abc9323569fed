// Vec3x2: two Vec3 side by side, one per lane of a two-double SIMD register (SSE2 on x86-64,
// NEON on AArch64, plain code elsewhere), so that the contact stage can run the linear law on
// two contacts with one instruction stream.
//
// Why: on the dense bed the contact law is bound by its dependency chain (square root, division,
// projection, Coulomb test: about 110 cycles from a contact's geometry to its force), not by the
// arithmetic units, and the out-of-order window holds about one contact's chain at a time. Two
// contacts per instruction put two chains in the window for the same instruction count.
//
// Every operation is the lane-wise IEEE operation of its Vec3 counterpart in vec3.h, evaluated
// in the same order (Dot is (x·x' + y·y') + z·z', Cross as written there), so a contact computed
// in a lane gives the same bits as the scalar code. The engine builds with -ffp-contract=off, so
// no multiply-add is fused in either.
#pragma once

#include <cmath>

#include "engine/vec3.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace interlock {

// GCC/Clang vector extension: arithmetic and comparisons act lane by lane; a comparison gives
// a Mask2 lane of all ones (true) or zero (false), and `mask ? a : b` selects lane by lane.
using Double2 = double __attribute__((vector_size(16)));
using Mask2 = long long __attribute__((vector_size(16)));

inline Double2 Broadcast(double s) { return Double2{s, s}; }

inline Double2 Sqrt(Double2 a) {
#if defined(__SSE2__)
  return reinterpret_cast<Double2>(_mm_sqrt_pd(reinterpret_cast<__m128d>(a)));
#else
  return Double2{std::sqrt(a[0]), std::sqrt(a[1])};
#endif
}

inline bool AnyLane(Mask2 m) { return (m[0] | m[1]) != 0; }

struct Vec3x2 {
  Double2 x, y, z;

  // Lane 0 from a, lane 1 from b.
  static Vec3x2 Pack(const Vec3& a, const Vec3& b) {
    return {Double2{a.x, b.x}, Double2{a.y, b.y}, Double2{a.z, b.z}};
  }
  static Vec3x2 Broadcast(const Vec3& a) {
    return {interlock::Broadcast(a.x), interlock::Broadcast(a.y), interlock::Broadcast(a.z)};
  }
  Vec3 Lane(int lane) const { return {x[lane], y[lane], z[lane]}; }
  void SetLane(int lane, const Vec3& a) {
    x[lane] = a.x;
    y[lane] = a.y;
    z[lane] = a.z;
  }
};

inline Vec3x2 operator+(const Vec3x2& a, const Vec3x2& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3x2 operator-(const Vec3x2& a, const Vec3x2& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3x2 operator*(Double2 s, const Vec3x2& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Double2 Dot(const Vec3x2& a, const Vec3x2& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3x2 Cross(const Vec3x2& a, const Vec3x2& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3x2 Select(Mask2 m, const Vec3x2& a, const Vec3x2& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

}  // namespace interlock
