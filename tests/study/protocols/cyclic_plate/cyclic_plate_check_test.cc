// The cyclic_plate test's parameter checks: every bad input the issue lists is refused before any
// simulation, with the JSON pointer of the offending parameter.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "study/protocols/registry.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

std::vector<ConfigIssue> CheckOf(const nlohmann::json& p) {
  return MakeVirtualTest("cyclic_plate")->Check(p, "/test/parameters");
}

// True when some issue names `pointer` and its rule contains `words`.
bool Names(const std::vector<ConfigIssue>& issues, const std::string& pointer,
           const std::string& words) {
  for (const ConfigIssue& i : issues) {
    if (i.pointer == pointer && i.rule.find(words) != std::string::npos) return true;
  }
  return false;
}

std::string All(const std::vector<ConfigIssue>& issues) {
  std::string s;
  for (const ConfigIssue& i : issues) s += i.pointer + " = " + i.value + ": " + i.rule + "\n";
  return s;
}

TEST(CyclicPlateCheck, DefaultsAreValid) {
  const auto issues = CheckOf(nlohmann::json::object());
  EXPECT_TRUE(issues.empty()) << All(issues);
  const auto test = MakeVirtualTest("cyclic_plate");
  ASSERT_NE(test, nullptr);
  const std::vector<std::string> metrics = test->Metrics();
  EXPECT_NE(std::find(metrics.begin(), metrics.end(), "geogrid_benefit"), metrics.end());
}

TEST(CyclicPlateCheck, FractionsOutsideZeroOne) {
  const auto issues = CheckOf({{"fines_mass_fraction", 1.2}});
  EXPECT_TRUE(Names(issues, "/test/parameters/fines_mass_fraction", "must be in [0"))
      << All(issues);
  EXPECT_TRUE(Names(CheckOf({{"fines_mass_fraction", -0.1}}),
                    "/test/parameters/fines_mass_fraction", "must be in [0"));
}

TEST(CyclicPlateCheck, DmaxLargerThanALiftOrTheLayer) {
  // 1.5 × 60 mm = 90 mm: more than one 62.5 mm lift of a 250 mm layer.
  const auto issues = CheckOf({{"dmax_over_rib", 1.5}});
  EXPECT_TRUE(Names(issues, "/test/parameters/dmax_over_rib", "larger than one lift"))
      << All(issues);
  const auto thin = CheckOf({{"layer_thickness", 0.02}});
  EXPECT_FALSE(thin.empty());
}

TEST(CyclicPlateCheck, PlateLargerThanTheBox) {
  const auto issues = CheckOf({{"plate_diameter", 0.5}});
  EXPECT_TRUE(Names(issues, "/test/parameters/plate_diameter", "smaller side")) << All(issues);
}

TEST(CyclicPlateCheck, StopForceAbovePlateWeight) {
  const auto issues = CheckOf({{"stop_force", 6e4}});
  EXPECT_TRUE(Names(issues, "/test/parameters/stop_force", "below plate_weight")) << All(issues);
}

TEST(CyclicPlateCheck, UnknownKeysAndNestedObjects) {
  EXPECT_TRUE(Names(CheckOf({{"cycels", 10}}), "/test/parameters/cycels", "unknown key"));
  EXPECT_TRUE(Names(CheckOf({{"aggregate", {{"friction", -1}}}}),
                    "/test/parameters/aggregate/friction", "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"aggregate", {{"rolling_friction", -0.1}}}}),
                    "/test/parameters/aggregate/rolling_friction", "must be in"));
  EXPECT_TRUE(CheckOf({{"aggregate", {{"rolling_friction", 0.3}}}}).empty());
  EXPECT_TRUE(Names(CheckOf({{"aggregate", {{"shear_rotation", "twist"}}}}),
                    "/test/parameters/aggregate/shear_rotation", "one of [\"project\", \"rotate\"]"));
  EXPECT_TRUE(Names(CheckOf({{"aggregate", {{"shear_rotation", 1}}}}),
                    "/test/parameters/aggregate/shear_rotation", "must be one of"));
  EXPECT_TRUE(CheckOf({{"aggregate", {{"shear_rotation", "rotate"}}}}).empty());
  EXPECT_TRUE(CheckOf({{"aggregate", {{"shear_rotation", "project"}}}}).empty());
  EXPECT_TRUE(Names(CheckOf({{"geogrid", {{"product", "TX190"}}}}),
                    "/test/parameters/geogrid/product", "TX190L"));
}

TEST(CyclicPlateCheck, TwinNeedsTheStabilizedCase) {
  EXPECT_TRUE(Names(CheckOf({{"twin", true}, {"stabilized", false}}), "/test/parameters/twin",
                    "stabilized"));
  EXPECT_TRUE(Names(CheckOf({{"geogrid_inert_while_loading", true}, {"stabilized", false}}),
                    "/test/parameters/geogrid_inert_while_loading", "stabilized"));
}

TEST(CyclicPlateCheck, MassScalingAndBondFailureOptions) {
  EXPECT_TRUE(Names(CheckOf({{"aggregate_loading_inertia_scale", 0.5}}),
                    "/test/parameters/aggregate_loading_inertia_scale", "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"geogrid", {{"bond_moment_contribution", 2.0}}}}),
                    "/test/parameters/geogrid/bond_moment_contribution", "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"geogrid", {{"bond_bending_yield_stress", -1.0}}}}),
                    "/test/parameters/geogrid/bond_bending_yield_stress", "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"compaction_porosity", 0.1}}), "/test/parameters/compaction_porosity",
                    "must be 0"));
  EXPECT_TRUE(Names(CheckOf({{"twin", true}, {"twin_compaction", "equal"}}),
                    "/test/parameters/twin_compaction", "one of [\"same_porosity\", \"same_effort\"]"));
  EXPECT_TRUE(Names(CheckOf({{"plate_inertia_scale", 0.0}}), "/test/parameters/plate_inertia_scale",
                    "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"plate_inertia_scale", 2.0}}), "/test/parameters/plate_inertia_scale",
                    "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"refusal_porosity_change", 0.0}}),
                    "/test/parameters/refusal_porosity_change", "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"refusal_window", 5.0}}), "/test/parameters/refusal_window",
                    "max_compaction_time"));
  EXPECT_TRUE(Names(CheckOf({{"compact_to_refusal", 1}}), "/test/parameters/compact_to_refusal",
                    "true or false"));
  EXPECT_TRUE(Names(CheckOf({{"settled_porosity_target", 0.37}, {"compaction_porosity", 0.37}}),
                    "/test/parameters/settled_porosity_target", "compaction_porosity = 0"));
  EXPECT_TRUE(Names(CheckOf({{"settled_porosity_target", 0.1}}),
                    "/test/parameters/settled_porosity_target", "must be 0 (none) or in"));
  EXPECT_TRUE(Names(CheckOf({{"twin_porosity_tolerance", 0.0}}),
                    "/test/parameters/twin_porosity_tolerance", "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"twin_porosity_tries", 0}}), "/test/parameters/twin_porosity_tries",
                    "must be"));
  EXPECT_TRUE(Names(CheckOf({{"loading_time_step_safety", 1.2}}),
                    "/test/parameters/loading_time_step_safety", "must be in"));
  EXPECT_TRUE(Names(CheckOf({{"loading_time_step_safety", -0.1}}),
                    "/test/parameters/loading_time_step_safety", "must be in"));
  const auto fine = CheckOf({{"aggregate_loading_inertia_scale", 4.0}, {"compaction_porosity", 0.37},
                             {"loading_time_step_safety", 0.5},
                             {"compact_to_refusal", false}, {"refusal_window", 0.1},
                             {"plate_inertia_scale", 0.25}, {"twin_compaction", "same_effort"},
                             {"twin_porosity_tolerance", 1e-3}, {"twin_porosity_tries", 2},
                             {"geogrid", {{"bond_moment_contribution", 1.0},
                                          {"bond_bending_yield_stress", 0.0}}}});
  EXPECT_TRUE(fine.empty()) << All(fine);
}

TEST(CyclicPlateCheck, ParticlesThatCannotFitTheBox) {
  // A box of one period in y (0.104 m) cannot hold a 0.06 m sphere beside its own image.
  const auto issues = CheckOf({{"dmax_over_rib", 0.9}, {"periods_y", 1}, {"plate_diameter", 0.1}});
  EXPECT_TRUE(Names(issues, "/test/parameters/dmax_over_rib", "half the box")) << All(issues);
}

TEST(CyclicPlateCheck, SieveTables) {
  const nlohmann::json sieve = {{"sizes", {0.01, 0.02, 0.03}}, {"percent_passing", {0, 40, 100}}};
  EXPECT_TRUE(CheckOf({{"sieve", sieve}}).empty()) << All(CheckOf({{"sieve", sieve}}));
  EXPECT_TRUE(Names(CheckOf({{"sieve", sieve}, {"size_ratio", 3.0}}), "/test/parameters/size_ratio",
                    "not both"));
  const nlohmann::json unsorted = {{"sizes", {0.02, 0.01}}, {"percent_passing", {0, 100}}};
  const auto issues = CheckOf({{"sieve", unsorted}});
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].pointer.rfind("/test/parameters/sieve/sizes", 0), 0u) << All(issues);
  // 1 mm fines throughout would need millions of particles.
  const nlohmann::json fine = {{"sizes", {0.001, 0.002}}, {"percent_passing", {0, 100}}};
  EXPECT_TRUE(Names(CheckOf({{"sieve", fine}}), "/test/parameters/sieve", "max_particles"))
      << All(CheckOf({{"sieve", fine}}));
}

}  // namespace
}  // namespace interlock
