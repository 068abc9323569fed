// The analytic test on typed options (study/protocols/analytic/analytic.h): a value the
// declaration refuses is a failed run with the reason, never a run as given or as the default.
#include "study/protocols/analytic/analytic.h"

#include <gtest/gtest.h>

#include <string>

namespace interlock {
namespace {

TEST(AnalyticTest, RefusedValuesFailTheRunWithTheReason) {
  const AnalyticTest test;
  // Before: noise_std = -1 ran (as no noise) and was recorded ok.
  const TestOutcome negative = test.Run({{"function", "sphere"}, {"x", {1}}, {"noise_std", -1}}, 1);
  EXPECT_EQ(negative.status, EvaluationStatus::kFailed);
  EXPECT_EQ(negative.message.rfind(kBadInputPrefix, 0), 0u) << negative.message;
  EXPECT_NE(negative.message.find("/test/parameters/noise_std = -1: must be >= 0"),
            std::string::npos)
      << negative.message;
  // Before: an unknown function ran as Rastrigin's.
  const TestOutcome abc = test.Run({{"function", "abc"}, {"x", {1}}}, 1);
  EXPECT_EQ(abc.status, EvaluationStatus::kFailed);
  EXPECT_NE(abc.message.find("/test/parameters/function = \"abc\": must be one of"),
            std::string::npos)
      << abc.message;
  // Check reports both, as check-time issues.
  const auto issues = test.Check({{"function", "abc"}, {"x", {1}}, {"noise_std", -1}}, "/p");
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].pointer, "/p/function");
  EXPECT_EQ(issues[1].pointer, "/p/noise_std");
}

TEST(AnalyticTest, CoordinatesAsKeysOrAList) {
  const AnalyticTest test;
  const TestOutcome keys = test.Run({{"function", "rosenbrock"}, {"x0", 0.5}, {"x1", -1.5}}, 1);
  const TestOutcome list = test.Run({{"function", "rosenbrock"}, {"x", {0.5, -1.5}}}, 1);
  ASSERT_EQ(keys.status, EvaluationStatus::kOk) << keys.message;
  EXPECT_EQ(keys.metrics.at("value"), RosenbrockFunction({0.5, -1.5}));
  EXPECT_EQ(keys.metrics, list.metrics);
  EXPECT_EQ(test.ResolvedParameters({{"function", "sphere"}, {"x0", 2}}).at("x"),
            nlohmann::json({2.0}));
  EXPECT_FALSE(test.Check({{"function", "sphere"}}, "/p").empty());  // no point
  EXPECT_FALSE(test.Check({{"function", "sphere"}, {"x", {1}}, {"x0", 1}}, "/p").empty());
  EXPECT_FALSE(test.Check({{"function", "sphere"}, {"x1", 1}}, "/p").empty());  // gap
  EXPECT_FALSE(test.Check({{"x", {1}}}, "/p").empty());  // no function
  EXPECT_NE(test.option_set()->Find("/x3"), nullptr);
  EXPECT_EQ(test.option_set()->Find("/delay_s")->unit, "s");
}

}  // namespace
}  // namespace interlock
