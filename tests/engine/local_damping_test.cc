// Local non-viscous damping (engine/local_damping.h): F <- F - alpha·|F|·sign(v) per component
// (Cundall 1987), computed without branches; a resting component (v = 0, also -0.0) is not
// damped, and the power returned is alpha·Σ(|F_a|·|v_a| + |M_a|·|w_a|).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/local_damping.h"

namespace interlock {
namespace {

TEST(LocalDamping, TimesSignIsTheMagnitudeTimesMinusOneZeroOrOne) {
  EXPECT_EQ(TimesSign(3.0, 2.5), 3.0);
  EXPECT_EQ(TimesSign(3.0, -1e-300), -3.0);
  EXPECT_EQ(TimesSign(3.0, 0.0), 0.0);
  EXPECT_EQ(TimesSign(3.0, -0.0), 0.0);
  EXPECT_FALSE(std::signbit(TimesSign(3.0, -0.0)));  // +0, as 3·(0 - 0) gives
  EXPECT_EQ(TimesSign(0.0, -4.0), 0.0);
}

TEST(LocalDamping, OpposesTheMotionByAlphaOfTheForce) {
  const double alpha = 0.7;
  // Force along the motion in x (damped down), against it in y (damped up: the damping force
  // still opposes the velocity), and a component at rest in z (untouched).
  const Vec3 v{1.0, -2.0, 0.0}, w{0.0, 3.0, -0.5};
  Vec3 f{10.0, 4.0, -6.0}, tq{1.0, -2.0, 8.0};
  const double power = ApplyLocalDamping(alpha, v, w, f, tq);
  EXPECT_DOUBLE_EQ(f.x, 10.0 - 7.0);
  EXPECT_DOUBLE_EQ(f.y, 4.0 + 0.7 * 4.0);
  EXPECT_DOUBLE_EQ(f.z, -6.0);
  EXPECT_DOUBLE_EQ(tq.x, 1.0);
  EXPECT_DOUBLE_EQ(tq.y, -2.0 - 0.7 * 2.0);
  EXPECT_DOUBLE_EQ(tq.z, 8.0 + 0.7 * 8.0);
  const double expected = alpha * (10.0 * 1.0 + 4.0 * 2.0 + 6.0 * 0.0 +  // forces
                                   1.0 * 0.0 + 2.0 * 3.0 + 8.0 * 0.5);   // moments
  EXPECT_DOUBLE_EQ(power, expected);
}

TEST(LocalDamping, ZeroCoefficientChangesNothing) {
  Vec3 f{1.0, -2.0, 3.0}, tq{-4.0, 5.0, -6.0};
  EXPECT_EQ(ApplyLocalDamping(0.0, {1.0, 1.0, -1.0}, {-1.0, 1.0, 1.0}, f, tq), 0.0);
  EXPECT_EQ(f.x, 1.0);
  EXPECT_EQ(f.y, -2.0);
  EXPECT_EQ(f.z, 3.0);
  EXPECT_EQ(tq.x, -4.0);
  EXPECT_EQ(tq.y, 5.0);
  EXPECT_EQ(tq.z, -6.0);
}

}  // namespace
}  // namespace interlock
