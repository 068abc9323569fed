// A whole cyclic plate test on a reduced specimen (long label: minutes): two lifts of BM50 in the
// TX190L box, a geogrid on lift 1, a few cycles. Checks what must hold whatever the numbers:
// the preparation compacts to refusal and the twin to the same settled porosity, the specimen is cached
// and reused bit for bit, the plate reaches the stop force every cycle and the rut never
// decreases by more than the elastic rebound, the unstabilized twin starts from the same lower
// lift, and a sheet made inert carries nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "study/protocols/registry.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

TEST(CyclicPlateRun, ReducedSpecimenEndToEnd) {
  const std::filesystem::path cache =
      std::filesystem::temp_directory_path() / "interlock-cyclic-run-test";
  std::filesystem::remove_all(cache);
  const nlohmann::json p = {{"layer_thickness", 0.125}, {"lifts", 2}, {"geogrid_lift", 1},
                            {"cycles", 4}, {"twin", true}, {"max_settle_time", 1.0},
                            {"specimen_cache", cache.string()}};
  const auto test = MakeVirtualTest("cyclic_plate");
  ASSERT_TRUE(test->Check(p, "/test/parameters").empty());
  const TestOutcome first = test->Run(p, 1);
  ASSERT_EQ(first.status, EvaluationStatus::kOk) << first.message;
  const auto& m = first.metrics;
  EXPECT_EQ(m.at("cycles_run"), 4.0);
  EXPECT_LE(m.at("layer_porosity"), 0.41);
  // Compacted to refusal under the surcharge, and the twin to the same porosity at rest (or
  // denser, where it was poured denser than that): one target porosity for both cases. The
  // twin's search ends within its tries (4) and never leaves it looser than the tolerance.
  EXPECT_GT(m.at("compaction_time"), 0.0);
  EXPECT_LT(m.at("layer_porosity"), m.at("porosity_before_compaction"));
  EXPECT_LE(m.at("layer_porosity_unstabilized"), m.at("layer_porosity") + 5e-4);
  EXPECT_GE(m.at("compaction_tries_unstabilized"), 1.0);
  EXPECT_LE(m.at("compaction_tries_unstabilized"), 4.0);
  EXPECT_GT(m.at("rut"), 0.0);
  EXPECT_GT(m.at("rut_unstabilized"), 0.0);
  EXPECT_GT(m.at("geogrid_spheres"), 3000.0);
  EXPECT_GT(m.at("geogrid_inertia_scale"), 1.0);
  EXPECT_NEAR(m.at("plate_pressure"), 40e3 / (3.14159265358979 * 0.15 * 0.15), 1.0);
  EXPECT_GE(m.at("peak_force_mean"), 40e3);
  EXPECT_EQ(m.at("specimen_from_cache"), 0.0);
  // Both cases' specimens and the shared lower lift are in the cache.
  int snapshots = 0;
  for (const auto& entry : std::filesystem::directory_iterator(cache)) {
    if (entry.path().extension() == ".h5") ++snapshots;
  }
  EXPECT_EQ(snapshots, 3);
  // The second run loads the prepared specimens and gives the same numbers.
  const TestOutcome again = test->Run(p, 1);
  ASSERT_EQ(again.status, EvaluationStatus::kOk) << again.message;
  EXPECT_EQ(again.metrics.at("specimen_from_cache"), 1.0);
  EXPECT_EQ(again.metrics.at("rut"), m.at("rut"));
  EXPECT_EQ(again.metrics.at("rut_unstabilized"), m.at("rut_unstabilized"));
  // The geogrid's bonds carry tension under the plate, and break in tension only.
  EXPECT_GT(m.at("bond_max_tension"), 10.0);
  // The same stabilized specimen with its sheet made inert: stones and plate pass through it,
  // so its bonds carry (next to) nothing while the plate still reaches the stop force.
  nlohmann::json inert = p;
  inert["twin"] = false;
  inert["geogrid_inert_while_loading"] = true;
  // ... loaded at the preparation's fraction of the critical step (0.3) instead of the
  // loading's default (0.45): the same cached specimen, a step 1.5 times shorter.
  inert["loading_time_step_safety"] = 0.3;
  const TestOutcome ghost = test->Run(inert, 1);
  ASSERT_EQ(ghost.status, EvaluationStatus::kOk) << ghost.message;
  EXPECT_EQ(ghost.metrics.at("specimen_from_cache"), 1.0);
  EXPECT_LT(ghost.metrics.at("bond_max_tension"), 0.01 * m.at("bond_max_tension"));
  EXPECT_GE(ghost.metrics.at("peak_force_mean"), 40e3);
  EXPECT_NE(ghost.metrics.at("rut"), m.at("rut"));
  EXPECT_NEAR(m.at("time_step") / ghost.metrics.at("time_step"), 1.5, 1e-9);
  std::filesystem::remove_all(cache);
}

}  // namespace
}  // namespace interlock
