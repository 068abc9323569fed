// The Giroud & Han (2004) design method (study/lab/design_methods/giroud_han.h): the inverted rut
// against the thickness equation it comes from, and the equation's structure where it gives
// exact ratios.
#include "study/lab/design_methods/giroud_han.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace interlock::design_methods {
namespace {

// Han's worked case in the method's summary: P = 40 kN on r = 0.15 m (566 kPa), CBR_bc 20.
GiroudHanInput Case(double passes, double subgrade_cbr = 1.7) {
  GiroudHanInput in;
  in.load = 40e3;
  in.contact_radius = 0.15;
  in.subgrade_cbr = subgrade_cbr;
  in.base_cbr = 20.0;
  in.passes = passes;
  return in;
}

TEST(GiroudHan, RutAndThicknessAreInverses) {
  for (double passes : {1.0, 10.0, 500.0, 1e4}) {
    for (const GiroudHanInput& in : {Unreinforced(Case(passes)), WithGeogrid(Case(passes), 0.32),
                                     WithGeogrid(Case(passes), 0.65)}) {
      for (double rut : {0.025, 0.075}) {
        const double h = RequiredThickness(in, rut);
        EXPECT_NEAR(PredictedRut(in, h), rut, 1e-9 * rut) << "N = " << passes << ", J = "
                                                         << in.aperture_stability_modulus;
      }
    }
  }
}

TEST(GiroudHan, ThicknessEquationHoldsAtTheSolution) {
  // The thickness equation written out independently at the solved h (G&H 2004 II, Eq. 6).
  const GiroudHanInput in = WithGeogrid(Case(1000.0), 0.32);
  const double s = 0.05;
  const double h = RequiredThickness(in, s);
  const double r = in.contact_radius, J = 0.32;
  const double re = std::min(3.48 * std::pow(20.0, 0.3) / 1.7, 5.0);
  const double m = s / 0.075 * (1.0 - 0.9 * std::exp(-(r / h) * (r / h)));
  const double p = 40e3 / (std::numbers::pi * r * r);
  const double rhs = (0.868 + (0.661 - 1.006 * J * J) * std::pow(r / h, 1.5) * 3.0) /
                     (1.0 + 0.204 * (re - 1.0)) *
                     (std::sqrt(p / (m * 5.71 * 30e3 * 1.7)) - 1.0) * r;
  EXPECT_NEAR(h, rhs, 1e-9);
  EXPECT_GT(h, 0.1);
  EXPECT_LT(h, 1.0);
}

TEST(GiroudHan, GeogridAndStifferGridReduceTheRut) {
  const double h = 0.25;
  const double bare = PredictedRut(Unreinforced(Case(500.0)), h);
  const double bx1100 = PredictedRut(WithGeogrid(Case(500.0), 0.32), h);
  const double bx1200 = PredictedRut(WithGeogrid(Case(500.0), 0.65), h);
  EXPECT_LT(bx1100, bare);
  EXPECT_LT(bx1200, bx1100);
  // More passes, more rut; a thicker base, less.
  EXPECT_GT(PredictedRut(Unreinforced(Case(5000.0)), h), bare);
  EXPECT_LT(PredictedRut(Unreinforced(Case(500.0)), 0.35), bare);
}

TEST(GiroudHan, RutScalesInverselyWithSubgradeCbrWhenTheModulusRatioIsCapped) {
  // With R_E capped at 5 (3.48·20^0.3 / CBR_sg > 5 for CBR_sg < 1.7), the only other place
  // CBR_sg enters is c_u = 30 kPa × CBR_sg, and s ∝ m ∝ 1/c_u: exactly inverse.
  const double a = PredictedRut(Unreinforced(Case(100.0, 0.5)), 0.3);
  const double b = PredictedRut(Unreinforced(Case(100.0, 1.0)), 0.3);
  EXPECT_NEAR(a / b, 2.0, 1e-12);
}

TEST(GiroudHan, RefusesInputsOutsideItsDomain) {
  EXPECT_THROW(PredictedRut(Case(0.5), 0.25), std::invalid_argument);
  EXPECT_THROW(PredictedRut(Case(10.0), 0.0), std::invalid_argument);
  GiroudHanInput no_load = Case(10.0);
  no_load.load = 0.0;
  EXPECT_THROW(PredictedRut(no_load, 0.25), std::invalid_argument);
  EXPECT_THROW(RequiredThickness(Case(10.0), -0.01), std::invalid_argument);
  EXPECT_FALSE(Validity(Case(10.0, 8.0), 0.25).empty());
  EXPECT_TRUE(Validity(Case(10.0), 0.25).empty());
}

}  // namespace
}  // namespace interlock::design_methods
