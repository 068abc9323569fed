// DesignSpace: validation names the variable and the field; clipping, bounds and the unit-cube
// maps behave for every kind.
#include "optimizers/design_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tests/optimizers/test_support.h"

namespace interlock::optimizers {
namespace {

using test::Categorical;
using test::Continuous;
using test::ExpectInvalid;
using test::Integer;

DesignSpace Mixed() {
  return DesignSpace{{Continuous("d50", 0.01, 0.05), Integer("layers", 2, 6),
                      Categorical("grid", {"TX130", "TX160", "TX190L"})}};
}

TEST(DesignSpace, HelpersReportDimensionKindsAndBounds) {
  const DesignSpace space = Mixed();
  EXPECT_NO_THROW(space.Validate());
  EXPECT_EQ(space.Dimension(), 3u);
  EXPECT_FALSE(space.IsContinuous());
  EXPECT_TRUE(test::Box2d().IsContinuous());
  EXPECT_EQ(space.IndexOf("layers"), 1u);
  ExpectInvalid([&] { space.IndexOf("d10"); }, {"d10"});
  EXPECT_EQ(space.LowerBounds(), (std::vector<double>{0.01, 2, 0}));
  EXPECT_EQ(space.UpperBounds(), (std::vector<double>{0.05, 6, 2}));
  EXPECT_EQ(space.variables[1].LevelCount(), 5u);
  EXPECT_EQ(space.variables[2].LevelCount(), 3u);
  // Middle of each range; discrete ones take the level at or below it.
  const std::vector<double> initial = space.InitialPoint();
  EXPECT_DOUBLE_EQ(initial[0], 0.03);
  EXPECT_EQ(initial[1], 4.0);
  EXPECT_EQ(initial[2], 1.0);
  DesignSpace with_initial = space;
  with_initial.variables[0].initial = 0.02;
  EXPECT_EQ(with_initial.InitialPoint()[0], 0.02);
}

TEST(DesignSpace, ClipClampsAndRoundsToLevels) {
  const DesignSpace space = Mixed();
  EXPECT_EQ(space.Clip({0.2, 3.6, -1.0}), (std::vector<double>{0.05, 4, 0}));
  EXPECT_EQ(space.Clip({-1.0, 9.0, 1.4}), (std::vector<double>{0.01, 6, 1}));
  EXPECT_EQ(space.Clip({0.02, 3.0, 2.0}), (std::vector<double>{0.02, 3, 2}));
}

TEST(DesignSpace, UnitCubeMapsRoundTrip) {
  const DesignSpace space = Mixed();
  const std::vector<double> x{0.02, 5, 2};
  const std::vector<double> u = space.ToUnit(x);
  EXPECT_DOUBLE_EQ(u[0], 0.25);
  EXPECT_DOUBLE_EQ(u[1], 3.5 / 5.0);  // centre of the 4th of 5 cells
  EXPECT_DOUBLE_EQ(u[2], 2.5 / 3.0);
  const std::vector<double> back = space.FromUnit(u);
  EXPECT_NEAR(back[0], x[0], 1e-15);
  EXPECT_EQ(back[1], x[1]);
  EXPECT_EQ(back[2], x[2]);
  // Cell edges: each discrete level owns [i/k, (i+1)/k); u = 1 is the last level.
  EXPECT_EQ(space.FromUnit({0.0, 0.0, 0.0}), (std::vector<double>{0.01, 2, 0}));
  EXPECT_EQ(space.FromUnit({1.0, 1.0, 1.0}), (std::vector<double>{0.05, 6, 2}));
  EXPECT_EQ(space.FromUnit({0.5, 0.3999, 0.34})[1], 3.0);
  EXPECT_EQ(space.FromUnit({0.5, 0.4, 0.34})[2], 1.0);
  ExpectInvalid([&] { space.FromUnit({0.5}); }, {"1 coordinates"});
  ExpectInvalid([&] { space.ToUnit({0.5, 3, 0}); }, {"d50", "0.5"});
}

TEST(DesignSpace, CheckPointNamesTheCoordinate) {
  const DesignSpace space = Mixed();
  EXPECT_NO_THROW(space.CheckPoint({0.03, 2, 0}, "x0"));
  ExpectInvalid([&] { space.CheckPoint({0.03, 2.5, 0}, "x0"); }, {"x0", "layers", "2.5", "level"});
  ExpectInvalid([&] { space.CheckPoint({0.03, 2, 3}, "x0"); }, {"grid", "3"});
  ExpectInvalid([&] { space.CheckPoint({std::nan(""), 2, 0}, "x0"); }, {"d50"});
  ExpectInvalid([&] { space.CheckPoint({0.03, 2}, "x0"); }, {"2 coordinates"});
}

TEST(DesignSpace, ValidateNamesVariableAndField) {
  const auto expect_bad = [](DesignVariable v, std::vector<std::string> fragments) {
    ExpectInvalid([&] { DesignSpace{{v}}.Validate(); }, fragments);
  };
  expect_bad(Continuous("", 0, 1), {"name"});
  expect_bad(Continuous("x", 1, 1), {"'x'", "lower", "upper"});
  expect_bad(Continuous("x", 2, 1), {"'x'", "lower (2)", "upper (1)"});
  expect_bad(Continuous("x", -std::numeric_limits<double>::infinity(), 1), {"'x'", "lower"});
  expect_bad(Continuous("x", 0, std::nan("")), {"'x'", "upper"});
  expect_bad(Integer("n", 0.5, 3), {"'n'", "lower (0.5)", "whole"});
  expect_bad(Integer("n", 0, 3.5), {"'n'", "upper (3.5)", "whole"});
  DesignVariable with_choices = Continuous("x", 0, 1);
  with_choices.choices = {"a"};
  expect_bad(with_choices, {"'x'", "choices", "continuous"});
  expect_bad(Categorical("g", {}), {"'g'", "choices"});
  expect_bad(Categorical("g", {"a", "b", "a"}), {"'g'", "choices", "'a'", "twice"});
  DesignVariable outside = Continuous("x", 0, 1);
  outside.initial = 1.5;
  expect_bad(outside, {"'x'", "initial (1.5)"});
  DesignVariable off_level = Integer("n", 0, 3);
  off_level.initial = 1.5;
  expect_bad(off_level, {"'n'", "initial (1.5)", "whole"});
  ExpectInvalid(
      [] {
        DesignSpace{{Continuous("x", 0, 1), Continuous("x", 1, 2)}}.Validate();
      },
      {"'x'", "twice"});
  EXPECT_NO_THROW(DesignSpace{}.Validate());
}

}  // namespace
}  // namespace interlock::optimizers
