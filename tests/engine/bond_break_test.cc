// The bond stage's division-free break test (engine/parallel_bond.h, BondBreaks) against the
// stresses of Potyondy & Cundall 2004 eqs. 12-13 as BondStresses computes them: the same verdict
// for every state whose stress is not within rounding of its strength, for tension, bending,
// shear and twist, with and without the moment contribution, and never a break for an
// unbreakable bond.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "engine/parallel_bond.h"

namespace interlock {
namespace {

struct BondState {
  double normal_force;
  Vec3 shear_force;
  double twist_moment;
  Vec3 bending_moment;
};

// Verdicts of the two forms; `margin` is how far (relative) the nearer stress is from its
// strength, so that cases decided by rounding alone can be left out.
bool ReferenceBreaks(const BondCoefficients& c, const BondSection& s, const BondState& b,
                     double& margin) {
  double sigma = 0.0, tau = 0.0;
  BondStresses(c, s, b.normal_force, b.shear_force, b.twist_moment, b.bending_moment, sigma, tau);
  margin = std::min(std::abs(sigma - c.tensile_strength) / c.tensile_strength,
                    std::abs(tau - c.shear_strength) / c.shear_strength);
  return sigma > c.tensile_strength || tau > c.shear_strength;
}

bool FastBreaks(const BondCoefficients& c, const BondSection& s, const BondState& b) {
  return BondBreaks(c, s, b.normal_force, SquaredNorm(b.shear_force), b.twist_moment,
                    SquaredNorm(b.bending_moment));
}

TEST(BondBreak, AgreesWithTheStressesOfPotyondyAndCundall) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int breaks = 0, holds = 0;
  for (double beta : {0.0, 0.5, 1.0}) {
    BondCoefficients c;
    c.tensile_strength = 2.0e7;
    c.shear_strength = 3.0e7;
    c.moment_contribution = beta;
    const BondSection s = BondSection::OfRadius(1.0e-3);
    // Force and moment scales at which each term alone reaches its strength.
    const double fn0 = c.tensile_strength * s.area, mb0 = c.tensile_strength * s.inertia / s.radius;
    const double fs0 = c.shear_strength * s.area, mt0 = c.shear_strength * s.polar / s.radius;
    for (int k = 0; k < 20000; ++k) {
      const BondState b{1.5 * fn0 * unit(random),
                        {fs0 * unit(random), fs0 * unit(random), fs0 * unit(random)},
                        1.5 * mt0 * unit(random),
                        {mb0 * unit(random), mb0 * unit(random), mb0 * unit(random)}};
      double margin = 0.0;
      const bool reference = ReferenceBreaks(c, s, b, margin);
      if (margin < 1e-12) continue;
      ASSERT_EQ(FastBreaks(c, s, b), reference)
          << "beta " << beta << ", case " << k << ": Fn " << b.normal_force << ", Mt "
          << b.twist_moment;
      (reference ? breaks : holds)++;
    }
  }
  // The sample spans both verdicts in earnest.
  EXPECT_GT(breaks, 10000);
  EXPECT_GT(holds, 10000);
}

TEST(BondBreak, EachTermAloneBreaksJustAboveItsStrength) {
  BondCoefficients c;
  c.tensile_strength = 2.0e7;
  c.shear_strength = 3.0e7;
  c.moment_contribution = 1.0;
  const BondSection s = BondSection::OfRadius(2.0e-3);
  const double fn0 = c.tensile_strength * s.area, mb0 = c.tensile_strength * s.inertia / s.radius;
  const double fs0 = c.shear_strength * s.area, mt0 = c.shear_strength * s.polar / s.radius;
  for (double f : {0.999, 1.001}) {
    const bool expected = f > 1.0;
    EXPECT_EQ(BondBreaks(c, s, f * fn0, 0.0, 0.0, 0.0), expected) << "tension " << f;
    EXPECT_EQ(BondBreaks(c, s, 0.0, 0.0, 0.0, f * f * mb0 * mb0), expected) << "bending " << f;
    EXPECT_EQ(BondBreaks(c, s, 0.0, f * f * fs0 * fs0, 0.0, 0.0), expected) << "shear " << f;
    EXPECT_EQ(BondBreaks(c, s, 0.0, 0.0, -f * mt0, 0.0), expected) << "twist " << f;
  }
  // Compression alone never breaks a bond; bending on top of it breaks it later.
  EXPECT_FALSE(BondBreaks(c, s, -100.0 * fn0, 0.0, 0.0, 0.0));
  EXPECT_FALSE(BondBreaks(c, s, -fn0, 0.0, 0.0, 1.9 * 1.9 * mb0 * mb0));
  EXPECT_TRUE(BondBreaks(c, s, -fn0, 0.0, 0.0, 2.1 * 2.1 * mb0 * mb0));
}

TEST(BondBreak, AnUnbreakableBondNeverBreaks) {
  BondCoefficients c;
  c.tensile_strength = std::numeric_limits<double>::infinity();  // BondProperties' defaults
  c.shear_strength = std::numeric_limits<double>::infinity();
  const BondSection s = BondSection::OfRadius(1.0e-3);
  EXPECT_FALSE(BondBreaks(c, s, 1e30, 1e60, 1e30, 1e60));
  EXPECT_FALSE(BondBreaks(c, s, -1e30, 0.0, -1e30, 0.0));
}

}  // namespace
}  // namespace interlock
