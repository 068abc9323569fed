// The single-rib tensile virtual test (study/protocols/rib_tensile/rib_tensile.h) and the rib
// calibration studies (configs/calibrate-*.json) run for real: DEM, NLopt and the HDF5 store.
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/lab/geogrid/micromechanics.h"
#include "study/lab/geogrid/product_table.h"
#include "study/runner/study_runner.h"
#include "study/protocols/rib_tensile/rib_tensile.h"

namespace interlock {
namespace {

TestOutcome RunRib(const nlohmann::json& parameters) {
  RibTensileTest test;
  EXPECT_TRUE(test.Check(parameters, "/test/parameters").empty()) << parameters.dump();
  return test.Run(parameters, 1);
}

TEST(RibTensile, StiffnessIsTheBondChainInSeries) {
  // n + 1 bonds of axial stiffness k̄n·Ā in series (the contacts open in tension).
  const geogrid::GeogridProduct& p = geogrid::FindProduct("TX190L");
  const double kn = 1.0e12;
  const TestOutcome out = RunRib({{"product", "TX190L"}, {"bond_normal_stiffness", kn}});
  ASSERT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  const double r = p.radius_multiplier * p.sphere_radius;
  const double expected = kn * std::numbers::pi * r * r / (p.spheres_per_rib + 1);
  EXPECT_NEAR(out.metrics.at("stiffness"), expected, 5e-3 * expected);
  EXPECT_LT(out.metrics.at("force_spread"), 0.01);  // quasi-static: every bond carries the load
  ASSERT_EQ(out.series.size(), 1u);
  EXPECT_GT(out.series[0].x.size(), 100u);
}

TEST(RibTensile, DefaultEstimateGivesTheProductStiffnessForAnyRadiusMultiplier) {
  // Thesis §4.4.4: λ changes the bond radius, and the derived k̄n falls as 1/λ², so the
  // tensile behaviour stays the same.
  for (const char* product : {"TX130S", "TX140", "TX190L"}) {
    for (double lambda : {1.14, 3.0}) {
      const TestOutcome out = RunRib({{"product", product}, {"radius_multiplier", lambda}});
      ASSERT_EQ(out.status, EvaluationStatus::kOk) << out.message;
      const double target = geogrid::FindProduct(product).target_stiffness;
      EXPECT_NEAR(out.metrics.at("stiffness"), target, 5e-3 * target) << product << " " << lambda;
    }
  }
}

TEST(RibTensile, RibBreaksAtItsMeasuredStrength) {
  const geogrid::GeogridProduct& p = geogrid::FindProduct("TX190L");
  const TestOutcome out = RunRib({{"product", "TX190L"}, {"to_failure", true}});
  ASSERT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  EXPECT_GE(out.metrics.at("broken_bonds"), 1.0);
  EXPECT_NEAR(out.metrics.at("peak_force"), p.rib_tensile_strength, 0.01 * p.rib_tensile_strength);
}

TEST(RibTensile, BadParametersNameThePointerAndTheRule) {
  RibTensileTest test;
  auto issues_for = [&](const nlohmann::json& p) { return test.Check(p, "/test/parameters"); };
  auto first = [&](const nlohmann::json& p) {
    const auto issues = issues_for(p);
    return issues.empty() ? ConfigIssue{} : issues.front();
  };
  EXPECT_EQ(first({{"product", "TX190"}}).pointer, "/test/parameters/product");
  EXPECT_NE(first({{"product", "TX190"}}).rule.find("TX190L"), std::string::npos);
  EXPECT_EQ(first({{"spheres_per_rib", 1}}).pointer, "/test/parameters/spheres_per_rib");
  EXPECT_EQ(first({{"radius_multiplier", 0.0}}).pointer, "/test/parameters/radius_multiplier");
  EXPECT_EQ(first({{"bond_tensile_strength", -5.0}}).pointer,
            "/test/parameters/bond_tensile_strength");
  EXPECT_EQ(first({{"max_strain", 0.001}}).pointer, "/test/parameters/max_strain");
  EXPECT_EQ(first({{"pull_speed", 0.1}}).pointer, "/test/parameters/pull_speed");
  EXPECT_NE(first({{"pull_speed", 0.1}}).rule.find("pull_velocity"), std::string::npos);
  EXPECT_TRUE(issues_for({{"product", "TX140"}, {"spheres_per_rib", 40}}).empty());
}

StudyOutcome RunConfig(const std::string& file, const std::string& out_dir,
                       const std::function<void(nlohmann::json&)>& edit = {}) {
  LoadedConfig loaded = LoadConfigFile(std::string(INTERLOCK_SOURCE_DIR) + "/configs/" + file);
  if (edit) edit(loaded.document);
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(loaded.document, issues);
  EXPECT_TRUE(issues.empty());
  RunnerOptions options;
  options.out_dir = out_dir;
  options.mode = OpenMode::kForce;
  options.quiet = true;
  return RunStudy(spec, loaded.document.dump(), options);
}

TEST(RibTensileTest, AnInvalidValueIsAFailedRunNotTheDefault) {
  // Before: a sweep over radius_multiplier from -3 ran λ = -3 as the default 1.14, "ok".
  const TestOutcome out = RibTensileTest().Run({{"radius_multiplier", -3}}, 1);
  EXPECT_EQ(out.status, EvaluationStatus::kFailed);
  EXPECT_EQ(out.message.rfind(kBadInputPrefix, 0), 0u) << out.message;
  EXPECT_NE(out.message.find("/test/parameters/radius_multiplier = -3: must be in (0, 1000]"),
            std::string::npos)
      << out.message;
  EXPECT_TRUE(out.metrics.empty());
  // What check refuses beyond single values, the run refuses too.
  const TestOutcome short_pull = RibTensileTest().Run({{"max_strain", 0.001}}, 1);
  EXPECT_EQ(short_pull.status, EvaluationStatus::kFailed);
  EXPECT_NE(short_pull.message.find("must be at least stiffness_strain"), std::string::npos)
      << short_pull.message;
}

TEST(RibTensileTest, ResolvedParametersFillTheComputedDefaults) {
  const RibTensileTest test;
  const nlohmann::json r = test.ResolvedParameters({{"product", "TX140"}});
  const geogrid::GeogridProduct& tx140 = geogrid::FindProduct("TX140");
  EXPECT_EQ(r.at("gauge_length"), tx140.rib_length);
  EXPECT_EQ(r.at("max_strain"), 0.006);
  EXPECT_EQ(r.at("radius_multiplier"), tx140.radius_multiplier);
  EXPECT_EQ(r.at("pull_velocity"), 0.05);
  EXPECT_EQ(test.ResolvedParameters({{"to_failure", true}}).at("max_strain"), 0.5);
  EXPECT_TRUE(test.Check(r, "/test/parameters").empty()) << r.dump();
  ASSERT_NE(test.option_set(), nullptr);
  EXPECT_EQ(test.option_set()->Find("/bond_tensile_strength")->unit, "Pa");
  EXPECT_EQ(test.MetricInfos().size(), test.Metrics().size());
  EXPECT_EQ(test.MetricInfos().front().unit, "N/m");
}

TEST(RibCalibration, ShippedConfigsMeetTheirTargetsWithinThirtyEvaluations) {
  const std::string dir = testing::TempDir() + "/rib-calibration";
  for (const auto& [file, target] : std::vector<std::pair<std::string, double>>{
           {"calibrate-tx130s.json", 189e3}, {"calibrate-tx140.json", 194e3},
           {"calibrate-tx190l.json", 451e3}}) {
    const StudyOutcome out = RunConfig(file, dir + "/" + file);
    EXPECT_TRUE(out.target_met) << file << ": " << out.termination;
    EXPECT_NEAR(out.best_value, target, 0.01 * target) << file;
    EXPECT_LE(out.evaluations, 30) << file;
    EXPECT_TRUE(std::filesystem::exists(out.store_path));
  }
}

TEST(RibCalibration, UnreachableTargetIsReportedNotMet) {
  const StudyOutcome out =
      RunConfig("calibrate-tx190l.json", testing::TempDir() + "/rib-unreachable",
                [](nlohmann::json& d) {
                  d["calibrate"]["target"] = 5.0e7;
                  d["search"]["maxeval"] = 8;
                });
  EXPECT_FALSE(out.target_met);
  EXPECT_NE(out.termination.find("NOT met"), std::string::npos) << out.termination;
  EXPECT_LE(out.evaluations, 8);
}

}  // namespace
}  // namespace interlock
