// report/summary.md: the study's provenance, its best point, and the evaluations that failed
// with the reason each gave (a failed study must say why, not only that nothing succeeded).
#include <gtest/gtest.h>

#include <filesystem>

#include "app/study_report.h"  // WriteReportTables of a store
#include "tests/reports/report_store_util.h"

namespace interlock {
namespace {

EvaluationRecord Evaluation(double x, bool ok, const std::string& message) {
  EvaluationRecord r;
  r.phase = "design";
  r.point = {x};
  r.labels = {""};
  ReplicateResult rep;
  rep.seed = 1;
  rep.value = x * x;
  rep.status = ok ? EvaluationStatus::kOk : EvaluationStatus::kFailed;
  rep.message = message;
  r.replicates.push_back(rep);
  SummarizeReplicates(r);
  return r;
}

TEST(SummaryTable, FailedEvaluationsAreListedWithTheirReason) {
  std::vector<EvaluationRecord> records;
  records.push_back(Evaluation(2.0, true, ""));
  records.push_back(Evaluation(3.0, false, "cycle 1: body 7 moved 0.002 m in one step | unstable"));
  const std::string dir = StoreWith(
      "summary-failed",
      R"({"name": "summary-failed", "kind": "sweep", "test": {"name": "analytic"},
          "design": {"variables": [{"name": "x0", "lower": 0.0, "upper": 5.0}]}})",
      std::move(records));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string md = dir + "/report/summary.md";
  EXPECT_TRUE(Contains(md, "## Best point (evaluation 0)"));
  EXPECT_TRUE(Contains(md, "## Failed evaluations"));
  // The reason is kept whole, with a table-breaking '|' made a space.
  EXPECT_TRUE(Contains(md, "| 1 | all 1 replicates failed; first: cycle 1: body 7 moved 0.002 m "
                           "in one step   unstable |"));
  std::filesystem::remove_all(dir);
}

TEST(SummaryTable, NoFailureNoFailureSection) {
  const std::string dir = StoreWith(
      "summary-ok",
      R"({"name": "summary-ok", "kind": "sweep", "test": {"name": "analytic"},
          "design": {"variables": [{"name": "x0", "lower": 0.0, "upper": 5.0}]}})",
      Evaluation(2.0, true, ""));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  EXPECT_FALSE(Contains(dir + "/report/summary.md", "Failed evaluations"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
