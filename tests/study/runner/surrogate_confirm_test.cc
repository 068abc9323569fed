// The confirmation stage of a gp_ei study confirms the designs the surrogate's posterior mean
// rates best, not the lowest observed values (under noise mostly the luckiest draws), and the
// study's best is the confirmed one; and a study's search replays from its store alone.
#include <gtest/gtest.h>

#include <memory>

#include "study/protocols/registry.h"
#include "study/runner/surrogate_stage.h"
#include "study/store/result_store.h"
#include "tests/support/runner_test_util.h"

namespace interlock {
namespace {

using test::Parse;
using test::RunText;
using test::TempDir;

// A sphere over [-2, 2]^2 with noise of 0.5 (a tenth of the objective's range over the box is
// about 0.8): many draws near the minimum differ by their noise alone. The confirmation runs
// the best design again, noise-free, so its record names the design it took.
constexpr const char* kNoisyConfirmed = R"({
  "name": "gp-confirm", "kind": "optimize",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "noise_std": 0.5}},
  "design": {"variables": [{"name": "x0", "lower": -2.0, "upper": 2.0},
                           {"name": "x1", "lower": -2.0, "upper": 2.0}]},
  "search": {"algorithm": "gp_ei", "maxeval": 20, "batch": 2, "seed": 5},
  "objective": {"metric": "value", "sense": "minimize"},
  "replicates": {"count": 1, "base_seed": 3, "common_random_numbers": false},
  "confirm": {"best": 1, "replicates": 2, "parameters": {"noise_std": 0.0}}
})";

SurrogateReplay Replay(const StudySpec& spec, const ResultStore& store) {
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  const PrerunConstraints prerun(spec, *test);
  return ReplaySurrogateSearch(spec, prerun, store);
}

TEST(SurrogateConfirm, ConfirmsThePosteriorMeanDesignNotTheLowestDraw) {
  const std::string dir = TempDir("gp-confirm");
  const StudyOutcome out = RunText(kNoisyConfirmed, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  const StudySpec spec = Parse(kNoisyConfirmed);
  const SurrogateReplay replay = Replay(spec, *store);
  const std::vector<std::int64_t> ranked = RankByPosteriorMean(replay, *store);
  ASSERT_FALSE(ranked.empty());
  const EvaluationRecord& by_model = store->evaluations().at(static_cast<std::size_t>(ranked[0]));
  const EvaluationRecord* lowest = nullptr;  // the lowest screened draw
  const EvaluationRecord* confirmed = nullptr;
  for (const EvaluationRecord& r : store->evaluations()) {
    if (r.phase == "confirm") confirmed = &r;
    if (IsConfirmationPhase(r.phase) || r.status != EvaluationStatus::kOk) continue;
    if (!lowest || r.objective < lowest->objective) lowest = &r;
  }
  ASSERT_NE(confirmed, nullptr);
  ASSERT_NE(lowest, nullptr);
  // The test discriminates only where the two rankings disagree; with this seed they do.
  ASSERT_NE(by_model.point, lowest->point) << out.termination;
  EXPECT_EQ(confirmed->point, by_model.point) << out.termination;
  // The study's best is the confirmed design, in the outcome and in the store.
  EXPECT_EQ(out.best_index, confirmed->index);
  EXPECT_EQ(store->best_index(), confirmed->index);
}

// The replay from the store tells the search every screening evaluation in the order the study
// ran them, and its model's recommendation is the design the study named best (before the
// confirmation, the search's termination line names it).
TEST(SurrogateConfirm, TheSearchReplaysFromTheStore) {
  const std::string dir = TempDir("gp-replay");
  const StudyOutcome out = RunText(kNoisyConfirmed, dir);
  const auto store = ResultStore::OpenReadOnly(out.store_path);
  const StudySpec spec = Parse(kNoisyConfirmed);
  const SurrogateReplay replay = Replay(spec, *store);
  EXPECT_TRUE(replay.complete);
  EXPECT_EQ(replay.search.evaluations(), 20);
  ASSERT_EQ(replay.indices.size(), 20u);
  for (std::size_t k = 0; k < replay.indices.size(); ++k) {
    EXPECT_EQ(replay.indices[k], static_cast<std::int64_t>(k));  // stored in the order they ran
  }
  const std::int64_t best = RankByPosteriorMean(replay, *store).at(0);
  EXPECT_NE(out.termination.find("evaluation " + std::to_string(best) + " (predicted"),
            std::string::npos)
      << out.termination;
}

}  // namespace
}  // namespace interlock
