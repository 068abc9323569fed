// Suites: one config that runs several studies and tabulates them together, e.g. the rib
// calibration of every geogrid product (configs/calibrate-geogrids.json):
//
//   {"name": "calibrate-geogrids", "kind": "suite", "description": "...",
//    "studies": ["calibrate-tx130s.json", "calibrate-tx140.json", "calibrate-tx190l.json"]}
//
// Member paths are relative to the suite file. Each member runs as if given to `interlock run`
// alone, into OUT/<member name>/ (so --resume resumes each one); the suite then writes
// OUT/summary.md with one row per member: product, metric (the objective's, the calibration's,
// or for a study without either the test's first metric), target, achieved (that metric at the
// best evaluation), relative error, the parameters found and the evaluations used.
#pragma once

#include <string>
#include <vector>

#include "study/config/study_spec.h"
#include "study/runner/study_runner.h"

namespace interlock::cli {

struct SuiteSpec {
  std::string name;
  std::string description;
  std::vector<std::string> studies;  // paths, resolved against the suite file's folder
};

// False when `path` is not a suite (a study: the caller loads it as one). For a suite with
// errors, prints each (JSON path, value, rule) and exits with status 2.
bool LoadSuiteOrExit(const std::string& path, SuiteSpec& suite);

struct StudyRow {
  StudySpec spec;
  StudyOutcome outcome;
  bool all_failed = false;  // it ran evaluations and none succeeded (exit status 1)
};

// The suite's markdown table.
std::string SuiteTable(const SuiteSpec& suite, const std::vector<StudyRow>& rows);

void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace interlock::cli
