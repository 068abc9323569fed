// GaussianProcess: interpolation of noise-free data, the noise estimate, and its refusals.
#include "optimizers/gaussian_process.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace interlock::optimizers {
namespace {

// Standard normal draws from mt19937_64 by Box–Muller: the same on every standard library.
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 rng_;
};

double Smooth2d(const std::vector<double>& x) {
  return std::sin(3.0 * x[0]) + std::cos(2.0 * x[1]) + 0.5 * x[0] * x[1];
}

// A 5 x 5 grid of the unit square.
std::vector<std::vector<double>> Grid2d() {
  std::vector<std::vector<double>> points;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) points.push_back({i / 4.0, j / 4.0});
  }
  return points;
}

TEST(GaussianProcess, InterpolatesNoiseFreeDataAndItsVarianceVanishesThere) {
  const auto points = Grid2d();
  std::vector<double> values;
  for (const auto& p : points) values.push_back(Smooth2d(p));
  GpHyperparameters hp;
  hp.log_length_scales = {std::log(0.5), std::log(0.5)};
  hp.log_signal_variance = 0.0;
  hp.log_noise_variance = std::log(1e-12);
  GaussianProcess gp;
  gp.Condition(points, values, hp);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const GpPrediction p = gp.Predict(points[i]);
    EXPECT_NEAR(p.mean, values[i], 1e-5) << "point " << i;
    EXPECT_LT(p.variance, 1e-8) << "point " << i;
  }
  // Between the grid points the model is uncertain, and close to the function.
  const GpPrediction between = gp.Predict({0.375, 0.625});
  EXPECT_GT(between.variance, 1e-6);
  EXPECT_NEAR(between.mean, Smooth2d({0.375, 0.625}), 0.05);
}

TEST(GaussianProcess, FittedToNoiseFreeDataItInterpolatesWithANegligibleNugget) {
  const auto points = Grid2d();
  std::vector<double> values;
  for (const auto& p : points) values.push_back(Smooth2d(p));
  GaussianProcess gp;
  gp.Fit(points, values);
  // The nugget's lower bound is 1e-6 of the data's variance; the likelihood should choose
  // (nearly) that for data without noise.
  double variance = 0.0;
  double mean = 0.0;
  for (double v : values) mean += v / values.size();
  for (double v : values) variance += (v - mean) * (v - mean) / (values.size() - 1);
  EXPECT_LT(gp.noise_variance(), 1e-4 * variance);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const GpPrediction p = gp.Predict(points[i]);
    EXPECT_NEAR(p.mean, values[i], 1e-2 * std::sqrt(variance)) << "point " << i;
    EXPECT_LT(p.variance, 1e-3 * variance) << "point " << i;
  }
}

TEST(GaussianProcess, FittedNoiseRecoversAKnownNoiseLevel) {
  // 80 points of a smooth 1-d function with noise of standard deviation 0.1 (a fifth of the
  // signal's amplitude). With 80 residuals the estimate's own standard error is ~8 %, so a
  // factor 1.5 either way is a generous but discriminating tolerance: a model that ignored
  // the nugget (1e-6) or blamed all the spread on noise (~0.5) fails it.
  Normal normal(7);
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  const double noise_sd = 0.1;
  for (int i = 0; i < 80; ++i) {
    const double x = (i + 0.5) / 80.0;
    points.push_back({x});
    values.push_back(0.5 * std::sin(2.0 * std::numbers::pi * x) + noise_sd * normal());
  }
  GaussianProcess gp;
  gp.Fit(points, values);
  const double fitted_sd = std::sqrt(gp.noise_variance());
  EXPECT_GT(fitted_sd, noise_sd / 1.5);
  EXPECT_LT(fitted_sd, noise_sd * 1.5);
  // And the mean follows the function, not the noise.
  EXPECT_NEAR(gp.Predict({0.25}).mean, 0.5, 0.1);
  EXPECT_NEAR(gp.Predict({0.75}).mean, -0.5, 0.1);
}

TEST(GaussianProcess, AddObservationKeepsTheHyperparametersAndShrinksTheVariance) {
  const auto points = Grid2d();
  std::vector<double> values;
  for (const auto& p : points) values.push_back(Smooth2d(p));
  GaussianProcess gp;
  gp.Fit(points, values);
  const std::vector<double> x = {0.375, 0.625};
  const GpPrediction before = gp.Predict(x);
  const GpHyperparameters hp = gp.hyperparameters();
  gp.AddObservation(x, before.mean);
  const GpPrediction after = gp.Predict(x);
  EXPECT_EQ(gp.hyperparameters().log_length_scales, hp.log_length_scales);
  EXPECT_NEAR(after.mean, before.mean, 1e-6);
  EXPECT_LT(after.variance, 0.1 * before.variance);
}

TEST(GaussianProcess, ARepeatedPointWithoutNoiseIsFactoredWithJitter) {
  // Two identical points and a nugget of 1e-300: K_y is singular to rounding, so the plain
  // Cholesky fails and only the jitter fallback lets the model condition.
  GpHyperparameters hp;
  hp.log_length_scales = {std::log(0.3)};
  hp.log_signal_variance = 0.0;
  hp.log_noise_variance = std::log(1e-300);
  GaussianProcess gp;
  gp.Condition({{0.5}, {0.5}, {0.2}}, {1.0, 1.0, 0.0}, hp);
  const GpPrediction p = gp.Predict({0.5});
  EXPECT_NEAR(p.mean, 1.0, 1e-3);
  EXPECT_TRUE(std::isfinite(p.variance));
  EXPECT_LT(p.variance, 1e-3);
}

TEST(GaussianProcess, RefusesBadData) {
  GaussianProcess gp;
  EXPECT_THROW(gp.Fit({}, {}), std::invalid_argument);
  EXPECT_THROW(gp.Fit({{0.5}}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(gp.Fit({{1.5}}, {1.0}), std::invalid_argument);
  EXPECT_THROW(gp.Fit({{0.5}}, {std::nan("")}), std::invalid_argument);
  EXPECT_THROW(gp.Predict({0.5}), std::logic_error);
}

}  // namespace
}  // namespace interlock::optimizers
