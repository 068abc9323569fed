// The geogrid lab tests' own validity checks and estimates (flexural.h, compression.h):
// a strip whose bonds broke is a failed run with the reason, a time step too close to the
// critical one is refused at check time, and each test estimates its cost before running.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "study/protocols/compression/compression.h"
#include "study/protocols/flexural/flexural.h"

namespace interlock {
namespace {

bool HasIssue(const std::vector<ConfigIssue>& issues, const std::string& pointer,
              const std::string& rule_part) {
  for (const ConfigIssue& i : issues) {
    if (i.pointer == pointer && i.rule.find(rule_part) != std::string::npos) return true;
  }
  return false;
}

// One hexagon, one stage (the edge half a rib in), at most 20,000 steps: a second.
nlohmann::json SmallStrip() {
  return {{"hexagons", 1}, {"edge_steps", 1}, {"edge_step", 0.5}, {"max_steps_per_stage", 20000}};
}

TEST(FlexuralValidity, AStripWhoseBondsBrokeUnderItsWeightIsAFailedRun) {
  // Before: status ok, with a note in the message.
  FlexuralTest test;
  nlohmann::json p = SmallStrip();
  p["bond_tensile_strength"] = 1.0;  // Pa: the strip's weight breaks it...
  p["gravity"] = 1000.0;             // ... at once
  ASSERT_TRUE(test.Check(p, "/test/parameters").empty());
  const TestOutcome out = test.Run(p, 1);
  EXPECT_EQ(out.status, EvaluationStatus::kFailed);
  EXPECT_NE(out.message.find("invalid run: "), std::string::npos) << out.message;
  EXPECT_NE(out.message.find("bonds broke under the strip's weight"), std::string::npos)
      << out.message;
  EXPECT_GT(out.metrics.at("broken_bonds"), 0.0);  // kept for diagnosis
}

TEST(FlexuralValidity, AnIntactStripIsOk) {
  const TestOutcome out = FlexuralTest().Run(SmallStrip(), 1);
  EXPECT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  EXPECT_EQ(out.metrics.at("broken_bonds"), 0.0);
}

TEST(FlexuralValidity, CheckRefusesATimeStepNearTheCriticalOne) {
  FlexuralTest test;
  EXPECT_TRUE(test.Check({{"time_step_safety", 0.9}}, "/test/parameters").empty());
  EXPECT_TRUE(HasIssue(test.Check({{"time_step_safety", 0.95}}, "/test/parameters"),
                       "/test/parameters/time_step_safety", "must be at most 0.9"));
}

TEST(FlexuralValidity, TheEstimateGrowsWithTheStrip) {
  FlexuralTest test;
  const auto base = test.Estimate(nlohmann::json::object());
  ASSERT_EQ(base.count("estimated_cost"), 1u);
  // The default: 3 stages of 2.7e5 steps, about the measured 200 s.
  EXPECT_EQ(base.at("estimated_steps"), 3 * 2.7e5);
  EXPECT_GT(base.at("estimated_cost"), 50.0);
  EXPECT_LT(base.at("estimated_cost"), 500.0);
  const auto longer = test.Estimate({{"hexagons", 8}});
  EXPECT_GT(longer.at("estimated_cost"), base.at("estimated_cost"));
  EXPECT_TRUE(test.Estimate({{"time_step_safety", 2.0}}).empty());  // invalid: no estimate
}

TEST(CompressionValidity, CheckRefusesATimeStepNearTheCriticalOne) {
  CompressionTest test;
  EXPECT_TRUE(test.Check({{"time_step_safety", 0.8}}, "/test/parameters").empty());
  EXPECT_TRUE(HasIssue(test.Check({{"time_step_safety", 1.0}}, "/test/parameters"),
                       "/test/parameters/time_step_safety", "must be at most 0.9"));
}

TEST(CompressionValidity, TheEstimateCountsThePushAndTheHold) {
  CompressionTest test;
  const auto base = test.Estimate(nlohmann::json::object());
  ASSERT_EQ(base.count("estimated_cost"), 1u);
  EXPECT_EQ(base.at("estimated_steps"), 50000.0);
  // Measured 15-25 s for the default push.
  EXPECT_GT(base.at("estimated_cost"), 5.0);
  EXPECT_LT(base.at("estimated_cost"), 60.0);
  const auto held = test.Estimate({{"hold_steps", 50000}});
  EXPECT_EQ(held.at("estimated_steps"), 100000.0);
  EXPECT_NEAR(held.at("estimated_cost"), 2.0 * base.at("estimated_cost"), 1e-9);
}

}  // namespace
}  // namespace interlock
