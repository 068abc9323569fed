// Expected improvement: its closed form, and that it vanishes at a known minimum.
#include "optimizers/expected_improvement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "optimizers/gaussian_process.h"

namespace interlock::optimizers {
namespace {

TEST(ExpectedImprovement, ClosedFormLimits) {
  // No uncertainty: the plain improvement.
  EXPECT_DOUBLE_EQ(ExpectedImprovement(1.0, 0.0, 3.0), 2.0);
  EXPECT_DOUBLE_EQ(ExpectedImprovement(3.0, 0.0, 1.0), 0.0);
  // At the incumbent: sd * phi(0).
  EXPECT_NEAR(ExpectedImprovement(1.0, 2.0, 1.0), 2.0 * 0.3989422804014327, 1e-12);
  // Far above the incumbent it is tiny but not negative.
  EXPECT_GE(ExpectedImprovement(100.0, 1.0, 0.0), 0.0);
  EXPECT_LT(ExpectedImprovement(100.0, 1.0, 0.0), 1e-100);
  // Augmented: the noise factor, 1 - 1/sqrt(2) at sd == noise_sd, and 0 at sd == 0.
  EXPECT_NEAR(AugmentedExpectedImprovement(1.0, 2.0, 1.0, 2.0),
              2.0 * 0.3989422804014327 * (1.0 - 1.0 / std::sqrt(2.0)), 1e-12);
  EXPECT_DOUBLE_EQ(AugmentedExpectedImprovement(0.0, 0.0, 1.0, 0.5), 0.0);
}

TEST(ExpectedImprovement, ZeroAtAKnownMinimumAndPositiveElsewhere) {
  // (x - 0.4)^2 on 9 points including its minimum 0.4, noise-free.
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  for (int i = 0; i <= 10; i += 1) {
    if (i == 3 || i == 5) continue;
    const double x = i / 10.0;
    points.push_back({x});
    values.push_back((x - 0.4) * (x - 0.4));
  }
  GpHyperparameters hp;
  hp.log_length_scales = {std::log(0.3)};
  hp.log_signal_variance = 0.0;
  hp.log_noise_variance = std::log(1e-10);
  GaussianProcess gp;
  gp.Condition(points, values, hp);
  for (Acquisition acquisition :
       {Acquisition::kExpectedImprovement, Acquisition::kAugmentedExpectedImprovement}) {
    const ExpectedImprovementCriterion ei(gp, acquisition);
    EXPECT_NEAR(ei.incumbent_point()[0], 0.4, 1e-12) << AcquisitionName(acquisition);
    EXPECT_LT(ei({0.4}), 1e-6) << AcquisitionName(acquisition);
    // Where points are missing (0.3, 0.5), next to the minimum, there is something to gain.
    EXPECT_GT(ei({0.3}), 1e-4) << AcquisitionName(acquisition);
    EXPECT_GT(ei({0.5}), 1e-4) << AcquisitionName(acquisition);
    EXPECT_GT(ei({0.3}), 100.0 * ei({0.4})) << AcquisitionName(acquisition);
  }
}

TEST(ExpectedImprovement, NamesRoundTrip) {
  EXPECT_EQ(AcquisitionFromName("augmented_ei"), Acquisition::kAugmentedExpectedImprovement);
  EXPECT_EQ(AcquisitionFromName(AcquisitionName(Acquisition::kExpectedImprovement)),
            Acquisition::kExpectedImprovement);
  EXPECT_THROW(AcquisitionFromName("ucb"), std::invalid_argument);
}

}  // namespace
}  // namespace interlock::optimizers
