// SurrogateSearch: it finds Branin's optimum region on a small noisy budget, it is
// deterministic and resumable by replay, batches are distinct, and it never proposes a point
// the pre-run feasibility test rejects. Correctness only; nothing here is timed.
#include "optimizers/surrogate_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "optimizers/benchmark_functions.h"
#include "tests/optimizers/test_support.h"

namespace interlock::optimizers {
namespace {

// Additive Gaussian noise from mt19937_64 by Box–Muller (the same on every standard library).
class NoisyObjective {
 public:
  NoisyObjective(BenchmarkFunction f, double noise_sd, std::uint64_t seed)
      : f_(std::move(f)), noise_sd_(noise_sd), rng_(seed) {}
  double operator()(const std::vector<double>& x) {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    return f_.value(x) + noise_sd_ * z;
  }

 private:
  BenchmarkFunction f_;
  double noise_sd_;
  std::mt19937_64 rng_;
};

TEST(SurrogateSearch, FindsBraninsOptimumRegionOnASmallNoisyBudget) {
  // 30 evaluations with noise of 1 % of Branin's range (sd 3.1), eight seeds. Regions (a 601^2
  // grid): regret < 0.5 is 1.0 % of the box, regret < 2 is 3.8 %, both made of the three
  // optimal basins. The median recommendation must lie in the first and every one in the
  // second. The same 30 evaluations spent on the initial Latin hypercube alone (initial_points
  // = 30, recommended by the same posterior mean) give a median regret of 1.6 and a worst of
  // 3.3 on these seeds, so this pins the sequential search, not the model alone.
  const BenchmarkFunction branin = Branin();
  std::vector<double> regrets;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    SurrogateSearchOptions options;
    options.budget = 30;
    options.seed = seed;
    SurrogateSearch search(branin.space, options);
    NoisyObjective objective(branin, 0.01 * branin.range, 100 + seed);
    const SurrogateResult result =
        search.Minimize([&objective](const std::vector<double>& x) { return objective(x); });
    EXPECT_EQ(result.values.size(), 30u);
    const double regret = branin.value(result.recommendation.point) - branin.minimum;
    EXPECT_LT(regret, 2.0) << "seed " << seed << ": regret " << regret << " at ("
                           << result.recommendation.point[0] << ", "
                           << result.recommendation.point[1] << ")";
    regrets.push_back(regret);
  }
  std::sort(regrets.begin(), regrets.end());
  EXPECT_LT(0.5 * (regrets[3] + regrets[4]), 0.5) << "median regret over 8 seeds";
}

TEST(SurrogateSearch, RecommendsByPosteriorMeanNotByLowestObservation) {
  // Three replicates at each of two points: the lower single value belongs to the worse point.
  DesignSpace space{{test::Continuous("x", 0, 1)}};
  SurrogateSearchOptions options;
  options.budget = 10;
  SurrogateSearch search(space, options);
  search.Tell({{0.1}, {0.1}, {0.1}, {0.9}, {0.9}, {0.9}}, {1.0, 1.1, 0.9, 1.5, 1.6, 0.5});
  const SurrogateRecommendation best = search.Recommend();
  ASSERT_EQ(best.point.size(), 1u);
  EXPECT_DOUBLE_EQ(best.point[0], 0.1);
  EXPECT_EQ(best.observations, 3);
  EXPECT_NEAR(best.observed_mean, 1.0, 1e-12);
}

std::vector<std::vector<double>> AskedSequence(std::uint64_t seed, int q) {
  const BenchmarkFunction branin = Branin();
  SurrogateSearchOptions options;
  options.budget = 16;
  options.batch_size = q;
  options.seed = seed;
  SurrogateSearch search(branin.space, options);
  NoisyObjective objective(branin, 5.0, 9);
  return search.Minimize([&objective](const std::vector<double>& x) { return objective(x); })
      .points;
}

TEST(SurrogateSearch, SameSeedSameSequenceBitForBit) {
  const auto first = AskedSequence(3, 2);
  const auto second = AskedSequence(3, 2);
  ASSERT_EQ(first.size(), 16u);
  EXPECT_EQ(first, second);  // exact equality of every coordinate
  EXPECT_NE(first, AskedSequence(4, 2));
}

TEST(SurrogateSearch, ResumesByReplayingTheEvaluationsToldSoFar) {
  const BenchmarkFunction branin = Branin();
  SurrogateSearchOptions options;
  options.budget = 14;
  options.seed = 5;
  NoisyObjective objective(branin, 5.0, 11);
  SurrogateSearch original(branin.space, options);
  // Ten evaluations, then the search is "interrupted".
  while (original.evaluations() < 10) {
    const auto batch = original.Ask(1);
    original.Tell(batch, {objective(batch[0])});
  }
  const auto next = original.Ask(3);
  SurrogateSearch resumed(branin.space, options);
  resumed.Tell(original.points(), original.values());
  EXPECT_EQ(resumed.Ask(3), next);
}

TEST(SurrogateSearch, BatchesByKrigingBelieverAreDistinct) {
  const BenchmarkFunction branin = Branin();
  SurrogateSearchOptions options;
  options.budget = 20;
  options.initial_points = 8;
  SurrogateSearch search(branin.space, options);
  NoisyObjective objective(branin, 3.0, 13);
  const auto initial = search.Ask(8);
  ASSERT_EQ(initial.size(), 8u);
  std::vector<double> values;
  for (const auto& x : initial) values.push_back(objective(x));
  search.Tell(initial, values);
  const auto batch = search.Ask(4);
  ASSERT_EQ(batch.size(), 4u);
  for (std::size_t a = 0; a < batch.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      const double d = std::hypot((batch[a][0] - batch[b][0]) / 15.0,
                                  (batch[a][1] - batch[b][1]) / 15.0);
      EXPECT_GT(d, 1e-3) << "points " << a << " and " << b << " of the batch coincide";
    }
  }
  // The budget caps what Ask hands out.
  EXPECT_EQ(search.Ask(50).size(), 12u);
}

TEST(SurrogateSearch, NeverProposesAPointTheFeasibilityTestRejects) {
  // Branin's box with x1 + x2 <= 8 (in the space's units): rules out the minima at
  // (-pi, 12.275) and, near the edge, leaves (pi, 2.275) feasible.
  const BenchmarkFunction branin = Branin();
  int rejected = 0;
  const Feasibility feasible = [&rejected](const std::vector<double>& x) {
    const bool ok = x[0] + x[1] <= 8.0;
    if (!ok) ++rejected;
    return ok;
  };
  SurrogateSearchOptions options;
  options.budget = 20;
  options.batch_size = 3;
  SurrogateSearch search(branin.space, options, feasible);
  NoisyObjective objective(branin, 3.0, 17);
  const SurrogateResult result =
      search.Minimize([&objective](const std::vector<double>& x) { return objective(x); });
  ASSERT_EQ(result.points.size(), 20u);
  for (const auto& x : result.points) EXPECT_LE(x[0] + x[1], 8.0) << x[0] << ", " << x[1];
  EXPECT_GT(rejected, 0);  // the test did reject candidates: the constraint was binding
}

TEST(SurrogateSearch, MinimizeWithABudgetIsTheSearchWithThatBudget) {
  const BenchmarkFunction branin = Branin();
  SurrogateSearchOptions options;  // budget 30
  SurrogateSearch with_argument(branin.space, options);
  NoisyObjective first(branin, 3.0, 21);
  const SurrogateResult a = with_argument.Minimize(
      [&first](const std::vector<double>& x) { return first(x); }, 12);
  options.budget = 12;
  SurrogateSearch with_option(branin.space, options);
  NoisyObjective second(branin, 3.0, 21);
  const SurrogateResult b =
      with_option.Minimize([&second](const std::vector<double>& x) { return second(x); });
  ASSERT_EQ(a.points.size(), 12u);
  EXPECT_EQ(a.points, b.points);
  EXPECT_THROW(with_argument.Minimize([](const std::vector<double>&) { return 0.0; }, 20),
               std::logic_error);
}

TEST(SurrogateSearch, RefusesBadOptionsAndData) {
  const BenchmarkFunction branin = Branin();
  SurrogateSearchOptions options;
  options.batch_size = 0;
  test::ExpectInvalid([&] { SurrogateSearch(branin.space, options); }, {"batch_size", "0"});
  options = {};
  options.initial_points = 40;
  test::ExpectInvalid([&] { SurrogateSearch(branin.space, options); }, {"initial_points", "40"});
  options = {};
  SurrogateSearch search(branin.space, options);
  test::ExpectInvalid([&] { search.Tell({{0.0, 0.0}}, {std::nan("")}); }, {"value 0", "nan"});
  EXPECT_THROW(search.Tell({{20.0, 0.0}}, {1.0}), std::invalid_argument);
  EXPECT_EQ(search.evaluations(), 0);
  const Feasibility never = [](const std::vector<double>&) { return false; };
  EXPECT_THROW(SurrogateSearch(branin.space, options, never), std::runtime_error);
}

}  // namespace
}  // namespace interlock::optimizers
