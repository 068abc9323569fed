// The cyclic plate report table (report/cyclic.md and .csv): the thesis's ruts beside a BM50
// evaluation's, with the layer porosity of both cases.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/study_report.h"  // WriteReportTables of a store
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "tests/reports/report_store_util.h"

namespace interlock {
namespace {

// The options the cyclic test resolves for a BM50 run (TX190L, PSR 2.1, 40 % fines), as the
// store records them.
constexpr const char* kBm50Options =
    R"({"dmax_over_rib":0.5,"size_ratio":2.1,"fines_mass_fraction":0.4,)"
    R"("geogrid":{"product":"TX190L"},"cycles":30})";

constexpr const char* kBm50Config = R"({"name": "cyclic-table", "kind": "single", "test": {"name":
    "cyclic_plate", "parameters": {"dmax_over_rib": 0.5}}})";

EvaluationRecord Bm50Record(const std::string& resolved) {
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
  r.resolved_parameters = resolved;
  return r;
}

TEST(CyclicTable, ThesisRutsAndPorositiesBesideTheRun) {
  const std::string dir = StoreWith("cyclic-table", kBm50Config, Bm50Record(kBm50Options));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string md = dir + "/report/cyclic.md";
  ASSERT_TRUE(std::filesystem::exists(md));
  // BM50 (TX190L, PSR 2.1, 40 % fines: the options the run recorded), two replicates: mean ±
  // standard error.
  EXPECT_TRUE(Contains(md, "| BM50 | 0.5 | 30.0 | 2.1 | 0.4 |"));
  EXPECT_TRUE(Contains(md, "(TX190L geogrid)"));
  EXPECT_TRUE(Contains(md, "| 0.372 ± 0.001 | 0.366 ± 0.000 | 30 | 2 |"));
  EXPECT_TRUE(Contains(md, "| 8.5 ± 0.5 | 12.0 ± 0.0 | 29 ± 4 |"));
  EXPECT_TRUE(Contains(md, "| 14.2 | 21.2 | 33 |"));
  EXPECT_TRUE(Contains(dir + "/report/cyclic.csv", "layer_porosity,layer_porosity_unstabilized"));
  std::filesystem::remove_all(dir);
}

// The table shows what the run used, from its record, and repeats no default: a run the store
// says had 30 % fines is not the thesis's BM50, whatever the config left out.
TEST(CyclicTable, ReadsWhatEachRunUsedFromItsRecord) {
  std::string options = kBm50Options;
  options.replace(options.find("0.4"), 3, "0.3");
  const std::string dir = StoreWith("cyclic-resolved", kBm50Config, Bm50Record(options));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string md = dir + "/report/cyclic.md";
  EXPECT_TRUE(Contains(md, "| #0 | 0.5 | 30.0 | 2.1 | 0.3 |"));
  EXPECT_FALSE(Contains(md, "BM50"));
  // A record of a store written before the options were kept: what the config gave, "-" for
  // what it left to the test's defaults (the report does not guess them).
  const std::string old_dir = StoreWith("cyclic-old", kBm50Config, Bm50Record(""));
  const auto old_store = ResultStore::OpenReadOnly(old_dir);
  WriteReportTables(*old_store, old_dir + "/report");
  EXPECT_TRUE(Contains(old_dir + "/report/cyclic.md", "| #0 | 0.5 | 30.0 | - | - |"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(old_dir);
}

// The tables a store's records give need no config: a store whose config text no longer
// parses (here: not a study at all) still reports its evaluations; the run's options are in
// its record.
TEST(CyclicTable, AStoreWhoseConfigDoesNotParseStillHasItsTables) {
  const std::string dir =
      StoreWith("cyclic-no-config", R"({"not": "a study"})", Bm50Record(kBm50Options));
  const auto store = ResultStore::OpenReadOnly(dir);
  ASSERT_FALSE(StoredStudy(*store));
  const ReportFiles files = WriteReportTables(*store, dir + "/report");
  EXPECT_TRUE(Contains(dir + "/report/evaluations.csv", "0,single,"));
  EXPECT_TRUE(Contains(dir + "/report/summary.md", "## Best point (evaluation 0)"));
  EXPECT_FALSE(files.files.empty());
  // With the study known (the caller parsed it elsewhere), the cyclic table comes from the
  // records alone.
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(ParseConfigText(
      R"({"name": "cyclic-table", "kind": "single", "test": {"name": "cyclic_plate"}})"), issues);
  ASSERT_TRUE(issues.empty());
  WriteReportTables(*store, &spec, dir + "/report2");
  EXPECT_TRUE(Contains(dir + "/report2/cyclic.md", "| BM50 | 0.5 | 30.0 | 2.1 | 0.4 |"));
  std::filesystem::remove_all(dir);
}

// What the rut curve says beyond its last value: rut(1), rut(100) ("-": the run had fewer
// cycles), the late slope in mm per cycle, the rebound and the shakedown ranges of the
// replicates.
TEST(CyclicTable, RutCurveColumns) {
  EvaluationRecord record = Bm50Record(kBm50Options);
  const double slopes[] = {1e-5, 2e-5}, ranges[] = {1, 2};
  for (std::size_t k = 0; k < record.replicates.size(); ++k) {
    std::map<std::string, double>& m = record.replicates[k].metrics;
    m["rut_cycle_1"] = 2e-3;
    m["rut_slope_late"] = slopes[k];
    m["resilient_rebound"] = 3e-4;
    m["shakedown_range"] = ranges[k];
  }
  const std::string dir = StoreWith("cyclic-curve", kBm50Config, std::move(record));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string md = dir + "/report/cyclic.md";
  EXPECT_TRUE(Contains(md, "| rut(1) [mm] | rut(100) [mm] | late slope [mm/cycle] | rebound [mm] "
                           "| range |"));
  EXPECT_TRUE(Contains(md, "| 14.2 | 21.2 | 33 | 2.0 ± 0.0 | - | 0.015 ± 0.005 | 0.3 ± 0 | A/B |"));
  EXPECT_TRUE(Contains(dir + "/report/cyclic.csv",
                       ",0.002,,1.5000000000000002e-05,0.00029999999999999997,A/B\n"));
  std::filesystem::remove_all(dir);
}

// A design whose run ended in shakedown range C is flagged in the optimization report: in the
// ranking and at the best design.
TEST(OptimizationReport, FlagsADesignStillInIncrementalCollapse) {
  constexpr const char* kConfig = R"({"name": "opt-flag", "kind": "optimize",
      "test": {"name": "cyclic_plate", "parameters": {"cycles": 10}},
      "design": {"variables": [{"name": "dmax_over_rib", "lower": 0.3, "upper": 1.0}]},
      "search": {"algorithm": "LN_COBYLA", "maxeval": 5},
      "objective": {"metric": "rut", "sense": "minimize"}})";
  std::vector<EvaluationRecord> records;
  for (const auto& [x, range] : {std::pair{0.5, 3.0}, std::pair{0.7, 1.0}}) {
    EvaluationRecord r = Bm50Record(kBm50Options);
    r.phase = "search";
    r.point = {x};
    for (ReplicateResult& rep : r.replicates) rep.metrics["shakedown_range"] = range;
    records.push_back(r);
  }
  const std::string dir = StoreWith("opt-flag", kConfig, std::move(records));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string md = dir + "/report/optimization.md";
  ASSERT_TRUE(std::filesystem::exists(md));
  EXPECT_TRUE(Contains(md, "| particles | flag |"));
  EXPECT_TRUE(Contains(md, "| 0 | search | dmax_over_rib = 0.5 |"));
  EXPECT_TRUE(Contains(md, "| - | range C |\n"));  // evaluation 0's row ends so ...
  EXPECT_TRUE(Contains(md, "| - |  |\n"));         // ... and evaluation 1's carries no flag
  EXPECT_TRUE(Contains(md, "**flag: shakedown range C**"));
  std::filesystem::remove_all(dir);
}

// Every length column of cyclic.csv names its unit (SI, as evaluations.csv); an extrapolated rut
// deeper than the layer is withheld in cyclic.md with the footnote, kept in the CSV.
std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CyclicTable, CsvColumnsCarryTheirUnitAndAnExtrapolationBeyondTheLayerIsWithheld) {
  EvaluationRecord record = Bm50Record(
      R"({"dmax_over_rib":0.5,"size_ratio":2.1,"fines_mass_fraction":0.4,)"
      R"("geogrid":{"product":"TX190L"},"cycles":30,"layer_thickness":0.15})");
  for (ReplicateResult& rep : record.replicates) {
    rep.metrics["rut_power_extrapolated"] = 0.4;  // 400 mm in a 150 mm layer
    rep.metrics["rut_power_r2"] = 0.99;
    rep.metrics["rut_unstabilized_power_extrapolated"] = 0.05;
    rep.metrics["rut_unstabilized_power_r2"] = 0.97;
    rep.metrics["geogrid_benefit_extrapolated"] = -7.0;  // from the withheld rut: withheld too
  }
  const std::string dir = StoreWith("cyclic-units", kBm50Config, std::move(record));
  const auto store = ResultStore::OpenReadOnly(dir);
  WriteReportTables(*store, dir + "/report");
  const std::string csv = dir + "/report/cyclic.csv";
  EXPECT_TRUE(Contains(csv, "evaluation,case,dmax_over_rib,coarse_diameter_m,size_ratio,"));
  EXPECT_TRUE(Contains(csv, ",rut_m,rut_se_m,rut_unstabilized_m,rut_unstabilized_se_m,"));
  EXPECT_TRUE(Contains(csv, ",rut_slope_late_m_per_cycle,resilient_rebound_m,shakedown_range\n"));
  EXPECT_TRUE(Contains(csv, ",0.40000000000000002,0.050000000000000003,-7,"));  // kept, full precision
  const std::string md = dir + "/report/cyclic.md";
  EXPECT_TRUE(Contains(md, "| —¹ | 50.0 ± 0.0 | —¹ |")) << Slurp(md);
  EXPECT_TRUE(Contains(md, "¹ not shown: the power-law fit does not hold there"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace interlock
