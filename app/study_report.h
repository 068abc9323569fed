// The report of a result store with its study read from the config text the store keeps: the
// one place that parses a stored config for the reports, so that reports/ depends on the
// store and the StudySpec alone (not on the config parser), and a store whose config no
// longer parses still gets the tables its records give.
#pragma once

#include <optional>
#include <string>

#include "reports/tables.h"
#include "study/config/study_spec.h"
#include "study/store/result_store.h"

namespace interlock {

// The study of the store's config text; nullopt when it does not parse (a store written by an
// Interlock whose configs this one refuses, or no config at all).
std::optional<StudySpec> StoredStudy(const ResultStore& store);

// WriteReportTables with StoredStudy(store).
ReportFiles WriteReportTables(const ResultStore& store, const std::string& directory);

}  // namespace interlock
