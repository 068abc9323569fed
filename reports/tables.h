// Report tables of a study, from its result store (DESIGN.md: reports/ reads only the store;
// the study's structure comes parsed by the caller, the options each evaluation ran with from
// its record): DIR/report/evaluations.csv (every evaluation, one row each: every design variable
// by name, the objective, status, replicate count and the mean of every metric over the
// replicates that succeeded), evaluations.md (ranked), replicates.csv (every replicate's seed,
// value, status, message and metrics) and summary.md (the study, the best point, calibration
// target vs achieved, how the search ended). The CSV columns are in docs/results-layout.md.
#pragma once

#include <string>
#include <vector>

#include "study/config/study_spec.h"
#include "study/store/result_store.h"

namespace interlock {

namespace plots {
struct Chart;
}

struct ReportFiles {
  std::string directory;
  std::vector<std::string> files;
  bool study_finished = true;  // false: the store holds a study still running or interrupted
};

// Writes the tables into `directory` (created if missing). Throws StoreError on I/O failure.
// `spec` is the study the store holds (its variables' names, kind, objective), read by the
// caller (app/study_report.h reads it from the store's config text); null when it is
// unknown: then the tables the store alone gives (evaluations, replicates, summary, HTML). What
// each evaluation ran with comes from its record (its resolved options), not from `spec`.
ReportFiles WriteReportTables(const ResultStore& store, const StudySpec* spec,
                              const std::string& directory);

// Writes `chart` as the SVG file `path` and lists it in `files` (every plot of the report goes
// through here). Throws StoreError when it cannot be written.
void WriteChartFile(const plots::Chart& chart, const std::string& path, ReportFiles& files);

}  // namespace interlock
