// Each stored evaluation holds the options its runs used (VirtualTest::ResolvedParameters:
// the test's defaults filled in), in results.h5 and in the journal alike.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "study/protocols/registry.h"
#include "study/runner/study_design.h"
#include "study/virtual_test/interface.h"
#include "tests/support/runner_test_util.h"

namespace interlock {
namespace {

constexpr const char* kSweep = R"({
  "name": "resolved", "kind": "sweep",
  "test": {"name": "analytic", "parameters": {"function": "sphere"}},
  "design": {"variables": [{"name": "x0", "lower": -1.0, "upper": 1.0},
                           {"name": "x1", "lower": 0.0, "upper": 2.0}]},
  "sweep": {"method": "grid", "levels": 2}
})";

TEST(ResolvedOptions, EachStoredEvaluationHoldsTheOptionsItsRunsUsed) {
  const std::string dir = test::TempDir("resolved-options");
  const StudyOutcome outcome = test::RunText(kSweep, dir);
  const StudySpec spec = test::Parse(kSweep);
  const std::unique_ptr<VirtualTest> analytic = MakeVirtualTest("analytic");
  // From results.h5 alone and from the journal beside it.
  for (const bool journal : {true, false}) {
    SCOPED_TRACE(journal ? "journal" : "results.h5");
    if (!journal) std::filesystem::remove(dir + "/results.journal");
    const auto store = ResultStore::OpenReadOnly(outcome.store_path);
    ASSERT_EQ(store->evaluations().size(), 4u);
    for (const EvaluationRecord& e : store->evaluations()) {
      ASSERT_FALSE(e.resolved_parameters.empty()) << e.index;
      const nlohmann::json resolved = nlohmann::json::parse(e.resolved_parameters);
      EXPECT_EQ(resolved, analytic->ResolvedParameters(ParametersAt(spec, e.point)));
      if (analytic->option_set()) {
        // The defaults the config left out, filled in by the test's declaration.
        EXPECT_EQ(resolved.at("noise_std"), 0.0);
        EXPECT_EQ(resolved.at("delay_s"), 0.0);
      }
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
