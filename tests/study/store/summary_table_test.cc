// results.h5's /summary: one column per field over all evaluations, written at every checkpoint
// from the records alone (docs/results-layout.md), and a store written before it existed
// (tests/study/store/data/format1-before-summary) still opens, resumes and gains it.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "study/store/hdf5_util.h"
#include "study/store/result_store.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "interlock-summary-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Two variables, one of them categorical; the variable "objective" collides with a field.
constexpr const char* kConfig = R"({"name": "summary", "kind": "sweep",
    "test": {"name": "analytic"},
    "design": {"variables": [{"name": "size_ratio", "lower": 1, "upper": 3},
                             {"name": "product", "kind": "categorical",
                              "choices": ["A", "B"]}]}})";

ReplicateResult Replicate(std::uint64_t seed, std::map<std::string, double> metrics,
                          EvaluationStatus status = EvaluationStatus::kOk) {
  ReplicateResult r;
  r.seed = seed;
  r.value = metrics.begin()->second;
  r.metrics = std::move(metrics);
  r.status = status;
  return r;
}

std::vector<EvaluationRecord> Records() {
  std::vector<EvaluationRecord> records(3);
  records[0].phase = "design";
  records[0].point = {1.5, 1.0};
  records[0].labels = {"", "B"};
  records[0].replicates = {Replicate(1, {{"rut", 0.01}, {"objective", 7.0}}),
                           Replicate(2, {{"rut", 0.0125}, {"objective", 8.0}})};
  records[1].phase = "search";
  records[1].point = {2.5, 0.0};
  records[1].labels = {"", "A"};
  records[1].replicates = {Replicate(1, {{"rut", 0.02}, {"extra", 3.0}}),
                           Replicate(2, {{"rut", 5.0}}, EvaluationStatus::kFailed)};
  records[2].phase = "search";
  records[2].point = {2.0, 1.0};
  records[2].labels = {"", "B"};
  records[2].replicates = {Replicate(1, {{"rut", 1.0}}, EvaluationStatus::kFailed)};
  for (EvaluationRecord& r : records) SummarizeReplicates(r);
  return records;
}

std::vector<std::string> ColumnsInOrder(hid_t group) {
  H5G_info_t info{};
  EXPECT_GE(H5Gget_info(group, &info), 0);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256] = {};
    H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, name, sizeof name,
                       H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

std::string DatasetAttribute(hid_t group, const std::string& column, const std::string& name) {
  Hid dataset(H5Dopen2(group, column.c_str(), H5P_DEFAULT), H5Dclose);
  return ReadStringAttribute(dataset.get(), name);
}

// The metric's mean over the replicates that succeeded, as the records give it.
double Mean(const EvaluationRecord& e, const std::string& metric) {
  double sum = 0.0;
  int n = 0;
  for (const ReplicateResult& r : e.replicates) {
    if (r.status == EvaluationStatus::kOk && r.metrics.count(metric)) {
      sum += r.metrics.at(metric);
      ++n;
    }
  }
  return n ? sum / n : std::nan("");
}

void ExpectSameDoubles(const std::vector<double>& actual, const std::vector<double>& expected,
                       const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    if (std::isnan(expected[i])) {
      EXPECT_TRUE(std::isnan(actual[i])) << what << " row " << i;
    } else {
      EXPECT_EQ(actual[i], expected[i]) << what << " row " << i;  // bit for bit
    }
  }
}

TEST(StoreSummary, OneColumnPerFieldVariableAndMetricEqualToTheRecords) {
  TempDir dir;
  const std::vector<EvaluationRecord> records = Records();
  {
    Provenance p;
    p.started = "2026-01-01T00:00:00Z";
    auto store = ResultStore::Open(dir / "s", kConfig, "summary", p, OpenMode::kCreate);
    for (EvaluationRecord r : records) store->Append(std::move(r));
    store->SetBest(0);
    store->Finish("2026-01-01T00:00:01Z");
  }
  const Hdf5Quiet quiet;
  Hid file(H5Fopen((dir / "s/results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  ASSERT_TRUE(LinkExists(file.get(), "summary"));
  Hid summary = OpenGroup(file.get(), "summary");
  // In this order: the variables by their names after index and phase, every metric any
  // replicate reported in name order, a metric named like a field made "<name>_metric".
  const std::vector<std::string> expected = {
      "index",   "phase",      "size_ratio", "product", "objective",    "std_dev",
      "std_error", "replicates", "status",   "wall_seconds", "extra", "objective_metric", "rut"};
  EXPECT_EQ(ColumnsInOrder(summary.get()), expected);
  EXPECT_EQ(DatasetAttribute(summary.get(), "size_ratio", "kind"), "variable");
  EXPECT_EQ(DatasetAttribute(summary.get(), "objective_metric", "kind"), "metric");
  EXPECT_EQ(DatasetAttribute(summary.get(), "objective_metric", "name"), "objective");
  EXPECT_EQ(DatasetAttribute(summary.get(), "status", "kind"), "evaluation");

  std::vector<double> size_ratio, objective, rut, extra, objective_metric;
  std::vector<std::int64_t> index, status, replicates;
  std::vector<std::string> product, phase;
  for (const EvaluationRecord& e : records) {
    index.push_back(e.index);
    phase.push_back(e.phase);
    size_ratio.push_back(e.point[0]);
    product.push_back(e.labels[1]);
    objective.push_back(e.objective);
    status.push_back(static_cast<std::int64_t>(e.status));
    replicates.push_back(static_cast<std::int64_t>(e.replicates.size()));
    rut.push_back(Mean(e, "rut"));
    extra.push_back(Mean(e, "extra"));
    objective_metric.push_back(Mean(e, "objective"));
  }
  index = {0, 1, 2};  // the store numbers them
  EXPECT_EQ(ReadInt64s(summary.get(), "index"), index);
  EXPECT_EQ(ReadStrings(summary.get(), "phase"), phase);
  ExpectSameDoubles(ReadDoubles(summary.get(), "size_ratio"), size_ratio, "size_ratio");
  EXPECT_EQ(ReadStrings(summary.get(), "product"), product);  // the choices as text
  ExpectSameDoubles(ReadDoubles(summary.get(), "objective"), objective, "objective");
  EXPECT_EQ(ReadInt64s(summary.get(), "status"), status);
  EXPECT_EQ(ReadInt64s(summary.get(), "replicates"), replicates);
  ExpectSameDoubles(ReadDoubles(summary.get(), "rut"), rut, "rut");
  ExpectSameDoubles(ReadDoubles(summary.get(), "extra"), extra, "extra");
  ExpectSameDoubles(ReadDoubles(summary.get(), "objective_metric"), objective_metric,
                    "objective_metric");
  // The values those means are: a failed replicate's figure is left out, an evaluation with no
  // replicate that succeeded is NaN.
  EXPECT_EQ(rut[0], (0.01 + 0.0125) / 2);
  EXPECT_EQ(rut[1], 0.02);
  EXPECT_TRUE(std::isnan(rut[2]));
  EXPECT_TRUE(std::isnan(extra[0]));
}

// A store from before /summary (written by the previous writer, committed as it was): it opens
// read-only with every evaluation, and resuming it rewrites results.h5 with /summary.
TEST(StoreSummary, AStoreWrittenBeforeTheSummaryOpensAndResumes) {
  const fs::path fixture = fs::path(INTERLOCK_TEST_DATA_DIR) / "format1-before-summary";
  TempDir dir;
  fs::copy(fixture, dir / "old", fs::copy_options::recursive);
  {
    const Hdf5Quiet quiet;
    Hid file(H5Fopen((dir / "old/results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(file.get(), 0);
    ASSERT_FALSE(LinkExists(file.get(), "summary"));  // it is the old layout
  }
  const auto old = ResultStore::OpenReadOnly(dir / "old");
  ASSERT_EQ(old->evaluations().size(), 4u);
  EXPECT_EQ(old->evaluations()[3].replicates.at(0).metrics.count("value"), 1u);
  const std::string config = old->config_text();
  {
    auto resumed = ResultStore::Open(dir / "old", config, old->study_name(), Provenance{},
                                     OpenMode::kResume);
    EXPECT_EQ(resumed->evaluations().size(), 4u);
    resumed->Checkpoint();
  }
  const Hdf5Quiet quiet;
  Hid file(H5Fopen((dir / "old/results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(LinkExists(file.get(), "summary"));
  Hid summary = OpenGroup(file.get(), "summary");
  EXPECT_EQ(ReadDoubles(summary.get(), "x0").size(), 4u);
}

}  // namespace
}  // namespace interlock
