// Helpers the study-runner tests share: a fresh temporary directory per test and process, a
// study config parsed with every issue reported as a test failure, and a quiet run of one.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/runner/study_runner.h"

namespace interlock::test {

// TMP/interlock-runner-NAME-PID, emptied.
inline std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("interlock-runner-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

inline StudySpec Parse(const std::string& text) {
  std::vector<ConfigIssue> issues;
  StudySpec spec = ParseStudy(ParseConfigText(text), issues);
  EXPECT_TRUE(issues.empty()) << (issues.empty() ? "" : issues.front().ToString());
  return spec;
}

// Runs the study `text` quietly into `dir`, `jobs` test runs at a time.
inline StudyOutcome RunText(const std::string& text, const std::string& dir,
                            OpenMode mode = OpenMode::kCreate, int jobs = 1) {
  RunnerOptions o;
  o.out_dir = dir;
  o.mode = mode;
  o.jobs = jobs;
  o.quiet = true;
  return RunStudy(Parse(text), text, o);
}

}  // namespace interlock::test
