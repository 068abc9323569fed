// The cyclic plate test's validity checks (cyclic_plate_validity.h) on synthetic cases — a real
// run takes minutes to hours — and its time-step fractions refused at check time.
#include <gtest/gtest.h>

#include "study/protocols/cyclic_plate/cyclic_plate.h"
#include "study/protocols/cyclic_plate/cyclic_plate_validity.h"

namespace interlock {
namespace {

// Cycles 1..n with the given ruts and a peak force each.
std::vector<cyclic::CycleRecord> Cycles(const std::vector<double>& ruts, double peak = 4.2e4) {
  std::vector<cyclic::CycleRecord> out;
  for (std::size_t k = 0; k < ruts.size(); ++k) {
    cyclic::CycleRecord r;
    r.cycle = static_cast<int>(k + 1);
    r.rut = ruts[k];
    r.peak_force = peak;
    out.push_back(r);
  }
  return out;
}

constexpr double kLayer = 0.25, kStop = 4e4;

TEST(CyclicValidity, APlausibleCaseIsValid) {
  RunValidity v;
  CheckCyclicCase("", kLayer, kStop, 0.38, Cycles({0.0076, 0.012, 0.021}), v);
  EXPECT_TRUE(v.ok()) << v.Text();
  TestOutcome out;
  v.ApplyTo(out);
  EXPECT_EQ(out.status, EvaluationStatus::kOk);
}

TEST(CyclicValidity, ARutDeeperThanTheLayerIsInvalid) {
  RunValidity v;
  CheckCyclicCase("", kLayer, kStop, 0.38, Cycles({0.01, 0.4, 0.9}), v);
  ASSERT_EQ(v.reasons().size(), 1u) << v.Text();
  EXPECT_NE(v.reasons()[0].find("the rut at cycle 2 is 0.4 m, beyond the layer thickness 0.25 m"),
            std::string::npos)
      << v.Text();
  TestOutcome out;
  out.message = "a note";
  v.ApplyTo(out);
  EXPECT_EQ(out.status, EvaluationStatus::kFailed);
  EXPECT_EQ(out.message.rfind("invalid run: the rut at cycle 2", 0), 0u) << out.message;
  EXPECT_NE(out.message.find("; a note"), std::string::npos) << out.message;
}

TEST(CyclicValidity, APlateThrownUpOrANanRutIsInvalid) {
  RunValidity up;
  CheckCyclicCase("unstabilized twin", kLayer, kStop, 0.38, Cycles({0.01, -0.3}), up);
  ASSERT_FALSE(up.ok());
  EXPECT_EQ(up.reasons()[0].rfind("unstabilized twin: the rut at cycle 2", 0), 0u) << up.Text();
  RunValidity nan;
  CheckCyclicCase("", kLayer, kStop, 0.38, Cycles({std::nan("")}), nan);
  EXPECT_FALSE(nan.ok());
}

TEST(CyclicValidity, APeakForceFarBeyondTheStopForceIsInvalid) {
  RunValidity fine;
  CheckCyclicCase("", kLayer, kStop, 0.38, Cycles({0.01}, 3.0 * kStop), fine);
  EXPECT_TRUE(fine.ok()) << fine.Text();  // a drop overshoots, within reason
  RunValidity blown;
  CheckCyclicCase("", kLayer, kStop, 0.38, Cycles({0.01}, 11.0 * kStop), blown);
  ASSERT_EQ(blown.reasons().size(), 1u);
  EXPECT_NE(blown.reasons()[0].find("peaked at 4.4e+05 N"), std::string::npos) << blown.Text();
}

TEST(CyclicValidity, APorosityOutsideZeroToOneIsInvalid) {
  for (double porosity : {0.0, 1.0, -0.1, std::nan("")}) {
    RunValidity v;
    CheckCyclicCase("", kLayer, kStop, porosity, Cycles({0.01}), v);
    EXPECT_FALSE(v.ok()) << porosity;
  }
}

TEST(CyclicValidity, CheckRefusesTimeStepFractionsNearTheCriticalStep) {
  CyclicPlateTest test;
  auto has = [](const std::vector<ConfigIssue>& issues, const std::string& pointer) {
    for (const ConfigIssue& i : issues) {
      if (i.pointer == pointer && i.rule.find(", 0.9]") != std::string::npos) {
        return true;
      }
    }
    return false;
  };
  const std::string at = "/test/parameters";
  EXPECT_FALSE(has(test.Check({{"time_step_safety", 0.9}}, at), at + "/time_step_safety"));
  EXPECT_TRUE(has(test.Check({{"time_step_safety", 0.95}}, at), at + "/time_step_safety"));
  EXPECT_TRUE(has(test.Check({{"loading_time_step_safety", 0.95}}, at),
                  at + "/loading_time_step_safety"));
  EXPECT_FALSE(has(test.Check({{"loading_time_step_safety", 0.0}}, at),
                   at + "/loading_time_step_safety"));  // 0: the preparation's fraction
}

}  // namespace
}  // namespace interlock
