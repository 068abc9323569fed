// Rut-curve fits: exact recovery of model curves, fit quality, and refusal of unusable data.
#include "study/lab/metrics/rut_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace interlock::cyclic {
namespace {

TEST(RutFit, PowerLawRecoversAnExactCurve) {
  std::vector<double> n, rut;
  for (int k = 1; k <= 50; ++k) {
    n.push_back(k);
    rut.push_back(2.0e-3 * std::pow(k, 0.3));
  }
  const RutFit fit = FitPowerLaw(n, rut);
  ASSERT_TRUE(fit.ok) << fit.message;
  EXPECT_NEAR(fit.a, 2.0e-3, 1e-12);
  EXPECT_NEAR(fit.b, 0.3, 1e-12);
  EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
  EXPECT_NEAR(fit.Predict(500.0), 2.0e-3 * std::pow(500.0, 0.3), 1e-12);
  EXPECT_EQ(fit.points, 50);
}

TEST(RutFit, LogarithmicRecoversAnExactCurve) {
  std::vector<double> n, rut;
  for (int k = 1; k <= 40; ++k) {
    n.push_back(k);
    rut.push_back(1.0e-3 + 2.5e-3 * std::log(k));
  }
  const RutFit fit = FitLogarithmic(n, rut);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.a, 1.0e-3, 1e-12);
  EXPECT_NEAR(fit.b, 2.5e-3, 1e-12);
  EXPECT_NEAR(fit.Predict(500.0), 1.0e-3 + 2.5e-3 * std::log(500.0), 1e-12);
}

TEST(RutFit, TheWrongModelFitsWorse) {
  // A logarithmic curve is fitted better by the logarithmic model than by the power law.
  std::vector<double> n, rut;
  for (int k = 1; k <= 100; ++k) {
    n.push_back(k);
    rut.push_back(1.0e-3 + 2.0e-3 * std::log(k));
  }
  const RutFit power = FitPowerLaw(n, rut);
  const RutFit log = FitLogarithmic(n, rut);
  ASSERT_TRUE(power.ok && log.ok);
  EXPECT_GT(log.r_squared, power.r_squared);
  EXPECT_LT(power.r_squared, 0.999);
  EXPECT_GT(power.rms_residual, 1e-6);
}

TEST(RutFit, StartsAtTheFirstCycleAsked) {
  std::vector<double> n, rut;
  for (int k = 1; k <= 30; ++k) {
    n.push_back(k);
    // The first five cycles follow another law (a seating stage); the rest a power law.
    rut.push_back(k <= 5 ? 1e-2 : 3.0e-3 * std::pow(k, 0.25));
  }
  const RutFit fit = FitPowerLaw(n, rut, 6.0);
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.points, 25);
  EXPECT_NEAR(fit.b, 0.25, 1e-12);
}

TEST(RutFit, RefusesTooFewPoints) {
  const std::vector<double> n{1, 2}, rut{1e-3, 2e-3};
  EXPECT_FALSE(FitPowerLaw(n, rut).ok);
  EXPECT_FALSE(FitLogarithmic(n, rut).ok);
  // Non-positive ruts cannot enter the power law's logarithm.
  const std::vector<double> n3{1, 2, 3}, bad{0.0, -1e-3, 2e-3};
  const RutFit fit = FitPowerLaw(n3, bad);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.message.find("rut > 0"), std::string::npos) << fit.message;
  // All points at one cycle: no slope.
  const std::vector<double> same{3, 3, 3}, r3{1e-3, 2e-3, 3e-3};
  EXPECT_FALSE(FitLogarithmic(same, r3).ok);
}

}  // namespace
}  // namespace interlock::cyclic
