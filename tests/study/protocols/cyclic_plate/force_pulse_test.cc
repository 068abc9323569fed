// The force-pulse loading and the inertial number (force_pulse.h): the pulse's target, the
// inertial number against a hand calculation, the new options' refusals, and the plate's contact
// force following the pulse on a tiny specimen.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "study/protocols/cyclic_plate/force_pulse.h"
#include "study/protocols/registry.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

using cyclic::InertialGauge;
using cyclic::InertialNumber;
using cyclic::PulseTarget;

// How closely the plate's contact force follows the pulse on the tiny specimen, a hard case: a
// 100 mm plate on a handful of stones, whose force jumps as each slips. Measured with the 5 kg
// plate: largest |F − F_target| 0.12 of stop_force, mean peak 1.1 % above it (50 kg: 0.56 and
// 31 %, the plate's own period there being near the pulse's; 0.5 kg: 0.035 and 0.1 %).
constexpr double kTrackingBound = 0.2;
constexpr double kPeakBound = 0.05;

TEST(ForcePulse, HaversineTargetFromSeatToPeakAndBack) {
  EXPECT_DOUBLE_EQ(PulseTarget(0.0, 0.05, 500.0, 10'000.0), 500.0);
  EXPECT_NEAR(PulseTarget(0.0125, 0.05, 500.0, 10'000.0), 5250.0, 1e-9);  // sin²(π/4) = 1/2
  EXPECT_DOUBLE_EQ(PulseTarget(0.025, 0.05, 500.0, 10'000.0), 10'000.0);
  EXPECT_NEAR(PulseTarget(0.05, 0.05, 500.0, 10'000.0), 500.0, 1e-9);
  EXPECT_NEAR(PulseTarget(0.07, 0.05, 500.0, 10'000.0), 500.0, 1e-9);  // held after T
}

TEST(InertialNumber, AsTheFormulaSaysByHand) {
  // A 150 mm plate (R = 0.075 m) sinking at 10 mm/s under 10 kN on 42 mm limestone:
  // γ̇ = 0.01 / 0.075 = 0.13333 1/s, p = 10e3 / (π 0.075²) = 565,884 Pa,
  // √(p/ρ) = √(565,884 / 2650) = 14.6131 m/s, I = 0.13333 · 0.042 / 14.6131 = 3.8322e-4.
  EXPECT_NEAR(InertialNumber(-0.01, 0.075, 0.042, 565'884.0, 2650.0), 3.8322e-4, 1e-7);
  const InertialGauge gauge{0.075, 0.042, 2650.0, 500.0};
  EXPECT_NEAR(gauge.At(-0.01, 10e3), 3.8322e-4, 1e-7);
  // Below the seating force the pressure is the seating force's: 20x less, I √20 times more.
  EXPECT_NEAR(gauge.At(0.01, 10.0), 3.8322e-4 * std::sqrt(20.0), 1e-7);
  EXPECT_EQ(gauge.At(0.01, 0.0), gauge.At(0.01, 500.0));
}

std::vector<ConfigIssue> CheckOf(const nlohmann::json& p) {
  return MakeVirtualTest("cyclic_plate")->Check(p, "/test/parameters");
}

bool Names(const std::vector<ConfigIssue>& issues, const std::string& pointer) {
  for (const ConfigIssue& i : issues) {
    if (i.pointer == pointer) return true;
  }
  return false;
}

TEST(ForcePulseOptions, BadValuesAreRefusedAtTheirPointer) {
  EXPECT_TRUE(CheckOf({{"loading", "force_pulse"}}).empty());
  EXPECT_TRUE(Names(CheckOf({{"loading", "ramp"}}), "/test/parameters/loading"));
  EXPECT_TRUE(Names(CheckOf({{"loading", "force_pulse"}, {"pulse_duration", 0.0}}),
                    "/test/parameters/pulse_duration"));
  EXPECT_TRUE(Names(CheckOf({{"loading", "force_pulse"}, {"pulse_duration", -0.05}}),
                    "/test/parameters/pulse_duration"));
  EXPECT_TRUE(Names(CheckOf({{"loading", "force_pulse"}, {"pulse_plate_mass", 0.0}}),
                    "/test/parameters/pulse_plate_mass"));
  // A free clump pressed by a force would tilt on the heave: the pulse needs the guided plate.
  EXPECT_TRUE(Names(CheckOf({{"loading", "force_pulse"}, {"guided_plate", false}}),
                    "/test/parameters/guided_plate"));
  // The pulse starts and ends at the seating force: it cannot be 0 (a drop's "lifted free").
  EXPECT_TRUE(Names(CheckOf({{"loading", "force_pulse"}, {"seating_force", 0.0}}),
                    "/test/parameters/seating_force"));
  EXPECT_TRUE(CheckOf({{"loading", "drop"}, {"seating_force", 0.0}}).empty());
}

// A tiny unstabilized layer (2 x 1 periods of BM70, 100 mm thick: a few hundred spheres) under a
// 100 mm plate pulsed 3 times from 250 N to 5 kN.
TEST(ForcePulse, ThePlatesForceFollowsThePulseOnATinySpecimen) {
  const nlohmann::json p = {{"stabilized", false},      {"dmax_over_rib", 0.7},
                            {"periods_x", 2},           {"periods_y", 1},
                            {"layer_thickness", 0.1},   {"lifts", 2},
                            {"geogrid_lift", 1},        {"plate_diameter", 0.1},
                            {"plate_weight", 6250.0},   {"stop_force", 5000.0},
                            {"cycles", 3},              {"loading", "force_pulse"},  {"pulse_plate_mass", 5},
                            {"max_settle_time", 0.5},   {"max_compaction_time", 0.5}};
  const auto test = MakeVirtualTest("cyclic_plate");
  ASSERT_TRUE(test->Check(p, "/test/parameters").empty());
  const TestOutcome out = test->Run(p, 1);
  ASSERT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  const auto& m = out.metrics;
  EXPECT_EQ(m.at("cycles_run"), 3.0);
  EXPECT_GT(m.at("rut"), 0.0);
  EXPECT_GT(m.at("inertial_number_max"), 0.0);
  EXPECT_LE(m.at("inertial_number_median"), m.at("inertial_number_max"));
  EXPECT_LT(m.at("pulse_tracking_error"), kTrackingBound) << m.at("pulse_tracking_error");
  EXPECT_NEAR(m.at("peak_force_mean") / 5000.0, 1.0, kPeakBound);
}

}  // namespace
}  // namespace interlock
