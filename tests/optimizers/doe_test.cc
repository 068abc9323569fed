// Designs of experiments: grid counts, values and order; Latin hypercube stratification,
// determinism per seed and level balance for discrete variables.
#include "optimizers/doe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "tests/optimizers/test_support.h"

namespace interlock::optimizers {
namespace {

using test::Categorical;
using test::Continuous;
using test::ExpectInvalid;
using test::Integer;

TEST(FullFactorial, CountValuesAndOrder) {
  const DesignSpace space{{Continuous("d50", 0.01, 0.05), Integer("layers", 2, 4),
                           Categorical("grid", {"TX130", "TX190L"})}};
  const DesignPoints points = FullFactorial(space, {5, 0, 0});
  ASSERT_EQ(points.size(), 5u * 3u * 2u);
  // Last variable fastest.
  EXPECT_EQ(points[0], (std::vector<double>{0.01, 2, 0}));
  EXPECT_EQ(points[1], (std::vector<double>{0.01, 2, 1}));
  EXPECT_EQ(points[2], (std::vector<double>{0.01, 3, 0}));
  EXPECT_EQ(points[6][0], 0.02);
  EXPECT_EQ(points.back(), (std::vector<double>{0.05, 4, 1}));
  // Every combination exactly once, continuous values equally spaced with exact end points.
  std::set<std::vector<double>> unique(points.begin(), points.end());
  EXPECT_EQ(unique.size(), points.size());
  std::set<double> d50;
  for (const auto& p : points) d50.insert(p[0]);
  ASSERT_EQ(d50.size(), 5u);
  const std::vector<double> expected{0.01, 0.02, 0.03, 0.04, 0.05};
  std::size_t i = 0;
  for (double v : d50) EXPECT_NEAR(v, expected[i++], 1e-15);
  EXPECT_EQ(*d50.rbegin(), 0.05);
  // The one-argument form takes every level of the discrete variables.
  EXPECT_EQ(FullFactorial(space, 5), points);
}

TEST(FullFactorial, IntegerSubsetAndSingleLevel) {
  const DesignSpace space{{Integer("n", 0, 10), Continuous("x", -1, 1)}};
  const DesignPoints points = FullFactorial(space, {4, 1});
  ASSERT_EQ(points.size(), 4u);
  // 0, 10/3, 20/3, 10 rounded: whole and distinct.
  EXPECT_EQ(points[0], (std::vector<double>{0, 0}));
  EXPECT_EQ(points[1], (std::vector<double>{3, 0}));
  EXPECT_EQ(points[2], (std::vector<double>{7, 0}));
  EXPECT_EQ(points[3], (std::vector<double>{10, 0}));
  EXPECT_EQ(FullFactorial(space, {11, 2}).size(), 22u);
}

TEST(FullFactorial, RefusesBadLevels) {
  const DesignSpace space{
      {Continuous("x", 0, 1), Integer("n", 0, 3), Categorical("g", {"a", "b"})}};
  ExpectInvalid([&] { FullFactorial(space, {0, 0, 0}); }, {"'x'", "at least 1"});
  ExpectInvalid([&] { FullFactorial(space, {2, 5, 0}); }, {"'n'", "only 4"});
  ExpectInvalid([&] { FullFactorial(space, {2, -1, 0}); }, {"'n'"});
  ExpectInvalid([&] { FullFactorial(space, {2, 0, 3}); }, {"'g'", "2 choices"});
  ExpectInvalid([&] { FullFactorial(space, {2, 0}); }, {"levels has 2 entries"});
  ExpectInvalid([] { FullFactorial(DesignSpace{}, std::vector<int>{}); }, {"no variables"});
  const DesignSpace big{{Continuous("x", 0, 1), Continuous("y", 0, 1), Continuous("z", 0, 1)}};
  ExpectInvalid([&] { FullFactorial(big, {1000, 1000, 1000}); }, {"more than", "'z'"});
}

DesignSpace LhsSpace() {
  return DesignSpace{{Continuous("a", 0, 1), Continuous("b", -3, 7), Continuous("c", 1e-3, 2e-3)}};
}

// Bin of a continuous coordinate among n equal bins of its range.
std::size_t Bin(const DesignVariable& v, double x, std::size_t n) {
  const double u = (x - v.lower) / (v.upper - v.lower);
  return std::min(static_cast<std::size_t>(std::floor(u * static_cast<double>(n))), n - 1);
}

TEST(LatinHypercube, EachBinOfEachVariableHoldsOnePoint) {
  const DesignSpace space = LhsSpace();
  for (int n : {1, 2, 7, 64, 257}) {
    for (bool centered : {false, true}) {
      LatinHypercubeOptions options;
      options.points = n;
      options.seed = 12345;
      options.centered = centered;
      const DesignPoints points = LatinHypercube(space, options);
      ASSERT_EQ(points.size(), static_cast<std::size_t>(n));
      for (std::size_t j = 0; j < space.Dimension(); ++j) {
        std::vector<int> count(n, 0);
        for (const auto& p : points) {
          ASSERT_EQ(p.size(), 3u);
          ASSERT_GE(p[j], space.variables[j].lower);
          ASSERT_LE(p[j], space.variables[j].upper);
          ++count[Bin(space.variables[j], p[j], n)];
        }
        for (int b = 0; b < n; ++b) {
          EXPECT_EQ(count[b], 1) << "n " << n << " variable " << j << " bin " << b;
        }
        if (centered) {
          for (const auto& p : points) {
            const double u = space.ToUnit(p)[j] * n;
            EXPECT_NEAR(u - std::floor(u), 0.5, 1e-9);
          }
        }
      }
    }
  }
}

TEST(LatinHypercube, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const DesignSpace space = LhsSpace();
  LatinHypercubeOptions options;
  options.points = 20;
  options.seed = 7;
  const DesignPoints first = LatinHypercube(space, options);
  EXPECT_EQ(LatinHypercube(space, options), first);  // bit for bit
  options.seed = 8;
  const DesignPoints other = LatinHypercube(space, options);
  EXPECT_NE(other, first);
  std::size_t same = 0;
  for (std::size_t i = 0; i < first.size(); ++i) same += first[i] == other[i];
  EXPECT_EQ(same, 0u);
}

// Pinned values: std::mt19937_64 is fixed by the standard and the mapping to doubles and
// permutations is our own, so these hold on every platform and standard library. A change here
// means designs stored by earlier studies no longer replay.
TEST(LatinHypercube, PinnedValuesForSeedOne) {
  const DesignSpace space{{Continuous("a", 0, 1), Continuous("b", 0, 1)}};
  LatinHypercubeOptions options;
  options.points = 4;
  options.seed = 1;
  const DesignPoints points = LatinHypercube(space, options);
  ASSERT_EQ(points.size(), 4u);
  const DesignPoints expected{{0x1.0561d8057935cp-2, 0x1.8b7333c69cff7p-1},
                              {0x1.2cea3ab9767e3p-1, 0x1.1cc37b0ce96c6p-3},
                              {0x1.f4a761695cc9bp-1, 0x1.651350d4204c9p-1},
                              {0x1.e20cd8d6456f4p-4, 0x1.38bcfc057e746p-2}};
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 2; ++j) EXPECT_EQ(points[i][j], expected[i][j]) << i << "," << j;
  }
}

TEST(LatinHypercube, DiscreteLevelsAreBalanced) {
  const DesignSpace space{{Integer("n", 1, 3), Categorical("g", {"a", "b", "c", "d"})}};
  LatinHypercubeOptions options;
  options.points = 12;
  options.seed = 3;
  const DesignPoints points = LatinHypercube(space, options);
  std::vector<int> n_count(3, 0), g_count(4, 0);
  for (const auto& p : points) {
    ASSERT_EQ(p[0], std::floor(p[0]));
    ASSERT_EQ(p[1], std::floor(p[1]));
    ++n_count[static_cast<int>(p[0]) - 1];
    ++g_count[static_cast<int>(p[1])];
  }
  // 12 bins over 3 (4) equal cells: each level owns exactly 4 (3) bins.
  EXPECT_EQ(n_count, (std::vector<int>{4, 4, 4}));
  EXPECT_EQ(g_count, (std::vector<int>{3, 3, 3, 3}));
}

TEST(LatinHypercube, OptionsValidate) {
  EXPECT_NO_THROW(LatinHypercubeOptions{}.Validate());
  LatinHypercubeOptions options;
  options.points = 0;
  ExpectInvalid([&] { options.Validate(); }, {"points (0)"});
  ExpectInvalid([&] { LatinHypercube(LhsSpace(), options); }, {"points"});
  ExpectInvalid([] { LatinHypercube(DesignSpace{}, LatinHypercubeOptions{}); }, {"no variables"});
}

// The greedy maximin subset: the centre first, then the points farthest from those chosen; a
// cluster of near-duplicates contributes one point, not several.
TEST(MaximinSubset, CentreFirstThenTheFarthestPoints) {
  DesignSpace space;
  space.variables = {Continuous("a", 0.0, 10.0), Continuous("b", -1.0, 1.0)};
  const DesignPoints candidates = {{0.1, -0.99}, {0.0, -1.0}, {10.0, 1.0}, {0.2, -0.98},
                                   {5.2, 0.1},   {10.0, -1.0}, {0.0, 1.0}};
  const DesignPoints chosen = MaximinSubset(space, candidates, 5);
  ASSERT_EQ(chosen.size(), 5u);
  EXPECT_EQ(chosen[0], (std::vector<double>{5.2, 0.1}));
  std::set<std::vector<double>> corners(chosen.begin() + 1, chosen.end());
  // Of the cluster near (0, -1), only one point (the corner itself, the farthest from the
  // centre) is taken; the other three corners complete the set.
  EXPECT_EQ(corners, (std::set<std::vector<double>>{{0.0, -1.0}, {10.0, 1.0}, {10.0, -1.0}, {0.0, 1.0}}));
  EXPECT_EQ(MaximinSubset(space, candidates, 10), candidates);
  EXPECT_TRUE(MaximinSubset(space, candidates, 0).empty());
  EXPECT_THROW(MaximinSubset(space, candidates, -1), std::invalid_argument);
}

}  // namespace
}  // namespace interlock::optimizers
