#include "reports/tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>

#include "reports/calibration_report.h"
#include "reports/cyclic_table.h"
#include "reports/fidelity_check.h"
#include "reports/html_report.h"
#include "reports/optimization_report.h"
#include "reports/plots/chart.h"
#include "reports/record_stats.h"
#include "reports/study_plots.h"
#include "study/protocols/registry.h"  // the test's metric units (MetricInfos)

namespace interlock {
namespace {

const char* StatusName(EvaluationStatus s) {
  switch (s) {
    case EvaluationStatus::kOk: return "ok";
    case EvaluationStatus::kFailed: return "failed";
    case EvaluationStatus::kSkipped: return "skipped";
  }
  return "unknown";
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

class File {
 public:
  File(const std::string& path, ReportFiles& files) : path_(path), out_(path) {
    if (!out_) throw StoreError("cannot write report file '" + path + "'");
    files.files.push_back(path);
  }
  template <typename... Args>
  void Print(fmt::format_string<Args...> f, Args&&... args) {
    out_ << fmt::format(f, std::forward<Args>(args)...);
  }
  ~File() noexcept(false) {
    out_.flush();
    if (!out_) throw StoreError("writing report file '" + path_ + "' failed (disk full?)");
  }

 private:
  std::string path_;
  std::ofstream out_;
};
// Variable names: the study's, else x0, x1, ... (a store whose config no longer parses).
std::vector<std::string> VariableNames(const ResultStore& store, const StudySpec* spec) {
  std::size_t dims = 0;
  for (const auto& e : store.evaluations()) dims = std::max(dims, e.point.size());
  std::vector<std::string> names;
  for (std::size_t i = 0; i < dims; ++i) {
    names.push_back(spec && i < spec->design.variables.size() ? spec->design.variables[i].name
                                                               : fmt::format("x{}", i));
  }
  return names;
}

// A number in full precision (the shortest text that reads back to the same double); an empty
// field for NaN (a metric an evaluation did not report, the objective of a failed one), which
// pandas and spreadsheets read as missing.
std::string CsvNumber(double value) {
  return std::isnan(value) ? std::string() : fmt::format("{}", value);
}

// The metric columns of the CSV tables: every metric any replicate reported (name order), each
// with its unit in its column name (report_stats::MetricColumn) from the test's MetricInfos();
// bare names where the study's test is unknown.
struct MetricColumns {
  std::vector<std::string> metrics;
  std::vector<std::string> columns;
};

MetricColumns MetricColumnsOf(const ResultStore& store, const StudySpec* spec,
                              std::set<std::string> used) {
  std::map<std::string, std::string> units;
  if (spec) {
    if (const auto test = MakeVirtualTest(spec->test.name)) {
      for (const MetricInfo& info : test->MetricInfos()) units[info.name] = info.unit;
    }
  }
  MetricColumns result;
  result.metrics = report_stats::MetricNames(store);
  for (const std::string& metric : result.metrics) {
    const auto unit = units.find(metric);
    result.columns.push_back(report_stats::UniqueColumn(
        report_stats::MetricColumn(metric, unit == units.end() ? "" : unit->second), "metric",
        used));
  }
  return result;
}

void WriteEvaluationsCsv(const ResultStore& store, const StudySpec* spec,
                         const std::vector<std::string>& names, const std::string& directory,
                         ReportFiles& result) {
  const auto& evaluations = store.evaluations();
  const std::size_t dims = names.size();
  std::set<std::string> used = {"index", "phase", "objective", "std_dev", "std_error",
                                "replicates", "status", "wall_seconds", "message"};
  std::vector<std::string> variable_columns;
  for (const auto& n : names) variable_columns.push_back(report_stats::UniqueColumn(n, "variable", used));
  const MetricColumns metrics = MetricColumnsOf(store, spec, used);
  File csv(directory + "/evaluations.csv", result);
  csv.Print("index,phase");
  for (const auto& n : variable_columns) csv.Print(",{}", CsvField(n));
  csv.Print(",objective,std_dev,std_error,replicates,status,wall_seconds,message");
  for (const auto& c : metrics.columns) csv.Print(",{}", CsvField(c));
  csv.Print("\n");
  for (const auto& e : evaluations) {
    csv.Print("{},{}", e.index, CsvField(e.phase));
    for (std::size_t i = 0; i < dims; ++i) {
      if (i < e.labels.size() && !e.labels[i].empty()) {
        csv.Print(",{}", CsvField(e.labels[i]));
      } else {
        csv.Print(",{}", i < e.point.size() ? CsvNumber(e.point[i]) : "");
      }
    }
    csv.Print(",{},{},{},{},{},{},{}", CsvNumber(e.objective), CsvNumber(e.std_dev),
              CsvNumber(e.std_error), e.replicates.size(), StatusName(e.status),
              CsvNumber(e.wall_seconds), CsvField(e.message));
    // The mean over the replicates that succeeded and reported it (report_stats::Of).
    for (const auto& m : metrics.metrics) csv.Print(",{}", CsvNumber(report_stats::Of(e, m).mean));
    csv.Print("\n");
  }
}

void WriteReplicatesCsv(const ResultStore& store, const StudySpec* spec,
                        const std::string& directory, ReportFiles& result) {
  const auto& evaluations = store.evaluations();
  const MetricColumns metrics = MetricColumnsOf(
      store, spec,
      {"evaluation", "replicate", "seed", "value", "status", "wall_seconds", "message"});
  File csv(directory + "/replicates.csv", result);
  csv.Print("evaluation,replicate,seed,value,status,wall_seconds,message");
  for (const auto& c : metrics.columns) csv.Print(",{}", CsvField(c));
  csv.Print("\n");
  for (const auto& e : evaluations) {
    for (std::size_t r = 0; r < e.replicates.size(); ++r) {
      const auto& rep = e.replicates[r];
      csv.Print("{},{},{},{},{},{},{}", e.index, r, rep.seed, CsvNumber(rep.value),
                StatusName(rep.status), CsvNumber(rep.wall_seconds), CsvField(rep.message));
      for (const auto& m : metrics.metrics) {
        const auto it = rep.metrics.find(m);
        csv.Print(",{}", it == rep.metrics.end() ? "" : CsvNumber(it->second));
      }
      csv.Print("\n");
    }
  }
}

void WriteRankedEvaluations(const ResultStore& store, const std::vector<std::string>& names,
                            bool maximize, const std::string& directory, ReportFiles& result) {
  const auto& evaluations = store.evaluations();
  const std::size_t dims = names.size();
  File md(directory + "/evaluations.md", result);
  md.Print("# Evaluations of {}, ranked by objective ({})\n\n", store.study_name(),
           maximize ? "largest first" : "smallest first");
  std::vector<std::size_t> order(evaluations.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto& ea = evaluations[a];
    const auto& eb = evaluations[b];
    if ((ea.status == EvaluationStatus::kOk) != (eb.status == EvaluationStatus::kOk)) {
      return ea.status == EvaluationStatus::kOk;
    }
    return maximize ? ea.objective > eb.objective : ea.objective < eb.objective;
  });
  md.Print("| rank | evaluation | phase |");
  for (const auto& n : names) md.Print(" {} |", n);
  md.Print(" objective | std. error | replicates | status |\n|---|---|---|");
  for (std::size_t i = 0; i < dims; ++i) md.Print("---|");
  md.Print("---|---|---|---|\n");
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& e = evaluations[order[k]];
    md.Print("| {} | {} | {} |", k + 1, e.index, e.phase);
    for (std::size_t i = 0; i < dims; ++i) {
      if (i < e.labels.size() && !e.labels[i].empty()) {
        md.Print(" {} |", e.labels[i]);
      } else {
        md.Print(" {:.6g} |", i < e.point.size() ? e.point[i] : 0.0);
      }
    }
    md.Print(" {:.6g} | {:.3g} | {} | {} |\n", e.objective, e.std_error, e.replicates.size(),
             StatusName(e.status));
  }
}

void WriteSummary(const ResultStore& store, const StudySpec* spec,
                  const std::vector<std::string>& names, const std::string& directory,
                  ReportFiles& result) {
  const auto& evaluations = store.evaluations();
  File md(directory + "/summary.md", result);
  md.Print("# Study {}\n\n", store.study_name());
  if (!result.study_finished) {
    md.Print("**The study has not finished** (still running, or interrupted: resume it with "
             "`interlock run CONFIG --resume`). These tables show the {} evaluations stored so "
             "far.\n\n",
             evaluations.size());
  }
  const Provenance p = store.provenance();
  md.Print("| | |\n|---|---|\n");
  if (spec) {
    md.Print("| kind | {} |\n| virtual test | {} |\n", ToString(spec->kind), spec->test.name);
  }
  md.Print("| evaluations | {} |\n| program | {} ({}, {}) |\n| host, threads | {}, {} |\n",
           evaluations.size(), p.program_version, p.git_revision, p.build_type, p.host,
           p.threads);
  md.Print("| started | {} |\n| finished | {} |\n\n", p.started,
           p.finished.empty() ? "-" : p.finished);
  const std::int64_t best = store.best_index();
  if (best >= 0 && best < static_cast<std::int64_t>(evaluations.size())) {
    const auto& e = evaluations[static_cast<std::size_t>(best)];
    md.Print("## Best point (evaluation {})\n\n| variable | value |\n|---|---|\n", e.index);
    for (std::size_t i = 0; i < e.point.size(); ++i) {
      if (i < e.labels.size() && !e.labels[i].empty()) {
        md.Print("| {} | {} |\n", names[i], e.labels[i]);
      } else {
        md.Print("| {} | {:.8g} |\n", names[i], e.point[i]);
      }
    }
    md.Print("\nObjective {:.8g} (standard deviation {:.3g}, standard error {:.3g} over {} "
             "replicates)\n",
             e.objective, e.std_dev, e.std_error, e.replicates.size());
    if (spec && spec->kind == StudyKind::kCalibrate && !spec->calibrate.targets.empty()) {
      md.Print("{}", CalibrationReportMarkdown(*spec, evaluations, best));
    } else if (spec && spec->kind == StudyKind::kCalibrate) {
      const double target = spec->calibrate.target;
      const double achieved = e.objective;
      md.Print("\n## Calibration\n\n| metric | target | achieved | relative error | tolerance "
               "| evaluations |\n|---|---|---|---|---|---|\n| {} | {:.6g} | {:.6g} | {:.3e} | "
               "{:.3g} | {} |\n",
               spec->calibrate.metric, target, achieved, std::abs(achieved - target) / std::abs(target),
               spec->calibrate.tolerance_rel, evaluations.size());
    }
  } else {
    md.Print("No successful evaluation yet.\n");
  }
  bool heading = false;
  for (const auto& e : evaluations) {
    if (e.status != EvaluationStatus::kFailed) continue;
    if (!heading) md.Print("\n## Failed evaluations\n\n| evaluation | reason |\n|---|---|\n");
    heading = true;
    std::string reason = e.message;
    for (char& c : reason) {
      if (c == '|' || c == '\n') c = ' ';
    }
    md.Print("| {} | {} |\n", e.index, reason);
  }
}

}  // namespace

ReportFiles WriteReportTables(const ResultStore& store, const StudySpec* spec,
                              const std::string& directory) {
  ReportFiles result;
  result.directory = directory;
  result.study_finished = store.finished();
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw StoreError("cannot create report directory '" + directory + "': " + ec.message());
  const std::vector<std::string> names = VariableNames(store, spec);
  WriteEvaluationsCsv(store, spec, names, directory, result);
  WriteReplicatesCsv(store, spec, directory, result);
  const bool maximize = spec && spec->objective &&
                        spec->objective->sense == ObjectiveSense::kMaximize;
  WriteRankedEvaluations(store, names, maximize, directory, result);
  WriteSummary(store, spec, names, directory, result);
  // The test's own tables read what each evaluation ran with from its record (resolved
  // options), the study's structure (variables, kind, objective) from `spec`.
  if (spec && spec->test.name == "cyclic_plate") {
    WriteCyclicTable(store, *spec, directory, result);
    WriteFidelityCheck(store, *spec, directory, result);
  }
  if (spec && spec->kind == StudyKind::kOptimize) {
    WriteOptimizationReport(store, *spec, directory, result);
  }
  if (spec) WriteStudyPlots(store, *spec, directory, result);
  WriteHtmlReport(store, spec, directory, result);
  return result;
}

void WriteChartFile(const plots::Chart& chart, const std::string& path, ReportFiles& files) {
  try {
    plots::WriteSvg(chart, path);
  } catch (const std::runtime_error& e) {
    throw StoreError(e.what());
  }
  files.files.push_back(path);
}

}  // namespace interlock
