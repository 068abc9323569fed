// The shakedown range of a rut curve (Werkmeister et al. 2001, adapted to a few hundred cycles:
// shakedown.h) and the late slope of the curve, on synthetic curves.
#include "study/lab/metrics/shakedown.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace interlock::cyclic {
namespace {

constexpr double kThickness = 0.15;  // [m]

std::vector<double> Curve(int cycles, const std::function<double(double)>& rut_of_cycle) {
  std::vector<double> rut;
  for (int c = 1; c <= cycles; ++c) rut.push_back(rut_of_cycle(c));
  return rut;
}

std::vector<double> Scaled(std::vector<double> rut, double factor) {
  for (double& r : rut) r *= factor;
  return rut;
}

// A small log-like curve, b·ln(1 + N): its rate b/N decays, and over the last 40 % of 300
// cycles it accumulates about 2.8e-5 strain per 2000 cycles in a 150 mm layer.
std::vector<double> LogCurve(double b = 5e-7) {
  return Curve(300, [b](double c) { return b * std::log1p(c); });
}

TEST(Shakedown, ASmallDecayingLogCurveIsRangeA) {
  const ShakedownClassification s = ClassifyShakedown(LogCurve(), kThickness);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_EQ(s.range, 1);
  EXPECT_TRUE(s.decaying);
  // Rate over cycles 180..300 (the last 40 %) × 2000 / thickness.
  const double rate = 5e-7 * (std::log1p(300.0) - std::log1p(180.0)) / 120.0;
  EXPECT_NEAR(s.window_strain, rate * 2000.0 / kThickness, 1e-15);
  EXPECT_LT(s.window_strain, 4.5e-5);
  EXPECT_LT(s.rate_last_fifth, 0.5 * s.rate_second_fifth);
  EXPECT_STREQ(ShakedownRangeLetter(s.range), "A");
}

TEST(Shakedown, ALinearCreepIsRangeB) {
  // 1 mm at the first cycle, then 1.5e-8 m per cycle: 2e-4 strain per 2000 cycles.
  const auto rut = Curve(300, [](double c) { return 1e-3 + 1.5e-8 * (c - 1.0); });
  const ShakedownClassification s = ClassifyShakedown(rut, kThickness);
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.range, 2);
  EXPECT_NEAR(s.window_strain, 2e-4, 1e-12);
  EXPECT_FALSE(s.decaying);
}

TEST(Shakedown, ASlowButSteadyCreepIsRangeBNotA) {
  // Below Werkmeister's A limit, but not decaying: plastic creep, not shakedown.
  const auto rut = Curve(300, [](double c) { return 1e-3 + 1.5e-9 * (c - 1.0); });
  const ShakedownClassification s = ClassifyShakedown(rut, kThickness);
  ASSERT_TRUE(s.ok);
  EXPECT_LT(s.window_strain, 4.5e-5);
  EXPECT_FALSE(s.decaying);
  EXPECT_EQ(s.range, 2);
}

TEST(Shakedown, AnAcceleratingCurveIsRangeC) {
  const auto rut = Curve(300, [](double c) { return 1e-5 * c + 1e-7 * c * c; });
  const ShakedownClassification s = ClassifyShakedown(rut, kThickness);
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.range, 3);
  EXPECT_GT(s.window_strain, 4e-4);
  EXPECT_GT(s.rate_last_fifth, s.rate_second_fifth);
  EXPECT_STREQ(ShakedownRangeLetter(s.range), "C");
}

TEST(Shakedown, ALargeDecayingCurveIsStillRangeCByItsRate) {
  // Werkmeister's limits are on the strain accumulated, not the curve's shape: a thesis-sized
  // log curve (about 14 mm at 500 cycles) decays, but fast enough only for C.
  const ShakedownClassification s = ClassifyShakedown(LogCurve(2.3e-3), kThickness);
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.decaying);
  EXPECT_EQ(s.range, 3);
}

TEST(Shakedown, TheLimitsAreWerkmeisters) {
  // The log curve scaled to just below and just above 4.5e-5 (A | B) ...
  const double unit = ClassifyShakedown(LogCurve(1.0), kThickness).window_strain;
  EXPECT_EQ(ClassifyShakedown(Scaled(LogCurve(1.0), 0.99 * 4.5e-5 / unit), kThickness).range, 1);
  EXPECT_EQ(ClassifyShakedown(Scaled(LogCurve(1.0), 1.01 * 4.5e-5 / unit), kThickness).range, 2);
  // ... and 4e-4 (B | C).
  EXPECT_EQ(ClassifyShakedown(Scaled(LogCurve(1.0), 0.99 * 4e-4 / unit), kThickness).range, 2);
  EXPECT_EQ(ClassifyShakedown(Scaled(LogCurve(1.0), 1.01 * 4e-4 / unit), kThickness).range, 3);
  // The limits are options.
  ShakedownOptions strict;
  strict.limit_a = 1e-6;
  EXPECT_EQ(ClassifyShakedown(LogCurve(), kThickness, strict).range, 2);
}

TEST(Shakedown, RangeANeedsTheRateToHaveHalved) {
  // 100 cycles, tiny rates: rate r over the first 80 cycles, then f·r over the last fifth.
  auto two_rates = [](double f) {
    return Curve(100, [f](double c) {
      const double r = 1e-10;
      return c <= 80 ? r * c : r * 80 + f * r * (c - 80);
    });
  };
  const ShakedownClassification halved = ClassifyShakedown(two_rates(0.49), kThickness);
  EXPECT_TRUE(halved.decaying);
  EXPECT_EQ(halved.range, 1);
  const ShakedownClassification not_halved = ClassifyShakedown(two_rates(0.51), kThickness);
  EXPECT_FALSE(not_halved.decaying);
  EXPECT_EQ(not_halved.range, 2);
}

TEST(Shakedown, ACurveThatHasStoppedIsRangeA) {
  // Flat after the first cycle (both rates 0): shakedown, even though 0 is not below half of 0.
  const ShakedownClassification flat = ClassifyShakedown(Curve(50, [](double) { return 2e-3; }),
                                                         kThickness);
  EXPECT_TRUE(flat.decaying);
  EXPECT_EQ(flat.range, 1);
  // Five cycles are enough: the fifths are single cycles.
  const ShakedownClassification five = ClassifyShakedown(std::vector<double>{1e-3, 1e-3, 1e-3,
                                                                             1e-3, 1e-3},
                                                         kThickness);
  ASSERT_TRUE(five.ok);
  EXPECT_EQ(five.range, 1);
}

TEST(Shakedown, FewerThanFiveCyclesHaveNoRange) {
  const ShakedownClassification s = ClassifyShakedown(std::vector<double>{1e-3, 2e-3, 3e-3, 4e-3},
                                                      kThickness);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("5 cycles"), std::string::npos);
  EXPECT_FALSE(ClassifyShakedown(LogCurve(), 0.0).ok);
  EXPECT_STREQ(ShakedownRangeLetter(0), "-");
}

TEST(LateRutSlope, FromCycle100WhenAtLeast200Ran) {
  // Steep before cycle 100, 2e-6 m/cycle from it on: the fit sees only the second line.
  const auto rut = Curve(300, [](double c) { return c < 100 ? 1e-4 * c : 1e-2 + 2e-6 * c; });
  EXPECT_NEAR(LateRutSlope(rut), 2e-6, 1e-15);
  // The same curve cut at 199 cycles is fitted over cycles 100..199 (the last half, ⌈199/2⌉).
  EXPECT_NEAR(LateRutSlope(std::span(rut).first(199)), 2e-6, 1e-15);
}

TEST(LateRutSlope, OverTheLastHalfWithFewerThan200) {
  // Kink at cycle 75 of 150: the last half (cycles 75..150) is one line.
  const auto rut = Curve(150, [](double c) { return c < 75 ? 1e-4 * c : 1e-2 + 3e-6 * c; });
  EXPECT_NEAR(LateRutSlope(rut), 3e-6, 1e-15);
  // With the kink inside the last half the slope is steeper than the late line's.
  const auto kinked = Curve(150, [](double c) { return c < 80 ? 1e-4 * c : 1e-2 + 3e-6 * c; });
  EXPECT_GT(LateRutSlope(kinked), LateRutSlope(rut));
  // Five cycles: cycles 3..5.
  EXPECT_NEAR(LateRutSlope(std::vector<double>{9.0, 9.0, 1.0, 2.0, 3.0}), 1.0, 1e-15);
  EXPECT_NEAR(LateRutSlope(std::vector<double>{1.0, 3.0}), 2.0, 1e-15);
  EXPECT_TRUE(std::isnan(LateRutSlope(std::vector<double>{1.0})));
}

}  // namespace
}  // namespace interlock::cyclic
