// What the cyclic_plate test knows before it runs: the particle counts a gradation will need
// (the particle budget of an optimization is a constraint on them), the Giroud & Han ruts, and
// the metrics its parameters rule out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "study/lab/design_methods/giroud_han.h"
#include "study/lab/gradation/binary_mixture.h"
#include "engine/world.h"
#include "study/protocols/registry.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

TEST(CyclicPlateEstimate, ParticleCountsAreThePreparationsCounts) {
  const auto test = MakeVirtualTest("cyclic_plate");
  const nlohmann::json p = {{"dmax_over_rib", 0.5}, {"size_ratio", 2.1}, {"fines_mass_fraction", 0.4}};
  const std::map<std::string, double> e = test->Estimate(p);
  // The thesis's BM50 in the 6 x 3 TX190L box (0.36 x 0.312 m), 250 mm, porosity 0.40.
  gradation::BinaryMixtureSpec mix;
  mix.rib_length = 0.060;
  mix.dmax_over_rib = 0.5;
  mix.size_ratio = 2.1;
  mix.fines_mass_fraction = 0.4;
  gradation::LayerBox box;
  box.length_x = 0.36;
  box.length_y = 3 * 0.060 * std::sqrt(3.0);  // three periods of the TX190L lattice
  box.thickness = 0.25;
  const gradation::ParticleCounts c = gradation::BinaryMixtureCounts(mix, box, 0.40);
  EXPECT_EQ(e.at("estimated_coarse"), static_cast<double>(c.coarse));
  EXPECT_EQ(e.at("estimated_fines"), static_cast<double>(c.fine));
  EXPECT_EQ(e.at("estimated_particles"), e.at("estimated_coarse") + e.at("estimated_fines"));
  // Finer gradations need many more spheres: the budget bites where it should.
  const std::map<std::string, double> fine =
      test->Estimate({{"dmax_over_rib", 0.3}, {"size_ratio", 7.0}, {"fines_mass_fraction", 0.6}});
  EXPECT_GT(fine.at("estimated_fines"), 100.0 * e.at("estimated_fines"));
  for (const std::string& name : test->Estimates()) EXPECT_TRUE(e.count(name)) << name;
}

// The estimated step is the engine's own step for the specimen's smallest sphere (a world
// holding one fine and one coarse sphere of the aggregate), and the cost follows N / Dmin^1.5.
TEST(CyclicPlateEstimate, TimeStepIsTheEnginesStepForTheFines) {
  const auto test = MakeVirtualTest("cyclic_plate");
  const nlohmann::json bm50 = {{"dmax_over_rib", 0.5}, {"size_ratio", 2.1}, {"fines_mass_fraction", 0.4}};
  const std::map<std::string, double> e = test->Estimate(bm50);
  WorldOptions options;
  options.time_step_safety = 0.3;  // the specimen's default time_step_safety
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {1.0, 1.0, 1.0};
  World world(options, d);
  Material stone;
  stone.density = 2650.0;
  stone.contact.normal_stiffness = 2.0e7;
  stone.contact.shear_stiffness = 1.0e7;
  stone.contact.friction = 0.7;
  world.AddMaterial(stone);
  SphereSpec fine;
  fine.position = {0.2, 0.5, 0.5};
  fine.radius = 0.5 * 0.030 / 2.1;
  world.AddSphere(fine);
  SphereSpec coarse;
  coarse.position = {0.7, 0.5, 0.5};
  coarse.radius = 0.015;
  world.AddSphere(coarse);
  world.Prepare();
  EXPECT_NEAR(e.at("estimated_time_step"), world.time_step(), 1e-12 * world.time_step());
  EXPECT_DOUBLE_EQ(e.at("estimated_cost"), e.at("estimated_particles") / e.at("estimated_time_step"));

  // Halving the fines' diameter shrinks the step by 2^1.5 and multiplies the fines by 8, so the
  // cost grows by more than the step alone.
  const std::map<std::string, double> finer =
      test->Estimate({{"dmax_over_rib", 0.5}, {"size_ratio", 4.2}, {"fines_mass_fraction", 0.4}});
  EXPECT_NEAR(e.at("estimated_time_step") / finer.at("estimated_time_step"), std::pow(2.0, 1.5), 1e-9);
  EXPECT_GT(finer.at("estimated_cost"), 2.0 * std::pow(2.0, 1.5) * e.at("estimated_cost"));
  // A sieve gradation's step is set by where its curve starts (the largest size at 0 %).
  const std::map<std::string, double> sieve = test->Estimate(
      {{"sieve", {{"sizes", {0.005, 0.010, 0.020}}, {"percent_passing", {0.0, 40.0, 100.0}}}}});
  const std::map<std::string, double> sieve_coarser = test->Estimate(
      {{"sieve", {{"sizes", {0.010, 0.020}}, {"percent_passing", {0.0, 100.0}}}}});
  EXPECT_NEAR(sieve_coarser.at("estimated_time_step") / sieve.at("estimated_time_step"),
              std::pow(2.0, 1.5), 1e-9);
}

TEST(CyclicPlateEstimate, GiroudHanFiguresFollowTheLayerAndTheLoad) {
  const auto test = MakeVirtualTest("cyclic_plate");
  const std::map<std::string, double> e = test->Estimate({{"cycles", 30}, {"extrapolate_to", 500}});
  design_methods::GiroudHanInput in;
  in.load = 40e3;
  in.contact_radius = 0.15;
  in.passes = 30;
  EXPECT_NEAR(e.at("giroud_han_rut_unstabilized"),
              design_methods::PredictedRut(design_methods::Unreinforced(in), 0.25), 1e-15);
  EXPECT_NEAR(e.at("giroud_han_rut"),
              design_methods::PredictedRut(design_methods::WithGeogrid(in, 0.32), 0.25), 1e-15);
  EXPECT_GT(e.at("giroud_han_rut_extrapolated"), e.at("giroud_han_rut"));
  const std::map<std::string, double> bare = test->Estimate({{"stabilized", false}});
  EXPECT_EQ(bare.at("giroud_han_rut"), bare.at("giroud_han_rut_unstabilized"));
}

TEST(CyclicPlateEstimate, TwinMetricsNeedTheTwin) {
  const auto test = MakeVirtualTest("cyclic_plate");
  EXPECT_NE(test->MetricUnavailable(nlohmann::json::object(), "geogrid_benefit").find("twin: true"),
            std::string::npos);
  EXPECT_EQ(test->MetricUnavailable({{"twin", true}}, "geogrid_benefit"), "");
  EXPECT_NE(test->MetricUnavailable({{"stabilized", false}}, "rut_unstabilized").find("stabilized: false"),
            std::string::npos);
  EXPECT_NE(test->MetricUnavailable({{"stabilized", false}}, "bond_max_tension"), "");
  EXPECT_EQ(test->MetricUnavailable({{"stabilized", false}}, "rut"), "");
}

// The rut-curve figures that need cycles a study does not run are refused at check time, not
// missing from every evaluation.
TEST(CyclicPlateEstimate, RutCurveFiguresNeedEnoughCycles) {
  const auto test = MakeVirtualTest("cyclic_plate");
  EXPECT_NE(test->MetricUnavailable({{"cycles", 99}}, "rut_cycle_100").find("cycles >= 100"),
            std::string::npos);
  EXPECT_EQ(test->MetricUnavailable({{"cycles", 100}}, "rut_cycle_100"), "");
  EXPECT_NE(test->MetricUnavailable({{"cycles", 30}, {"twin", true}}, "rut_unstabilized_cycle_100"),
            "");
  EXPECT_NE(test->MetricUnavailable({{"cycles", 4}}, "shakedown_range").find("cycles >= 5"),
            std::string::npos);
  EXPECT_EQ(test->MetricUnavailable({{"cycles", 5}}, "shakedown_range"), "");
  EXPECT_NE(test->MetricUnavailable({{"cycles", 1}}, "rut_slope_late"), "");
  EXPECT_EQ(test->MetricUnavailable({{"cycles", 5}}, "rut_slope_late"), "");
  EXPECT_EQ(test->MetricUnavailable({{"cycles", 1}}, "rut_cycle_1"), "");
  EXPECT_EQ(test->MetricUnavailable({{"cycles", 1}}, "resilient_rebound"), "");
  // The twin's figures need the twin.
  EXPECT_NE(test->MetricUnavailable({{"cycles", 5}}, "shakedown_range_unstabilized")
                .find("twin: true"),
            std::string::npos);
  EXPECT_NE(test->MetricUnavailable({{"cycles", 5}}, "resilient_rebound_unstabilized"), "");
  EXPECT_EQ(test->MetricUnavailable({{"cycles", 5}, {"twin", true}},
                                    "resilient_rebound_unstabilized"),
            "");
  const std::vector<std::string> metrics = test->Metrics();
  for (const char* m : {"rut_cycle_1", "rut_cycle_100", "rut_slope_late", "resilient_rebound",
                        "shakedown_range", "rut_unstabilized_slope_late",
                        "shakedown_range_unstabilized"}) {
    EXPECT_NE(std::find(metrics.begin(), metrics.end(), m), metrics.end()) << m;
  }
}

}  // namespace
}  // namespace interlock
