// The angle-of-repose test's validity and its cost estimate (repose.h): a small real pour
// for the energy balance, the rest without running.
#include <gtest/gtest.h>

#include <cmath>

#include "study/protocols/repose/repose.h"

namespace interlock {
namespace {

TEST(ReposeValidity, CheckRefusesATimeStepNearTheCriticalOne) {
  ReposeTest test;
  const std::string at = "/test/parameters";
  EXPECT_TRUE(test.Check({{"time_step_safety", 0.9}}, at).empty());
  bool refused = false;
  for (const ConfigIssue& i : test.Check({{"time_step_safety", 0.95}}, at)) {
    refused = refused || (i.pointer == at + "/time_step_safety" &&
                          i.rule.find("must be at most 0.9") != std::string::npos);
  }
  EXPECT_TRUE(refused);
}

TEST(ReposeValidity, TheEstimateIsAboutTheMeasuredRun) {
  ReposeTest test;
  const auto base = test.Estimate(nlohmann::json::object());
  ASSERT_EQ(base.count("estimated_cost"), 1u);
  // The defaults ran 107,440 steps of 4.63e-5 s in 105 s (repose_test.cc).
  EXPECT_NEAR(base.at("estimated_time_step"), 4.6316909947037142e-05, 1e-15);
  EXPECT_NEAR(base.at("estimated_steps"), 107440.0, 0.1 * 107440.0);
  EXPECT_GT(base.at("estimated_cost"), 50.0);
  EXPECT_LT(base.at("estimated_cost"), 200.0);
  // Twice the clumps: about twice the pour and the bodies.
  const auto more = test.Estimate({{"count", 1600}});
  EXPECT_GT(more.at("estimated_cost"), 3.0 * base.at("estimated_cost"));
  // A stiffer contact shortens the step: sqrt(100) = 10 times the steps.
  const auto stiff = test.Estimate({{"normal_stiffness", 2e7}});
  EXPECT_NEAR(stiff.at("estimated_steps") / base.at("estimated_steps"), 10.0, 0.01);
  EXPECT_TRUE(test.Estimate({{"count", -1}}).empty());  // invalid: no estimate
}

TEST(ReposeValidity, CheckRefusesAPourOfMoreThanABillionSteps) {
  // 1e15 N/m (the reader's bound) is 7e4 times the default's step count: 7.5e9 steps.
  ReposeTest test;
  const auto issues = test.Check({{"normal_stiffness", 1e15}}, "/test/parameters");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/test/parameters/normal_stiffness");
  EXPECT_NE(issues[0].rule.find("more than 1e+09"), std::string::npos) << issues[0].rule;
  EXPECT_TRUE(test.Check({{"normal_stiffness", 2e7}}, "/test/parameters").empty());
}

TEST(ReposeValidity, ASmallPourReportsAClosedEnergyBalance) {
  // 300 peralta-5 clumps: measured 0.048 of the energy dissipated; the check fails a run above
  // 0.25.
  const TestOutcome out = ReposeTest().Run({{"count", 300}}, 1);
  ASSERT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  const double error = out.metrics.at("energy_balance_error");
  EXPECT_GT(std::abs(error), 0.0);  // the ledger was kept
  EXPECT_LT(std::abs(error), 0.1);
}

}  // namespace
}  // namespace interlock
