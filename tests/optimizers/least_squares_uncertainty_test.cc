#include "optimizers/least_squares_uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>

namespace interlock::optimizers {
namespace {

// J = [[1, 1], [1, -1]], sigma = (0.1, 0.2): J^T W J = [[125, 75], [75, 125]], whose inverse is
// [[125, -75], [-75, 125]] / 10000 (by hand), correlation -75/125 = -0.6.
TEST(LeastSquaresUncertainty, KnownJacobianGivesTheHandComputedCovariance) {
  const LeastSquaresUncertainty u =
      AnalyzeLeastSquares({{1, 1}, {1, -1}}, {100, 25}, {2.0, 1.0});
  ASSERT_TRUE(u.determined[0] && u.determined[1]);
  EXPECT_EQ(u.rank, 2);
  EXPECT_NEAR(u.covariance[0][0], 0.0125, 1e-15);
  EXPECT_NEAR(u.covariance[1][1], 0.0125, 1e-15);
  EXPECT_NEAR(u.covariance[0][1], -0.0075, 1e-15);
  EXPECT_NEAR(u.correlation[0][1], -0.6, 1e-12);
  EXPECT_NEAR(u.correlation[1][1], 1.0, 1e-12);
  EXPECT_NEAR(u.half_width[0], 1.959963984540054 * std::sqrt(0.0125), 1e-12);
}

// The scales only make the eigenvalue test unit-free: the covariance is in the parameters' own
// units whatever they are.
TEST(LeastSquaresUncertainty, ScalingMakesTheSingularityTestUnitFree) {
  const LeastSquaresUncertainty a = AnalyzeLeastSquares({{1e-11, 3}, {2e-11, -1}}, {4, 1}, {1, 1});
  const LeastSquaresUncertainty b =
      AnalyzeLeastSquares({{1e-11, 3}, {2e-11, -1}}, {4, 1}, {1e11, 0.5});
  EXPECT_EQ(a.rank, 1);  // unscaled, the 1e-11 column looks like nothing
  EXPECT_FALSE(a.determined[0]);
  ASSERT_EQ(b.rank, 2);
  for (int j = 0; j < 2; ++j) {
    for (int k = 0; k < 2; ++k) {
      EXPECT_TRUE(std::isfinite(b.covariance[j][k]));
    }
  }
  // J^T W J · Cov = I, with J^T W J by hand.
  const double h00 = 4 * 1e-22 + 1 * 4e-22, h01 = 4 * 3e-11 - 2e-11, h11 = 4 * 9 + 1;
  EXPECT_NEAR(h00 * b.covariance[0][0] + h01 * b.covariance[1][0], 1.0, 1e-9);
  EXPECT_NEAR(h01 * b.covariance[0][1] + h11 * b.covariance[1][1], 1.0, 1e-9);
}

// Two targets that see only x0 + x1: the difference is a null direction, and both parameters
// are named undetermined rather than given an interval.
TEST(LeastSquaresUncertainty, TargetsOfTheSumOnlyLeaveBothUndetermined) {
  const LeastSquaresUncertainty u = AnalyzeLeastSquares({{1, 1}, {2, 2}}, {1, 1}, {1, 1});
  EXPECT_EQ(u.rank, 1);
  EXPECT_FALSE(u.determined[0]);
  EXPECT_FALSE(u.determined[1]);
  EXPECT_TRUE(std::isnan(u.half_width[0]));
  EXPECT_TRUE(std::isnan(u.correlation[0][1]));
}

// A third parameter no target depends on is undetermined; the other two keep their intervals.
TEST(LeastSquaresUncertainty, AnUnseenParameterIsNamedAndTheOthersKeepTheirIntervals) {
  const LeastSquaresUncertainty u =
      AnalyzeLeastSquares({{1, 1, 0}, {1, -1, 0}}, {100, 25}, {1, 1, 1});
  EXPECT_TRUE(u.determined[0]);
  EXPECT_TRUE(u.determined[1]);
  EXPECT_FALSE(u.determined[2]);
  EXPECT_NEAR(u.covariance[0][1], -0.0075, 1e-15);
}

}  // namespace
}  // namespace interlock::optimizers
