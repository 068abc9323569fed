// `interlock run`, `interlock check` and `interlock report`: the study commands.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "reports/tables.h"
#include "study/cli/commands.h"
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/runner/mpi_session.h"
#include "study/runner/study_runner.h"
#include "study/runner/task_runner.h"

namespace interlock::cli {
namespace {

struct RunArgs {
  std::string config;
  std::string out;
  bool resume = false;
  bool force = false;
  bool quiet = false;
};

// Parses and validates a study file; prints every issue and exits 2 on any.
StudySpec LoadOrExit(const std::string& path, std::string& text) {
  try {
    LoadedConfig loaded = LoadConfigFile(path);
    text = loaded.text;
    std::vector<ConfigIssue> issues;
    StudySpec spec = ParseStudy(loaded.document, issues);
    if (!issues.empty()) throw ConfigError(path, issues);
    return spec;
  } catch (const ConfigError& e) {
    fmt::print(stderr, "{}\n", e.what());
    throw ExitCode{kExitBadInput};
  }
}

void Run(const RunArgs& a, MpiSession* mpi) {
  if (a.resume && a.force) {
    fmt::print(stderr, "error: --resume and --force exclude each other\n");
    throw ExitCode{kExitBadInput};
  }
  std::string text;
  const StudySpec spec = LoadOrExit(a.config, text);
  RunnerOptions options;
  options.out_dir = a.out.empty() ? "results/" + spec.name : a.out;
  options.mode = a.resume ? OpenMode::kResume : (a.force ? OpenMode::kForce : OpenMode::kCreate);
  options.quiet = a.quiet;
  std::unique_ptr<TaskRunner> mpi_runner = mpi ? mpi->MakeTaskRunner() : nullptr;
  options.task_runner = mpi_runner.get();
  StudyOutcome outcome;
  try {
    outcome = RunStudy(spec, text, options);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "{}: {}\n", a.config, e.what());
    throw ExitCode{kExitBadInput};
  } catch (const StoreError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    throw ExitCode{kExitBadInput};
  }
  const std::unique_ptr<ResultStore> store = ResultStore::OpenReadOnly(outcome.store_path);
  const ReportFiles report = WriteReportTables(*store, options.out_dir + "/report");
  if (!a.quiet) {
    fmt::print("{}: {} evaluations ({} computed, {} from the store) in {:.2f} s\n", spec.name,
               outcome.evaluations, outcome.computed, outcome.reused, outcome.wall_seconds);
    if (!outcome.termination.empty()) fmt::print("search: {}\n", outcome.termination);
    if (outcome.best_index >= 0) {
      std::string point;
      for (std::size_t i = 0; i < outcome.best_point.size(); ++i) {
        point += fmt::format("{}{} = {:.6g}", i ? ", " : "", spec.design.variables[i].name,
                             outcome.best_point[i]);
      }
      fmt::print("best: {:.8g} at evaluation {}{}{}\n", outcome.best_value, outcome.best_index,
                 point.empty() ? "" : ": ", point);
    }
    fmt::print("results: {}\nreport: {}/summary.md\n", outcome.store_path, report.directory);
  }
}

void Check(const std::string& path) {
  std::string text;
  const StudySpec spec = LoadOrExit(path, text);
  fmt::print("{}: valid {} study '{}' ({} design variables, test '{}')\n", path,
             ToString(spec.kind), spec.name, spec.design.variables.size(), spec.test.name);
}

void Report(const std::string& path, const std::string& out) {
  std::unique_ptr<ResultStore> store;
  try {
    store = ResultStore::OpenReadOnly(path);
  } catch (const StoreError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    throw ExitCode{kExitBadInput};
  }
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
  CLI::App* run = app.add_subcommand("run", "Run a study (JSON config) and write DIR/results.h5 and DIR/report/");
  run->add_option("CONFIG", run_args->config, "Study config (JSON)")->required();
  run->add_option("--out", run_args->out, "Output directory (default: results/<study name>)");
  run->add_flag("--resume", run_args->resume,
                "Continue the study stored in the output directory; finished evaluations are not recomputed");
  run->add_flag("--force", run_args->force, "Replace whatever the output directory holds");
  run->add_flag("--quiet", run_args->quiet, "No progress line or summary");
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
