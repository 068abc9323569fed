// The report page's headline (reports/headline.h) from a hand-made cyclic optimization store:
// the best gradation in mm and %, its ruts with the standard error beside BM70's, Giroud & Han,
// the status with the failed count, and an extrapolation beyond the layer withheld.
#include "reports/headline.h"

#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "app/study_report.h"  // StoredStudy
#include "tests/reports/cyclic_optimize_store.h"

namespace interlock {
namespace {

TEST(Headline, ExtrapolationShownOnlyWhereTheFitHolds) {
  EXPECT_TRUE(ExtrapolationShown(0.05, 0.95, 0.15));
  EXPECT_FALSE(ExtrapolationShown(0.5, 0.99, 0.15));   // deeper than the layer
  EXPECT_FALSE(ExtrapolationShown(0.05, 0.80, 0.15));  // R² below 0.9
  EXPECT_FALSE(ExtrapolationShown(std::nan(""), 0.99, 0.15));
  EXPECT_TRUE(ExtrapolationShown(0.05, std::nan(""), std::nan("")));  // nothing to check against
}

TEST(Headline, CyclicOptimizationAnswersWithTheBestGradationBesideTheReference) {
  const std::string dir = CyclicOptimizeStore();
  const auto store = ResultStore::OpenReadOnly(dir);
  const std::optional<StudySpec> spec = StoredStudy(*store);
  ASSERT_TRUE(spec.has_value());
  const std::string html = HeadlineHtml(*store, &*spec);
  // Dmax = 0.8 × TX190L's 60 mm rib, Dmin = Dmax / 2.5, 30 % fines.
  EXPECT_NE(html.find("Best gradation: <b>Dmax 48 mm, Dmin 19.2 mm, fines 30 %</b>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("dmax_over_rib 0.8, size_ratio 2.5, fines_mass_fraction 0.3"),
            std::string::npos);
  // Two replicates of 10 and 12 mm: 11.0 ± 1.0 mm (the value to the error's digits); without
  // the geogrid 20 mm; at 10 cycles.
  EXPECT_NE(html.find("<td>11.0 ± 1.0</td><td>20</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("rut with geogrid [mm] at 10 cycles"), std::string::npos);
  // The reference by name, with its own gradation (0.7 × 60 mm, PSR 2.1, 40 %).
  EXPECT_NE(html.find("<td>BM70</td><td>Dmax 42 mm, Dmin 20 mm, fines 40 %</td>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("<td>9 / 15</td>"), std::string::npos);  // Giroud & Han with / without
  // 0.5 m extrapolated rut in a 0.15 m layer: withheld with the footnote; 50 mm shown.
  EXPECT_NE(html.find("<td>—¹ / 50</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("¹ not shown: the power-law fit does not hold there"), std::string::npos);
  EXPECT_NE(html.find("Status: <b>finished</b>; 4 evaluations, 1 failed, 0 skipped"),
            std::string::npos) << html;
  std::filesystem::remove_all(dir);
}

TEST(Headline, CalibrationShowsTargetAchievedAndTheParametersFound) {
  const std::string config = R"({"name": "cal", "kind": "calibrate",
    "test": {"name": "analytic", "parameters": {"function": "sphere"}},
    "design": {"variables": [{"name": "x0", "lower": -2, "upper": 2, "initial": 1}]},
    "search": {"algorithm": "LN_COBYLA", "maxeval": 5},
    "calibrate": {"metric": "value", "target": 2.0, "tolerance_rel": 0.01}})";
  EvaluationRecord r;
  r.phase = "search";
  r.point = {1.4142};
  ReplicateResult rep;
  rep.value = 1.99996164;
  rep.metrics = {{"value", rep.value}};
  r.replicates.push_back(rep);
  SummarizeReplicates(r);
  const std::string dir = StoreWith("cal", config, r);
  const auto store = ResultStore::OpenReadOnly(dir);
  const std::optional<StudySpec> spec = StoredStudy(*store);
  ASSERT_TRUE(spec.has_value());
  const std::string html = HeadlineHtml(*store, &*spec);
  EXPECT_NE(html.find("<td>value</td><td>2</td><td>2</td><td>-0.00192 %</td><td>1 %</td>"
                      "<td>x0 1.41</td>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("The target is <b>met</b>"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Headline, SweepShowsTheMetricAgainstTheSweptVariable) {
  const std::string config = R"({"name": "sweep", "kind": "sweep",
    "test": {"name": "analytic", "parameters": {"function": "sphere"}},
    "design": {"variables": [{"name": "x0", "lower": 0, "upper": 1}]},
    "sweep": {"method": "grid", "levels": 2},
    "objective": {"metric": "value"}})";
  std::vector<EvaluationRecord> records;
  for (const auto& [x, value] : {std::pair{0.0, 0.69999999999999996}, std::pair{1.0, 1.23456789}}) {
    EvaluationRecord r;
    r.phase = "sweep";
    r.point = {x};
    ReplicateResult rep;
    rep.value = value;
    rep.metrics = {{"value", value}};
    r.replicates.push_back(rep);
    SummarizeReplicates(r);
    records.push_back(std::move(r));
  }
  const std::string dir = StoreWith("sweep", config, std::move(records));
  const auto store = ResultStore::OpenReadOnly(dir);
  const std::optional<StudySpec> spec = StoredStudy(*store);
  ASSERT_TRUE(spec.has_value());
  const std::string html = HeadlineHtml(*store, &*spec);
  EXPECT_NE(html.find("<th>x0</th><th>value (mean ± s.e.)</th>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>0</td><td>0.7</td><td>ok</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>1</td><td>1.235</td><td>ok</td>"), std::string::npos) << html;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
