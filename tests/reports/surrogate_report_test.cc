// The surrogate's part of a gp_ei study's report, on a real small study (the analytic sphere
// through the runner, the HDF5 store and the report): the slices through the recommended design,
// their minimum where the convex objective's is, the confirmed designs' predictions against
// their measurements, in the HTML page, and the same files when the report is written twice.
#include "reports/surrogate_report.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "app/study_report.h"  // WriteReportTables of a store
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/runner/study_runner.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

// A sphere over a box whose minimum (the origin) is off-centre, with a little noise; the two
// best designs by the model are confirmed noise-free, beside one reference design.
constexpr const char* kStudy = R"({
  "name": "gp-report", "kind": "optimize",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "noise_std": 0.02}},
  "design": {"variables": [{"name": "x0", "lower": -1.0, "upper": 2.0},
                           {"name": "x1", "lower": -2.0, "upper": 1.5}]},
  "search": {"algorithm": "gp_ei", "maxeval": 18, "batch": 2, "seed": 3},
  "objective": {"metric": "value", "sense": "minimize"},
  "replicates": {"count": 1, "base_seed": 2, "common_random_numbers": false},
  "confirm": {"best": 2, "replicates": 2, "parameters": {"noise_std": 0.0},
              "references": [{"name": "corner", "values": {"x0": 1.5, "x1": 1.0}}]}
})";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Cairo numbers its SVG surfaces with a counter global to the process (<g id="surfaceN">): two
// reports written by one process differ there alone, two `interlock report` runs do not.
std::string WithoutSurfaceIds(const std::string& svg) {
  return std::regex_replace(svg, std::regex("id=\"surface[0-9]+\""), "id=\"surface\"");
}

class SurrogateReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("interlock-surrogate-report-" +
                                         std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    std::vector<ConfigIssue> issues;
    spec_ = new StudySpec(ParseStudy(ParseConfigText(kStudy), issues));
    ASSERT_TRUE(issues.empty());
    RunnerOptions o;
    o.out_dir = dir_;
    o.quiet = true;
    store_path_ = RunStudy(*spec_, kStudy, o).store_path;
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    delete spec_;
  }
  static std::string dir_, store_path_;
  static StudySpec* spec_;
};
std::string SurrogateReport::dir_, SurrogateReport::store_path_;
StudySpec* SurrogateReport::spec_ = nullptr;

TEST_F(SurrogateReport, SlicesHaveTheirMinimumAtTheRecommendedDesign) {
  const auto store = ResultStore::OpenReadOnly(store_path_);
  const SurrogateView view = SurrogateOfStudy(*store, *spec_);
  ASSERT_TRUE(view.note.empty()) << view.note;
  EXPECT_EQ(view.evaluations, 18);
  ASSERT_EQ(view.slices.size(), 2u);
  ASSERT_EQ(view.recommended.size(), 2u);
  // The recommended design is the model's best among the screened ones, which the
  // confirmation took first; near the sphere's minimum.
  EXPECT_LT(std::hypot(view.recommended[0], view.recommended[1]), 0.3);
  for (std::size_t i = 0; i < 2; ++i) {
    const SurrogateSlice& s = view.slices[i];
    ASSERT_EQ(s.x.size(), 101u);
    const VariableSpec& v = spec_->design.variables[i];
    EXPECT_DOUBLE_EQ(s.x.front(), v.lower);
    EXPECT_DOUBLE_EQ(s.x.back(), v.upper);
    // The sphere is convex along every line: the slice's lowest mean lies near the recommended
    // value (within 5 % of the range) and at the true minimizer of the slice (0) too.
    const std::size_t k = std::min_element(s.mean.begin(), s.mean.end()) - s.mean.begin();
    EXPECT_NEAR(s.x[k], view.recommended[i], 0.05 * (v.upper - v.lower)) << v.name;
    EXPECT_NEAR(s.x[k], 0.0, 0.05 * (v.upper - v.lower)) << v.name;
    // The band is a band: positive sd, widest far from the data's best region.
    for (double sd : s.sd) EXPECT_GT(sd, 0.0);
  }
  // The prediction at the optimum is the slices' value there, with its uncertainty.
  EXPECT_NEAR(view.predicted_mean, 0.0, 0.1);
  EXPECT_GT(view.predicted_sd, 0.0);
  EXPECT_LT(view.predicted_sd, 0.1);
}

TEST_F(SurrogateReport, ComparesThePredictionAtTheConfirmedDesigns) {
  const auto store = ResultStore::OpenReadOnly(store_path_);
  const SurrogateView view = SurrogateOfStudy(*store, *spec_);
  int confirmed = 0, references = 0;
  for (const EvaluationRecord& r : store->evaluations()) {
    confirmed += r.phase == "confirm";
    references += r.phase == "reference";
  }
  ASSERT_EQ(confirmed, 2);
  ASSERT_EQ(references, 1);
  ASSERT_EQ(view.checks.size(), 3u);
  // The model's first-ranked design is the first confirmed one.
  EXPECT_EQ(view.checks[0].phase, "confirm");
  EXPECT_EQ(view.checks[0].point, view.recommended);
  for (const SurrogateCheck& c : view.checks) {
    const EvaluationRecord& r = store->evaluations().at(static_cast<std::size_t>(c.index));
    EXPECT_TRUE(c.ok);
    EXPECT_EQ(c.measured_mean, r.objective);
    // A smooth objective with little noise: the screening model predicts the noise-free
    // confirmation within a few of its standard deviations, or 0.05.
    EXPECT_NEAR(c.predicted_mean, c.measured_mean, std::max(0.05, 4.0 * c.predicted_sd))
        << c.index;
  }
  // The corner is far from the data's best region: the model is least sure there.
  EXPECT_GT(view.checks[2].predicted_sd, view.checks[0].predicted_sd);
}

TEST_F(SurrogateReport, WritesItsFilesIntoTheReportAndThePageDeterministically) {
  const auto store = ResultStore::OpenReadOnly(store_path_);
  const std::string first = dir_ + "/report-a", second = dir_ + "/report-b";
  WriteReportTables(*store, first);
  WriteReportTables(*store, second);
  for (const char* name : {"surrogate.md", "surrogate.csv", "surrogate_slices_x0.svg",
                           "surrogate_slices_x1.svg"}) {
    ASSERT_TRUE(fs::exists(first + "/" + name)) << name;
    EXPECT_EQ(WithoutSurfaceIds(Slurp(first + "/" + name)),
              WithoutSurfaceIds(Slurp(second + "/" + name)))
        << name;
  }
  const std::string md = Slurp(first + "/surrogate.md");
  for (const EvaluationRecord& r : store->evaluations()) {
    if (!IsConfirmationPhase(r.phase)) continue;
    EXPECT_NE(md.find(fmt::format("| {} | {} |", r.index, r.phase)), std::string::npos)
        << r.index << "\n" << md;
  }
  EXPECT_NE(md.find("Predicted optimum"), std::string::npos);
  // 2 slices of 101 points, one header.
  const std::string csv = Slurp(first + "/surrogate.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 203);
  const std::string page = Slurp(first + "/index.html");
  EXPECT_NE(page.find("surrogate_slices_x0.svg"), std::string::npos);
  EXPECT_NE(page.find("<summary>surrogate.md</summary>"), std::string::npos);
  // The report's best design is the confirmed one the model ranked first.
  const EvaluationRecord& best =
      store->evaluations().at(static_cast<std::size_t>(store->best_index()));
  EXPECT_EQ(best.phase, "confirm");
}

}  // namespace
}  // namespace interlock
