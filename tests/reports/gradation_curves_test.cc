// Gradation curves (reports/gradation_curves.h): a binary mixture drawn as steps at Dmin and
// Dmax, a sieve table as its points, the geogrid's opening from the product table, and the
// plot on the report page of a cyclic optimization.
#include "reports/gradation_curves.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "app/study_report.h"
#include "tests/reports/cyclic_optimize_store.h"

namespace interlock {
namespace {

TEST(GradationCurves, BinaryMixturePassesNothingBelowDminFinesUpToDmaxAllFromDmax) {
  DesignGradation g;
  g.dmax = 0.048;
  g.dmin = 0.0192;
  g.fines = 0.3;
  std::vector<double> size, passing;
  GradationCurve(g, size, passing);
  const std::vector<double> want_size = {9.6, 19.2, 19.2, 48.0, 48.0, 96.0};
  const std::vector<double> want_passing = {0.0, 0.0, 30.0, 30.0, 100.0, 100.0};
  ASSERT_EQ(size.size(), want_size.size());
  for (std::size_t k = 0; k < size.size(); ++k) {
    EXPECT_NEAR(size[k], want_size[k], 1e-9) << k;
    EXPECT_NEAR(passing[k], want_passing[k], 1e-9) << k;
  }
}

TEST(GradationCurves, SieveTablePlotsItsPointsInMillimetres) {
  DesignGradation g;
  g.sieve = true;
  g.sizes = {0.005, 0.02, 0.04};
  g.passing = {0.0, 45.0, 100.0};
  std::vector<double> size, passing;
  GradationCurve(g, size, passing);
  EXPECT_EQ(size, (std::vector<double>{5.0, 20.0, 40.0}));
  EXPECT_EQ(passing, g.passing);
}

TEST(GradationCurves, GradationAndGridOpeningFromTheRunsOptions) {
  const std::string dir = CyclicOptimizeStore();
  const auto store = ResultStore::OpenReadOnly(dir);
  const std::optional<StudySpec> spec = StoredStudy(*store);
  ASSERT_TRUE(spec.has_value());
  const EvaluationRecord& best = store->evaluations().front();
  const std::optional<DesignGradation> g = GradationOf(*spec, best);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->dmax, 0.048, 1e-12);  // 0.8 × 60 mm
  EXPECT_NEAR(g->dmin, 0.0192, 1e-12);
  const GridOpening grid = GridOpeningOf(*spec, best);
  EXPECT_EQ(grid.product, "TX190L");
  EXPECT_NEAR(grid.rib_length, 0.060, 1e-12);
  EXPECT_GT(grid.aperture, 0.0);
  EXPECT_LT(grid.aperture, grid.rib_length / std::sqrt(3.0) + 1e-12);
  WriteReportTables(*store, dir + "/report");
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/gradation_curves.svg"));
  EXPECT_TRUE(Contains(dir + "/report/index.html", "data-file=\"gradation_curves.svg\""));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
