// The short-against-long ranking check (report/fidelity.md): Spearman's correlation with ties,
// and a store of designs whose early ruts rank them in reverse of their final ruts while the
// power law of their first cycles ranks them right.
#include "reports/fidelity_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "app/study_report.h"  // WriteReportTables of a store
#include "tests/reports/report_store_util.h"

namespace interlock {
namespace {

TEST(FidelityCheck, SpearmanCorrelationWithTies) {
  EXPECT_DOUBLE_EQ(SpearmanCorrelation({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(SpearmanCorrelation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // x ranks 1, 2.5, 2.5, 4 against 1, 2, 3, 4: ρ = 4.5 / √(4.5 · 5).
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(22.5), 1e-12);
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1, 2}, {1, 2})));        // too few
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1, 1, 1}, {1, 2, 3})));  // constant
}

// A design whose replicates follow rut = a·N^b [mm] over 40 cycles.
EvaluationRecord Design(double a, double b, int cycles = 40) {
  EvaluationRecord r;
  r.phase = "design";
  for (int seed : {1, 2}) {
    ReplicateResult rep;
    rep.seed = seed;
    TimeSeries s;
    s.name = "rut_vs_cycle";
    for (int n = 1; n <= cycles; ++n) {
      s.x.push_back(n);
      s.y.push_back(1e-3 * a * std::pow(n, b) * (seed == 1 ? 0.99 : 1.01));
    }
    rep.series.push_back(s);
    rep.metrics = {{"rut", s.y.back()}};
    rep.value = s.y.back();
    r.replicates.push_back(rep);
  }
  SummarizeReplicates(r);
  return r;
}

TEST(FidelityCheck, EarlyRutsRankedInReverseWhileTheirPowerLawRanksRight) {
  // After 3 cycles C < A < B < D; after 40, D < B < A < C (2.2, 2.5, 3.0, 4.2 mm).
  std::vector<EvaluationRecord> designs;
  designs.push_back(Design(1.0, 0.30));   // A
  designs.push_back(Design(1.2, 0.20));   // B
  designs.push_back(Design(0.8, 0.45));   // C
  designs.push_back(Design(1.5, 0.10));   // D
  designs.push_back(Design(1.0, 0.30, 10));  // a shorter run: not compared
  const std::string dir = StoreWith("fidelity", R"({"name": "fidelity", "kind": "sweep",
      "test": {"name": "cyclic_plate", "parameters": {}},
      "design": {"variables": [{"name": "size_ratio", "lower": 1.5, "upper": 3}]},
      "sweep": {"method": "grid"}})", std::move(designs));
  const auto store = ResultStore::OpenReadOnly(dir);
  const FidelityCheck check = CheckFidelity(*store);
  EXPECT_EQ(check.last_cycle, 40);
  ASSERT_EQ(check.evaluations.size(), 4u);
  ASSERT_FALSE(check.rankings.empty());
  const FidelityRanking& k3 = check.rankings.front();
  EXPECT_EQ(k3.cycles, 3);
  EXPECT_NEAR(k3.spearman_rut, -1.0, 1e-12);
  EXPECT_FALSE(k3.same_best_rut);
  EXPECT_NEAR(k3.spearman_extrapolated, 1.0, 1e-12);
  EXPECT_TRUE(k3.same_best_extrapolated);
  EXPECT_EQ(check.rankings.back().cycles, 30);
  WriteReportTables(*store, dir + "/report");
  const std::string md = dir + "/report/fidelity.md";
  ASSERT_TRUE(std::filesystem::exists(md));
  EXPECT_TRUE(Contains(md, "| 3 | -1.00 | no | 1.00 | yes |"));
  EXPECT_TRUE(Contains(md, "(evaluations 0, 1, 2, 3)"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
