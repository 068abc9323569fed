// The rib tensile test's own validity checks (rib_tensile.h) and its estimates, run for real:
// a bond stiffness so high that the rib breaks before the stiffness strain is a failed run with
// the reason, found at once, and `check` sees how long a run would take before it starts.
#include <gtest/gtest.h>

#include <chrono>

#include "study/protocols/rib_tensile/rib_tensile.h"

namespace interlock {
namespace {

TEST(RibValidity, ABondStiffnessThatBreaksTheRibBeforeTheStiffnessStrainFailsTheRun) {
  // 1e16 Pa/m: before this check, status ok with a stiffness of 2.6e-6 N/m, 9 of 29 bonds
  // broken, after 3.4e6 steps (45 s).
  RibTensileTest test;
  const nlohmann::json p = {{"bond_normal_stiffness", 1e16}};
  ASSERT_TRUE(test.Check(p, "/test/parameters").empty());
  const auto start = std::chrono::steady_clock::now();
  const TestOutcome out = test.Run(p, 1);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(out.status, EvaluationStatus::kFailed);
  EXPECT_NE(out.message.find("invalid run: 9 of 29 bonds broke"), std::string::npos)
      << out.message;
  EXPECT_NE(out.message.find("before the stiffness strain 0.005"), std::string::npos)
      << out.message;
  EXPECT_EQ(out.metrics.count("stiffness"), 0u);
  EXPECT_LT(seconds, 10.0);  // it stops at the first sample that found a broken bond
}

TEST(RibValidity, AValidPullIsUntouched) {
  // The default rib: ok, no note, the product's stiffness (bit-identical to before the checks:
  // they only read the state).
  const TestOutcome out = RibTensileTest().Run(nlohmann::json::object(), 1);
  ASSERT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  EXPECT_TRUE(out.message.empty()) << out.message;
  EXPECT_EQ(out.metrics.at("stiffness"), 451000.00000046089);
  EXPECT_EQ(out.metrics.at("steps"), 73895.0);
}

TEST(RibValidity, TheEstimateCountsTheStepsOfThePull) {
  RibTensileTest test;
  const auto base = test.Estimate(nlohmann::json::object());
  ASSERT_EQ(base.count("estimated_cost"), 1u);
  EXPECT_EQ(base.at("estimated_steps"), 73895.0);  // what the run takes (above)
  EXPECT_GT(base.at("estimated_cost"), 0.1);
  EXPECT_LT(base.at("estimated_cost"), 10.0);
  // The step goes as 1/sqrt(k̄n): 1e20 Pa/m is 5600 times the default's steps, over an hour.
  const auto stiff = test.Estimate({{"bond_normal_stiffness", 1e20}});
  EXPECT_GT(stiff.at("estimated_steps"), 1e8);
  EXPECT_GT(stiff.at("estimated_cost"), 3600.0);
}

TEST(RibValidity, CheckRefusesAPullOfMoreThanABillionSteps) {
  RibTensileTest test;
  const auto issues = test.Check({{"pull_velocity", 1e-6}}, "/test/parameters");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/test/parameters/pull_velocity");
  EXPECT_NE(issues[0].rule.find("more than 1e+09"), std::string::npos) << issues[0].rule;
}

}  // namespace
}  // namespace interlock
