#include "app/study_report.h"

#include <vector>

#include "study/config/config_file.h"
#include "study/config/study_parser.h"

namespace interlock {

std::optional<StudySpec> StoredStudy(const ResultStore& store) {
  try {
    std::vector<ConfigIssue> issues;
    StudySpec spec = ParseStudy(ParseConfigText(store.config_text()), issues);
    if (issues.empty()) return spec;
  } catch (const std::exception&) {
    // Not JSON: no study.
  }
  return std::nullopt;
}

ReportFiles WriteReportTables(const ResultStore& store, const std::string& directory) {
  const std::optional<StudySpec> spec = StoredStudy(store);
  return WriteReportTables(store, spec ? &*spec : nullptr, directory);
}

}  // namespace interlock
