// The cyclic plate test on typed options (cyclic_plate_options.h): Run() refuses an invalid
// value instead of running the default, the computed defaults are what the store records, and
// every metric has its unit.
#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "study/protocols/cyclic_plate/cyclic_plate_options.h"
#include "study/protocols/registry.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

// Each of these was once replaced by its default in Run() (it read without an issue list) and
// ran for hours as a valid point; now the run is refused at once, naming the value.
TEST(CyclicPlateOptions, RunRefusesAnInvalidValueInsteadOfRunningTheDefault) {
  const auto test = MakeVirtualTest("cyclic_plate");
  for (const auto& [p, pointer] :
       {std::pair{nlohmann::json{{"layer_thickness", -1}}, "/test/parameters/layer_thickness"},
        std::pair{nlohmann::json{{"twin_compaction", "abc"}}, "/test/parameters/twin_compaction"},
        std::pair{nlohmann::json{{"aggregate", {{"shear_rotation", "twist"}}}},
                  "/test/parameters/aggregate/shear_rotation"},
        std::pair{nlohmann::json{{"geogrid_lift", 4}}, "/test/parameters/geogrid_lift"},
        std::pair{nlohmann::json{{"frame_cycles", {1.5}}}, "/test/parameters/frame_cycles/0"}}) {
    const TestOutcome out = test->Run(p, 1);
    EXPECT_EQ(out.status, EvaluationStatus::kFailed) << p.dump();
    EXPECT_TRUE(StartsWith(out.message, kBadInputPrefix)) << out.message;
    EXPECT_NE(out.message.find(pointer), std::string::npos) << out.message;
    EXPECT_TRUE(out.metrics.empty()) << p.dump();
  }
}

TEST(CyclicPlateOptions, ResolvedParametersHoldTheComputedDefaults) {
  const auto test = MakeVirtualTest("cyclic_plate");
  const nlohmann::json defaults = test->ResolvedParameters(nlohmann::json::object());
  EXPECT_EQ(defaults.at("seating_force").get<double>(), 0.05 * 4e4);
  const nlohmann::json light = test->ResolvedParameters({{"stop_force", 2e4}});
  EXPECT_EQ(light.at("seating_force").get<double>(), 0.05 * 2e4);
  // Given, it is kept (0: the plate is lifted free).
  EXPECT_EQ(test->ResolvedParameters({{"seating_force", 0}}).at("seating_force"), 0.0);
  // Dmax = 0.5 × the TX190L's 60 mm rib; ks = kn / 2.
  EXPECT_DOUBLE_EQ(defaults.at("first_drop_height").get<double>(), 0.030);
  EXPECT_DOUBLE_EQ(
      test->ResolvedParameters({{"dmax_over_rib", 0.7}}).at("first_drop_height").get<double>(),
      0.042);
  EXPECT_EQ(defaults.at("aggregate").at("shear_stiffness").get<double>(), 1e7);
  EXPECT_EQ(test->ResolvedParameters({{"aggregate", {{"normal_stiffness", 3e7}}}})
                .at("aggregate")
                .at("shear_stiffness")
                .get<double>(),
            1.5e7);
  // Every default is there, and what the store records reads back as the same options.
  EXPECT_EQ(defaults.at("fines_mass_fraction").get<double>(), 0.4);
  EXPECT_TRUE(test->Check(defaults, "/test/parameters").empty());
  EXPECT_EQ(test->ResolvedParameters(defaults), defaults);
}

TEST(CyclicPlateOptions, ThePiecesCarryTheOptions) {
  CyclicPlateOptions o;
  ASSERT_TRUE(CyclicPlateOptionSet().Read({{"stop_force", 2e4}, {"lifts", 3}}, "/p", &o, nullptr));
  // Unresolved, the pieces compute the same defaults Resolve() fills.
  const cyclic::PlateTestOptions plate = PlateTestOptionsOf(o);
  EXPECT_EQ(plate.seating_force, 0.05 * 2e4);
  EXPECT_EQ(plate.local_damping, 0.7);
  EXPECT_EQ(SpecimenSpecOf(o).lifts, 3);
  EXPECT_EQ(GiroudHanInputOf(o).load, 2e4);
  ResolveCyclicPlateOptions(o);
  EXPECT_EQ(PlateTestOptionsOf(o).seating_force, plate.seating_force);
  EXPECT_EQ(PlateTestOptionsOf(o).first_drop_height, plate.first_drop_height);
}

TEST(CyclicPlateOptions, EveryMetricHasItsUnitAndTheDeclarationIsPublished) {
  const auto test = MakeVirtualTest("cyclic_plate");
  ASSERT_NE(test->option_set(), nullptr);
  const std::set<std::string> with_units = {"m", "N", "Pa", "s", "1", "", "m/cycle"};
  std::set<std::string> names;
  for (const MetricInfo& m : test->MetricInfos()) {
    names.insert(m.name);
    EXPECT_TRUE(with_units.count(m.unit)) << m.name << " [" << m.unit << "]";
    EXPECT_FALSE(m.description.empty()) << m.name;
  }
  EXPECT_EQ(names.size(), test->Metrics().size());
  const auto unit = [&](const std::string& name) {
    for (const MetricInfo& m : test->MetricInfos()) {
      if (m.name == name) return m.unit;
    }
    return std::string("?");
  };
  EXPECT_EQ(unit("rut"), "m");
  EXPECT_EQ(unit("plate_pressure"), "Pa");
  EXPECT_EQ(unit("peak_force_mean"), "N");
  EXPECT_EQ(unit("geogrid_benefit"), "1");
  // A few declared options with their units and computed defaults, as `describe` prints them.
  const OptionInfo* seating = test->option_set()->Find("/seating_force");
  ASSERT_NE(seating, nullptr);
  EXPECT_EQ(seating->unit, "N");
  EXPECT_EQ(seating->default_rule, "5 % of stop_force");
  const OptionInfo* ks = test->option_set()->Find("/aggregate/shear_stiffness");
  ASSERT_NE(ks, nullptr);
  EXPECT_EQ(ks->default_rule, "normal_stiffness / 2");
}

// Two studies keep their prepared specimens in their own directories and may log or not: the
// same run either way, so the evaluation cache's key (WithoutNonResultOptions) leaves those
// options out, and keeps every option that changes a figure or asks for output (frames).
TEST(CyclicPlateOptions, TheCacheKeyLeavesOutWhereFilesGoButNotWhatChangesTheRun) {
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest("cyclic_plate");
  ASSERT_NE(test, nullptr);
  const nlohmann::json a = test->ResolvedParameters(
      {{"specimen_cache", "/tmp/study-a/specimens"}, {"log_progress", true}, {"cycles", 30}});
  const nlohmann::json b = test->ResolvedParameters(
      {{"specimen_cache", "/tmp/study-b/specimens"}, {"cycles", 30}});
  ASSERT_NE(a, b);
  const OptionSetBase& declared = *test->option_set();
  EXPECT_EQ(declared.WithoutNonResultOptions(a), declared.WithoutNonResultOptions(b));
  EXPECT_FALSE(declared.WithoutNonResultOptions(a).contains("specimen_cache"));
  EXPECT_TRUE(declared.WithoutNonResultOptions(a).contains("frame_cycles"));
  EXPECT_TRUE(declared.WithoutNonResultOptions(a).contains("geogrid"));
  const nlohmann::json c = test->ResolvedParameters({{"cycles", 31}});
  EXPECT_NE(declared.WithoutNonResultOptions(c), declared.WithoutNonResultOptions(b));
}

}  // namespace
}  // namespace interlock
