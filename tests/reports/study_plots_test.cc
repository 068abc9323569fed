// The study plots from stores built by hand (real HDF5 stores, synthetic records): each test's
// plot appears when its series are there — the heap profile with its fitted slope for the angle
// of repose, the rut curves and porosity profiles for the cyclic plate — and none is written for
// a test that has no such series.
#include "reports/study_plots.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/study_report.h"  // WriteReportTables of a store
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/store/result_store.h"
#include "tests/reports/report_store_util.h"

namespace interlock {
namespace {

TEST(StudyPlots, HeapProfileWithTheFittedSlope) {
  EvaluationRecord r;
  r.phase = "single";
  ReplicateResult rep;
  rep.seed = 1;
  rep.metrics = {{"angle_of_repose_deg", 35.0}};
  rep.series.push_back({"surface_profile", "radius [m]", "height [m]", {0.01, 0.02, 0.03, 0.04},
                        {0.030, 0.023, 0.016, 0.009}});
  r.replicates.push_back(rep);
  SummarizeReplicates(r);
  const std::string dir = StoreWith(
      "repose", R"({"name": "repose", "kind": "single", "test": {"name": "angle_of_repose"}})", r);
  const auto store = ResultStore::OpenReadOnly(dir);
  const ReportFiles files = WriteReportTables(*store, dir + "/report");
  const std::string heap = dir + "/report/heap_profile.svg";
  ASSERT_TRUE(std::filesystem::exists(heap));
  EXPECT_FALSE(std::filesystem::exists(dir + "/report/rut_vs_cycles.svg"));
  EXPECT_TRUE(Contains(dir + "/report/index.html", "heap_profile.svg"));
  EXPECT_TRUE(Contains(heap, "<svg"));
  std::filesystem::remove_all(dir);
}

TEST(StudyPlots, CyclicRutCurvesAndPorosityProfiles) {
  EvaluationRecord r;
  r.phase = "single";
  ReplicateResult rep;
  rep.seed = 1;
  rep.metrics = {{"rut", 0.012}};
  rep.series.push_back({"rut_vs_cycle", "cycle", "rut [m]", {1, 2, 3}, {0.005, 0.009, 0.012}});
  rep.series.push_back({"rut_unstabilized_vs_cycle", "cycle", "rut [m]", {1, 2, 3}, {0.006, 0.012, 0.017}});
  rep.series.push_back({"porosity_profile_first", "h", "n", {0.0125, 0.0375}, {0.38, 0.41}});
  rep.series.push_back({"porosity_profile_last", "h", "n", {0.0125, 0.0375}, {0.37, 0.39}});
  r.replicates.push_back(rep);
  SummarizeReplicates(r);
  const std::string dir = StoreWith(
      "cyclic", R"({"name": "cyclic", "kind": "single", "test": {"name": "cyclic_plate"}})", r);
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/rut_vs_cycles.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/porosity_profile.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/report/heap_profile.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/report/convergence.svg"));  // a single run
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
