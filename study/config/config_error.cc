#include "study/config/config_error.h"

namespace interlock {
namespace {

// what(): the file on the first line, then one issue per line, so that a terminal shows them
// all without any formatting by the caller.
std::string JoinIssues(const std::string& file, const std::vector<ConfigIssue>& issues) {
  std::string text = file.empty() ? std::string("invalid config") : "invalid config " + file;
  text += " (" + std::to_string(issues.size()) + (issues.size() == 1 ? " issue)" : " issues)");
  text += ':';
  for (const ConfigIssue& issue : issues) {
    text += "\n  ";
    text += issue.ToString();
  }
  return text;
}

}  // namespace

std::string ConfigIssue::ToString() const {
  // The document root has the empty pointer; print it as "/" would be wrong (that names the
  // key ""), so it is spelled out.
  std::string text = pointer.empty() ? std::string("(document)") : pointer;
  if (!value.empty()) text += " = " + value;
  text += ": " + rule;
  return text;
}

ConfigError::ConfigError(std::string file, std::vector<ConfigIssue> issues)
    : std::runtime_error(JoinIssues(file, issues)),
      file_(std::move(file)),
      issues_(std::move(issues)) {}

}  // namespace interlock
