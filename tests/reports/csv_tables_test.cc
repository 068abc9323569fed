// report/evaluations.csv and replicates.csv: every design variable by its name, every metric
// (with its unit in the column name, from the test's MetricInfos()), full precision, and an
// empty field where a number is missing.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "app/study_report.h"  // WriteReportTables of a store
#include "tests/reports/report_store_util.h"

namespace interlock {
namespace {

// Two variables, one numeric and one categorical, of the cyclic plate test (whose metrics have
// units: rut [m], plate_pressure [Pa], geogrid_benefit [1]).
constexpr const char* kConfig = R"({"name": "csv-columns", "kind": "sweep",
    "test": {"name": "cyclic_plate"},
    "design": {"variables": [
      {"name": "fines_mass_fraction", "lower": 0.1, "upper": 0.5},
      {"name": "product", "kind": "categorical", "choices": ["TX130S", "TX190L"],
       "path": "/test/parameters/geogrid/product"}]},
    "sweep": {"method": "grid", "levels": 2},
    "objective": {"metric": "rut", "sense": "minimize"}})";

ReplicateResult Replicate(std::uint64_t seed, std::map<std::string, double> metrics,
                          EvaluationStatus status = EvaluationStatus::kOk) {
  ReplicateResult r;
  r.seed = seed;
  r.value = metrics.count("rut") ? metrics.at("rut") : std::nan("");
  r.metrics = std::move(metrics);
  r.status = status;
  r.message = status == EvaluationStatus::kOk ? "" : "cycle 3: plate, lost";
  return r;
}

std::vector<EvaluationRecord> Records() {
  std::vector<EvaluationRecord> records(2);
  records[0].phase = "design";
  records[0].point = {0.1 + 0.2, 1.0};  // 0.30000000000000004: needs all 17 digits
  records[0].labels = {"", "TX190L"};
  records[0].replicates = {
      Replicate(1, {{"rut", 0.0081}, {"plate_pressure", 550e3}, {"geogrid_benefit", 0.3},
                    {"cycles_run", 30}}),
      Replicate(2, {{"rut", 0.0090}, {"plate_pressure", 550e3}, {"geogrid_benefit", 1.0 / 3}})};
  records[1].phase = "design";
  records[1].point = {0.5, 0.0};
  records[1].labels = {"", "TX130S"};
  // Only rut; the second replicate failed and its figure is not counted.
  records[1].replicates = {Replicate(1, {{"rut", 0.012}}),
                           Replicate(2, {{"rut", 99.0}}, EvaluationStatus::kFailed)};
  for (EvaluationRecord& r : records) SummarizeReplicates(r);
  return records;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

// The CSV file as rows of column -> field; the header in `header`.
std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& path,
                                                        std::vector<std::string>& header) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  header = Fields(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = Fields(line);
    EXPECT_EQ(fields.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(CsvTables, EvaluationsCarryEveryVariableAndMetricWithItsUnit) {
  const std::string dir = StoreWith("csv-columns", kConfig, Records());
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  std::vector<std::string> header;
  const auto rows = ReadCsv(dir + "/report/evaluations.csv", header);
  const std::vector<std::string> expected = {
      "index", "phase", "fines_mass_fraction", "product", "objective", "std_dev", "std_error",
      "replicates", "status", "wall_seconds", "message",
      // Every metric any replicate reported, in name order, with its unit; ratios and counts
      // keep their bare names.
      "cycles_run", "geogrid_benefit", "plate_pressure_Pa", "rut_m"};
  EXPECT_EQ(header, expected);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("fines_mass_fraction"), "0.30000000000000004");
  EXPECT_EQ(rows[0].at("product"), "TX190L");
  EXPECT_EQ(rows[0].at("replicates"), "2");
  EXPECT_EQ(rows[0].at("status"), "ok");
  // Means over the replicates, in the shortest text that reads back to the same double.
  EXPECT_EQ(std::stod(rows[0].at("rut_m")), (0.0081 + 0.0090) / 2);
  EXPECT_EQ(rows[0].at("rut_m"), fmt::format("{}", (0.0081 + 0.0090) / 2));
  EXPECT_EQ(std::stod(rows[0].at("geogrid_benefit")), (0.3 + 1.0 / 3) / 2);
  EXPECT_EQ(rows[0].at("plate_pressure_Pa"), "550000");
  EXPECT_EQ(rows[0].at("objective"), rows[0].at("rut_m"));
  // Evaluation 1 reported no plate pressure: an empty field, not "nan"; its failed replicate's
  // rut is not in the mean.
  EXPECT_EQ(rows[1].at("plate_pressure_Pa"), "");
  EXPECT_EQ(rows[1].at("cycles_run"), "");
  EXPECT_EQ(rows[1].at("rut_m"), "0.012");
  EXPECT_EQ(rows[1].at("product"), "TX130S");
  std::filesystem::remove_all(dir);
}

TEST(CsvTables, ReplicatesCarryEveryMetricOfEachReplicate) {
  const std::string dir = StoreWith("csv-replicates", kConfig, Records());
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  std::vector<std::string> header;
  const auto rows = ReadCsv(dir + "/report/replicates.csv", header);
  const std::vector<std::string> expected = {
      "evaluation", "replicate", "seed", "value", "status", "wall_seconds", "message",
      "cycles_run", "geogrid_benefit", "plate_pressure_Pa", "rut_m"};
  EXPECT_EQ(header, expected);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].at("evaluation"), "0");
  EXPECT_EQ(rows[1].at("replicate"), "1");
  EXPECT_EQ(rows[1].at("seed"), "2");
  EXPECT_EQ(rows[1].at("geogrid_benefit"), fmt::format("{}", 1.0 / 3));
  EXPECT_EQ(std::stod(rows[1].at("geogrid_benefit")), 1.0 / 3);  // round-trips
  EXPECT_EQ(rows[1].at("cycles_run"), "");                       // not reported by it
  EXPECT_EQ(rows[3].at("status"), "failed");
  EXPECT_EQ(rows[3].at("message"), "cycle 3: plate, lost");  // quoted: it holds a comma
  EXPECT_EQ(rows[3].at("rut_m"), "99");                      // what it reported, as it did
  std::filesystem::remove_all(dir);
}

// A store whose config names no test the registry knows: the metrics keep their bare names.
TEST(CsvTables, MetricsOfAnUnknownTestKeepTheirBareNames) {
  std::vector<EvaluationRecord> records(1);
  records[0].point = {1.5};
  records[0].labels = {""};
  records[0].replicates = {Replicate(1, {{"rut", 0.01}})};
  SummarizeReplicates(records[0]);
  const std::string dir = StoreWith("csv-bare", "not json", std::move(records));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  std::vector<std::string> header;
  const auto rows = ReadCsv(dir + "/report/evaluations.csv", header);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("x0"), "1.5");
  EXPECT_EQ(rows[0].at("rut"), "0.01");
  std::filesystem::remove_all(dir);
}

// A store written before /summary and the metric columns existed (the committed fixture of
// tests/study/store/data) still reports, with its metrics in the CSV.
TEST(CsvTables, AStoreWrittenBeforeTheSummaryStillReports) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("interlock-csv-old-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::copy(std::filesystem::path(INTERLOCK_TEST_DATA_DIR) / "format1-before-summary",
                        dir, std::filesystem::copy_options::recursive);
  const auto store = ResultStore::OpenReadOnly(dir.string());
  WriteReportTables(*store, (dir / "report").string());
  std::vector<std::string> header;
  const auto rows = ReadCsv((dir / "report/evaluations.csv").string(), header);
  ASSERT_EQ(rows.size(), 4u);
  // The sphere function at (x0, x1) = (2, 1): value 5, |x| = sqrt(5).
  EXPECT_EQ(rows[3].at("x0"), "2");
  EXPECT_EQ(rows[3].at("x1"), "1");
  EXPECT_EQ(rows[3].at("value"), "5");
  EXPECT_EQ(std::stod(rows[3].at("x_norm")), std::sqrt(5.0));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
