#include "study/config/config_error.h"

#include "study/text/json_text.h"

namespace interlock {
namespace {

// what(): the file on the first line, then one issue per line, so that a terminal shows them
// all without any formatting by the caller.
std::string JoinIssues(const std::string& file, const std::vector<ConfigIssue>& issues) {
  // Values, pointers and paths are the user's and may be of any length: each is cut so that
  // one issue stays one readable line.
  std::string text =
      file.empty() ? std::string("invalid config") : "invalid config " + CutText(file, 200);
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
  std::string text = pointer.empty() ? std::string("(document)") : CutText(pointer, 160);
  if (!value.empty()) text += " = " + CutText(value, 100);
  text += ": " + CutText(rule, 400);
  return text;
}

ConfigError::ConfigError(std::string file, std::vector<ConfigIssue> issues)
    : std::runtime_error(JoinIssues(file, issues)),
      file_(std::move(file)),
      issues_(std::move(issues)) {}

}  // namespace interlock
