// Report tables of a study, from its result store alone (DESIGN.md: reports/ reads only the
// store): DIR/report/evaluations.csv (every evaluation, one row each), evaluations.md (ranked),
// replicates.csv (every replicate's seed, value and status) and summary.md (the study, the best
// point, calibration target vs achieved, how the search ended).
#pragma once

#include <string>
#include <vector>

#include "study/store/result_store.h"

namespace interlock {

struct ReportFiles {
  std::string directory;
  std::vector<std::string> files;
  bool study_finished = true;  // false: the store holds a study still running or interrupted
};

// Writes the tables into `directory` (created if missing). Throws StoreError on I/O failure.
ReportFiles WriteReportTables(const ResultStore& store, const std::string& directory);

}  // namespace interlock
