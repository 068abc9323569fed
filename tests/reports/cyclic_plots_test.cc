// The cyclic plate plots (reports/cyclic_plots.h): the replicates' band, curves named by what
// they are, and renders only of this study's runs, titled by evaluation and seed.
#include "reports/cyclic_plots.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "app/study_report.h"
#include "study/store/frame_file.h"
#include "study/store/sha256.h"
#include "tests/reports/cyclic_optimize_store.h"

namespace interlock {
namespace {

TEST(CyclicPlots, BandIsTheMeanPlusMinusTheStandardErrorOverTheReplicates) {
  // Ruts of 10 and 12 mm at the last of 10 cycles (CyclicRecord: rut·sqrt(k/10)).
  const EvaluationRecord e = CyclicRecord("confirm", {0.8, 2.5, 0.3}, {0.010, 0.012}, 10);
  const ReplicateBand band = BandOf(e, "rut_vs_cycle", 1e3);
  ASSERT_EQ(band.x.size(), 10u);
  EXPECT_EQ(band.replicates, 2);
  EXPECT_DOUBLE_EQ(band.x.back(), 10.0);
  EXPECT_NEAR(band.mean.back(), 11.0, 1e-9);
  EXPECT_NEAR(band.lo.back(), 10.0, 1e-9);  // s.e. of {10, 12} is 1
  EXPECT_NEAR(band.hi.back(), 12.0, 1e-9);
  const ReplicateBand one = BandOf(CyclicRecord("design", {0.6, 2.0, 0.25}, {0.013}, 5),
                                   "rut_vs_cycle", 1e3);
  EXPECT_EQ(one.replicates, 1);
  EXPECT_DOUBLE_EQ(one.lo.back(), one.hi.back());
}

TEST(CyclicPlots, CurvesNamedByTheReferenceOrTheDesignsVariables) {
  const std::string dir = CyclicOptimizeStore();
  const auto store = ResultStore::OpenReadOnly(dir);
  const std::optional<StudySpec> spec = StoredStudy(*store);
  ASSERT_TRUE(spec.has_value());
  const std::vector<EvaluationRecord>& all = store->evaluations();
  EXPECT_EQ(CaseLabel(*spec, all[1], false), "BM70");
  EXPECT_EQ(CaseLabel(*spec, all[0], true),
            "best: dmax_over_rib 0.8, size_ratio 2.5, fines_mass_fraction 0.3");
  std::filesystem::remove_all(dir);
}

// Frames of this study's runs beside the store are rendered with a title naming the evaluation
// and the seed; a frame file of another study in the same specimen cache is not.
TEST(CyclicPlots, RendersOnlyThisStudysFrames) {
  const std::string dir = CyclicOptimizeStore();
  const auto store = ResultStore::OpenReadOnly(dir);
  const EvaluationRecord& best = store->evaluations().front();
  const std::string key = FrameRunKey(best);
  ASSERT_EQ(key, Sha256Hex(best.resolved_parameters).substr(0, 12));
  std::filesystem::create_directories(dir + "/specimens");
  Frame f;
  f.label = 10;
  f.points = {0.05, 0.05, 0.05};
  f.radius = {0.01};
  f.velocity = {0, 0, 0};
  f.kind = {1};
  f.clump = {-1};
  f.group = {2};
  f.upper[0] = f.upper[1] = f.upper[2] = 0.1;
  for (const std::string& run : {key, std::string("0123456789ab")}) {
    FrameFile file(dir + "/specimens/frames-" + run + "-seed1-stabilized");
    file.Append(f);
  }
  WriteReportTables(*store, dir + "/report");
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/evaluation-0-seed1-stabilized-section.png"));
  std::size_t renders = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/report")) {
    renders += entry.path().extension() == ".png";
  }
  EXPECT_EQ(renders, 1u);  // the other study's frame is left out
  EXPECT_TRUE(Contains(dir + "/report/index.html",
                       "Vertical cross-section through the box's centre: evaluation 0, seed 1, "
                       "with the geogrid"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
