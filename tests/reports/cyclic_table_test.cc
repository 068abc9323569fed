// The cyclic plate report table (report/cyclic.md and .csv): the thesis's ruts beside a BM50
// evaluation's, with the layer porosity of both cases.
#include <gtest/gtest.h>

#include <filesystem>

#include "reports/tables.h"
#include "tests/reports/report_store_util.h"

namespace interlock {
namespace {

TEST(CyclicTable, ThesisRutsAndPorositiesBesideTheRun) {
  EvaluationRecord r;
  r.phase = "single";
  for (const auto& [seed, rut, porosity] : {std::tuple{1, 0.0080, 0.371}, std::tuple{2, 0.0090, 0.373}}) {
    ReplicateResult rep;
    rep.seed = seed;
    rep.metrics = {{"rut", rut}, {"rut_unstabilized", 0.0120}, {"geogrid_benefit", 1.0 - rut / 0.012},
                   {"cycles_run", 30.0}, {"coarse_diameter", 0.030}, {"layer_porosity", porosity},
                   {"layer_porosity_unstabilized", 0.366}};
    r.replicates.push_back(rep);
  }
  SummarizeReplicates(r);
  const std::string dir = StoreWith("cyclic-table",
                                    R"({"name": "cyclic-table", "kind": "single", "test": {"name":
                                    "cyclic_plate", "parameters": {"dmax_over_rib": 0.5}}})",
                                    r);
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string md = dir + "/report/cyclic.md";
  ASSERT_TRUE(std::filesystem::exists(md));
  // BM50 (TX190L, PSR 2.1, 40 % fines are the defaults), two replicates: mean ± standard error.
  EXPECT_TRUE(Contains(md, "| BM50 | 0.5 | 30.0 |"));
  EXPECT_TRUE(Contains(md, "| 0.372 ± 0.001 | 0.366 ± 0.000 | 30 | 2 |"));
  EXPECT_TRUE(Contains(md, "| 8.5 ± 0.5 | 12.0 ± 0.0 | 29 ± 4 |"));
  EXPECT_TRUE(Contains(md, "| 14.2 | 21.2 | 33 |"));
  EXPECT_TRUE(Contains(dir + "/report/cyclic.csv", "layer_porosity,layer_porosity_unstabilized"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
