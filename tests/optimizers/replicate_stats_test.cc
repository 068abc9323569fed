// Replicate statistics against hand-computed values, and the cases where they are undefined.
#include "optimizers/replicate_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/optimizers/test_support.h"

namespace interlock::optimizers {
namespace {

TEST(ReplicateStats, KnownValues) {
  // Sum of squared deviations from the mean 5 is 32.
  const std::vector<double> values{2, 4, 4, 4, 5, 5, 7, 9};
  EXPECT_DOUBLE_EQ(Mean(values), 5.0);
  EXPECT_DOUBLE_EQ(SampleStandardDeviation(values), std::sqrt(32.0 / 7.0));
  EXPECT_DOUBLE_EQ(StandardError(values), std::sqrt(32.0 / 7.0) / std::sqrt(8.0));
  const ReplicateStats stats = SummarizeReplicates(values);
  EXPECT_EQ(stats.count, 8u);
  EXPECT_DOUBLE_EQ(stats.mean, 5.0);
  EXPECT_DOUBLE_EQ(stats.standard_deviation, std::sqrt(32.0 / 7.0));
  EXPECT_DOUBLE_EQ(stats.standard_error, std::sqrt(32.0 / 7.0) / std::sqrt(8.0));
}

TEST(ReplicateStats, SmallSpreadBesideLargeMeanKeepsItsDigits) {
  // A one-pass sum of squares would lose the unit spread entirely beside 1e9.
  const std::vector<double> values{1e9 + 1, 1e9 + 2, 1e9 + 3};
  EXPECT_DOUBLE_EQ(SampleStandardDeviation(values), 1.0);
}

TEST(ReplicateStats, UndefinedCases) {
  const std::vector<double> none;
  const std::vector<double> one{3.5};
  test::ExpectInvalid([&] { Mean(none); }, {"Mean", "no values"});
  test::ExpectInvalid([&] { SampleStandardDeviation(one); }, {"at least 2", "got 1"});
  test::ExpectInvalid([&] { StandardError(one); }, {"at least 2"});
  test::ExpectInvalid([&] { SummarizeReplicates(none); }, {"no values"});
  const ReplicateStats stats = SummarizeReplicates(one);
  EXPECT_EQ(stats.count, 1u);
  EXPECT_EQ(stats.mean, 3.5);
  EXPECT_TRUE(std::isnan(stats.standard_deviation));
  EXPECT_TRUE(std::isnan(stats.standard_error));
}

}  // namespace
}  // namespace interlock::optimizers
