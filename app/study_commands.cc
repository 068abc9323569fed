// `interlock run`, `interlock check` and `interlock report`: the study commands.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "app/stop_signals.h"
#include "app/store_errors.h"
#include "app/suite.h"
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/protocols/registry.h"
#include "study/runner/design_space_check.h"
#include "study/runner/mpi_session.h"
#include "study/runner/multi_target_calibration.h"
#include "app/study_report.h"
#include "study/runner/study_runner.h"
#include "study/runner/task_runner.h"
#include "study/store/evaluation_cache.h"

namespace interlock::cli {
namespace {

struct RunArgs {
  std::string config;
  std::string out;
  bool resume = false;
  bool force = false;
  bool quiet = false;
  int jobs = 1;
  MpiOptions mpi;  // --worker-timeout, --task-deadline
  CacheArgs cache;  // --cache, --no-cache
};

// Adds to `issues` the test's issues (CheckTestParameters) of a study whose parse found some
// but left it whole, so that one pass lists a misspelt key, a bad bound and a bad test
// parameter together. A variable's bad path is listed once (the parser's wording).
void AddTestIssues(const StudySpec& spec, std::vector<ConfigIssue>& issues) {
  std::vector<ConfigIssue> more;
  try {
    // A multi-target calibration's tests are its targets' (multi_target_calibration.h).
    more = spec.calibrate.targets.empty() ? CheckTestParameters(spec)
                                          : CheckCalibrationTargets(spec);
  } catch (const std::exception&) {
    return;  // a document the parser refused may not hold the shapes the test checks read
  }
  const std::size_t parsed = issues.size();
  for (ConfigIssue& issue : more) {
    bool listed = false;
    for (std::size_t k = 0; k < parsed && !listed; ++k) {
      listed = issues[k].pointer == issue.pointer &&
               (issues[k].rule == issue.rule || issue.pointer.ends_with("/path"));
    }
    if (!listed) issues.push_back(std::move(issue));
  }
}

// Parses and validates a study file; prints every issue and exits 2 on any.
StudySpec LoadOrExit(const std::string& path, std::string& text) {
  try {
    LoadedConfig loaded = LoadConfigFile(path);
    text = loaded.text;
    std::vector<ConfigIssue> issues;
    bool whole = false;
    StudySpec spec = ParseStudy(loaded.document, issues, &whole);
    if (!issues.empty()) {
      if (whole) AddTestIssues(spec, issues);
      throw ConfigError(path, issues);
    }
    return spec;
  } catch (const ConfigError& e) {
    fmt::print(stderr, "{}\n", e.what());
    throw ExitCode{kExitBadInput};
  }
}

// A design variable's value as a person reads it: a categorical variable's point is its
// choice's index, so the choice itself is printed.
std::string ValueText(const VariableSpec& v, double x, int digits) {
  const auto choice = static_cast<std::size_t>(std::llround(x));
  if (v.kind == VariableKind::kCategorical && choice < v.choices.size()) {
    return v.choices[choice].dump();
  }
  return fmt::format("{:.{}g}", x, digits);
}

// How to continue a study stopped by a signal or an I/O failure.
std::string ResumeCommand(const std::string& config, const std::string& out_dir) {
  return "interlock run " + config + " --resume --out " + out_dir;
}

StudyRow RunOne(const std::string& config, const std::string& out, const RunArgs& a,
                MpiSession* mpi) {
  std::string text;
  StudyRow row;
  row.spec = LoadOrExit(config, text);
  const StudySpec& spec = row.spec;
  RunnerOptions options;
  options.out_dir = out.empty() ? "results/" + spec.name : out;
  options.mode = a.resume ? OpenMode::kResume : (a.force ? OpenMode::kForce : OpenMode::kCreate);
  options.quiet = a.quiet;
  options.jobs = a.jobs;
  options.cache_dir = CacheDirectory(a.cache);
  std::unique_ptr<TaskRunner> mpi_runner = mpi ? mpi->MakeTaskRunner(a.mpi) : nullptr;
  options.task_runner = mpi_runner.get();
  StudyOutcome& outcome = row.outcome;
  SetResumeHint(ResumeCommand(config, options.out_dir));
  try {
    outcome = RunStudy(spec, text, options);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "{}: {}\n", config, e.what());
    throw ExitCode{kExitBadInput};
  } catch (const StoreError& e) {
    throw ExitCode{ReportStoreError(e, ResumeCommand(config, options.out_dir))};
  } catch (const WorkerLostError& e) {
    // The store is closed by now (journal synced, results.h5 checkpointed); a stopped rank
    // cannot finalize, so every rank ends here.
    fmt::print(stderr, "error: {}: {}\n", spec.name, e.what());
    if (mpi) mpi->AbortJob(kExitRunFailed);
    throw ExitCode{kExitRunFailed};
  } catch (const EvaluationCacheError& e) {
    // A damaged cache entry: the study stops (evaluation_cache.h); what it stored so far stays.
    fmt::print(stderr, "error: {}: {}\n", spec.name, e.what());
    if (mpi) mpi->AbortJob(kExitRunFailed);
    throw ExitCode{kExitRunFailed};
  }
  const std::unique_ptr<ResultStore> store = ResultStore::OpenReadOnly(outcome.store_path);
  const ReportFiles report = WriteReportTables(*store, &spec, options.out_dir + "/report");
  if (!a.quiet) {
    fmt::print("{}: {} evaluations ({} computed, {} from the store) in {:.2f} s\n", spec.name,
               outcome.evaluations, outcome.computed, outcome.reused, outcome.wall_seconds);
    if (outcome.replicates_reused > 0) {
      fmt::print("resumed: {} replicate(s) of evaluations the earlier session left incomplete "
                 "came from the store\n",
                 outcome.replicates_reused);
    }
    if (outcome.replicates_from_cache > 0) {
      fmt::print("from cache: {} replicate(s) taken from the evaluation cache {}\n",
                 outcome.replicates_from_cache, options.cache_dir);
    }
    if (!outcome.termination.empty()) fmt::print("search: {}\n", outcome.termination);
    if (outcome.best_index >= 0) {
      std::string point;
      for (std::size_t i = 0; i < outcome.best_point.size(); ++i) {
        const VariableSpec& v = spec.design.variables[i];
        point += fmt::format("{}{} = {}", i ? ", " : "", v.name,
                             ValueText(v, outcome.best_point[i], 6));
      }
      fmt::print("best: {:.8g} at evaluation {}{}{}\n", outcome.best_value, outcome.best_index,
                 point.empty() ? "" : ": ", point);
    }
    fmt::print("results: {}\nreport: {}/summary.md\n", outcome.store_path, report.directory);
  }
  // Failed evaluations are results too (the store keeps them), but a study whose runs failed
  // must not look like one that merely has nothing to show: name them and the first reason.
  std::int64_t failed = 0;
  const EvaluationRecord* first_failure = nullptr;
  for (const EvaluationRecord& e : store->evaluations()) {
    if (e.status != EvaluationStatus::kFailed) continue;
    ++failed;
    if (!first_failure) first_failure = &e;
  }
  row.all_failed = failed > 0 && failed == static_cast<std::int64_t>(store->evaluations().size());
  if (first_failure) {
    std::fflush(stdout);  // after the lines above, also when both go to one pipe
    fmt::print(stderr, "{}: {} of {} evaluations failed; evaluation {}: {}\n", spec.name, failed,
               store->evaluations().size(), first_failure->index, first_failure->message);
  }
  if (spec.kind == StudyKind::kCalibrate && !outcome.target_met) {
    fmt::print(stderr, "{}: {}\n", spec.name, outcome.termination);
  }
  return row;
}

// Exit status 1 for a study: a calibration that did not meet its target, or a study none of
// whose evaluations succeeded (a sweep with some failed points is a result).
bool DidNotDoItsJob(const StudyRow& row) {
  return row.all_failed || (row.spec.kind == StudyKind::kCalibrate && !row.outcome.target_met);
}

void Run(const RunArgs& a, MpiSession* mpi) {
  if (a.resume && a.force) {
    fmt::print(stderr, "error: --resume and --force exclude each other\n");
    throw ExitCode{kExitBadInput};
  }
  SuiteSpec suite;
  if (!LoadSuiteOrExit(a.config, suite)) {
    const StudyRow row = RunOne(a.config, a.out, a, mpi);
    if (DidNotDoItsJob(row)) throw ExitCode{kExitRunFailed};
    return;
  }
  // A suite: each member study in OUT/<member name>, then one table over all of them.
  const std::string out = a.out.empty() ? "results/" + suite.name : a.out;
  // Every member is checked before the first one runs: a typo in the last member must not
  // surface hours into the suite.
  std::vector<std::string> member_names;
  for (const std::string& member : suite.studies) {
    std::string text;
    member_names.push_back(LoadOrExit(member, text).name);
  }
  std::vector<StudyRow> rows;
  for (std::size_t k = 0; k < suite.studies.size(); ++k) {
    rows.push_back(RunOne(suite.studies[k], out + "/" + member_names[k], a, mpi));
  }
  std::filesystem::create_directories(out);
  const std::string table = SuiteTable(suite, rows);
  WriteTextFile(out + "/summary.md", table);
  if (!a.quiet) fmt::print("\n{}\nsuite report: {}/summary.md\n", table, out);
  for (const StudyRow& row : rows) {
    if (DidNotDoItsJob(row)) throw ExitCode{kExitRunFailed};
  }
}

// The points the study will run whatever its search does, with the test's "estimated_*"
// figures: the sizes of the runs before any of them starts.
void PrintPlannedPoints(const StudySpec& spec) {
  const std::vector<PlannedPoint> planned = PlannedPoints(spec);
  if (planned.empty() || planned.front().estimates.empty()) return;
  std::vector<std::string> columns;
  for (const auto& [name, value] : planned.front().estimates) {
    if (name.rfind("estimated_", 0) == 0) columns.push_back(name);
  }
  fmt::print("planned points (before the search adapts) and the test's estimates:\n");
  std::string header = "  phase";
  for (const VariableSpec& v : spec.design.variables) header += "  " + v.name;
  for (const std::string& c : columns) header += "  " + c;
  fmt::print("{}\n", header);
  // A sweep may plan thousands of points: show the first ones, then the totals.
  constexpr std::size_t kRowsShown = 40;
  double total_cost = 0.0;
  bool have_cost = false;
  for (const PlannedPoint& p : planned) {
    if (const auto it = p.estimates.find("estimated_cost"); it != p.estimates.end()) {
      total_cost += it->second;
      have_cost = true;
    }
  }
  for (std::size_t k = 0; k < planned.size(); ++k) {
    if (k == kRowsShown) {
      fmt::print("  ... and {} more points\n", planned.size() - kRowsShown);
      break;
    }
    const PlannedPoint& p = planned[k];
    std::string line = "  " + p.phase;
    for (std::size_t i = 0; i < p.point.size() && i < spec.design.variables.size(); ++i) {
      line += "  " + ValueText(spec.design.variables[i], p.point[i], 4);
    }
    for (const std::string& c : columns) {
      const auto it = p.estimates.find(c);
      line += it == p.estimates.end() ? "  -" : fmt::format("  {:.4g}", it->second);
    }
    if (!p.skipped_because.empty()) line += "  skipped: " + p.skipped_because;
    fmt::print("{}\n", line);
  }
  if (const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
      have_cost && test) {
    const double runs = static_cast<double>(std::max(1, spec.replicates.count));
    fmt::print("estimated_cost of these points: {:.3g} {} per replicate, {:.3g} for {} "
               "replicate(s) on one core\n",
               total_cost, test->EstimatedCostUnit(), total_cost * runs, spec.replicates.count);
  }
}

void Check(const std::string& path) {
  SuiteSpec suite;
  if (LoadSuiteOrExit(path, suite)) {
    for (const std::string& member : suite.studies) Check(member);
    fmt::print("{}: valid suite '{}' of {} studies\n", path, suite.name, suite.studies.size());
    return;
  }
  std::string text;
  const StudySpec spec = LoadOrExit(path, text);
  try {
    CheckBeforeRun(spec);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "{}\n", ConfigError(path, e.issues()).what());
    throw ExitCode{kExitBadInput};
  }
  fmt::print("{}: valid {} study '{}' ({} design variables, test '{}')\n", path,
             ToString(spec.kind), spec.name, spec.design.variables.size(), spec.test.name);
  PrintPlannedPoints(spec);
}

void Report(const std::string& path, const std::string& out) {
  std::unique_ptr<ResultStore> store;
  try {
    store = ResultStore::OpenReadOnly(path);
  } catch (const StoreError& e) {
    throw ExitCode{ReportStoreError(e, "")};
  }
  if (!store->open_note().empty()) fmt::print(stderr, "{}\n", store->open_note());
  const std::filesystem::path dir =
      out.empty() ? std::filesystem::path(store->path()).parent_path() / "report"
                  : std::filesystem::path(out);
  const ReportFiles report = WriteReportTables(*store, dir.string());
  if (!report.study_finished) {
    fmt::print("note: the study has not finished; the report shows the {} evaluations stored "
               "so far\n",
               store->evaluations().size());
  }
  for (const std::string& f : report.files) fmt::print("{}\n", f);
}

}  // namespace

void AddStudyCommands(CLI::App& app, MpiSession* mpi) {
  auto run_args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run", "Run a study (JSON config) and write DIR/results.h5 and DIR/report/; a suite config "
             "(\"kind\": \"suite\") runs its member studies into DIR/<member>/ and writes "
             "DIR/summary.md");
  run->add_option("CONFIG", run_args->config, "Study or suite config (JSON)")->required();
  run->add_option("--out", run_args->out, "Output directory (default: results/<study name>)");
  run->add_flag("--resume", run_args->resume,
                "Continue the study stored in the output directory; finished evaluations are not recomputed");
  run->add_flag("--force", run_args->force, "Replace whatever the output directory holds");
  run->add_flag("--quiet", run_args->quiet, "No progress line or summary");
  run->add_option("--jobs", run_args->jobs,
                  "Test runs at a time in this process, one thread each (replicates and design "
                  "points of a batch run side by side; under mpirun each rank runs one)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  // Seconds >= 0, said in those words (CLI11's NonNegativeNumber names DBL_MAX in full).
  const CLI::Validator seconds(
      [](std::string& text) -> std::string {
        try {
          const double v = std::stod(text);
          if (std::isfinite(v) && v >= 0.0) return "";
        } catch (const std::exception&) {
        }
        return "must be a number of seconds >= 0 (0: off), not '" + text + "'";
      },
      "SECONDS");
  run->add_option("--worker-timeout", run_args->mpi.worker_timeout_s,
                  "Under mpirun: a worker rank silent this long (SECONDS; a worker sends a "
                  "heartbeat every 2 s, or a quarter of this if less, while a run lasts) is taken "
                  "for stopped or hung, and the study stops with exit status 1, keeping what "
                  "finished (then --resume); 0: wait forever")
      ->check(seconds)
      ->capture_default_str();
  run->add_option("--task-deadline", run_args->mpi.task_deadline_s,
                  "Under mpirun: a single run lasting longer than this (SECONDS) stops the study "
                  "the same way, heartbeats or not; 0: no deadline")
      ->check(seconds)
      ->capture_default_str();
  AddCacheFlags(run, run_args->cache);
  run->callback([run_args, mpi] { Run(*run_args, mpi); });

  auto check_path = std::make_shared<std::string>();
  CLI::App* check = app.add_subcommand("check", "Validate a study config without running it (all errors at once)");
  check->add_option("CONFIG", *check_path, "Study config (JSON)")->required();
  check->callback([check_path] { Check(*check_path); });

  auto report_path = std::make_shared<std::string>();
  auto report_out = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand("report", "Write the report tables of a result store");
  report->add_option("STORE", *report_path, "DIR/results.h5 (or DIR)")->required();
  report->add_option("--out", *report_out, "Report directory (default: DIR/report)");
  report->callback([report_path, report_out] { Report(*report_path, *report_out); });
}

}  // namespace interlock::cli
