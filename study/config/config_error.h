// ConfigIssue / ConfigError: what is wrong with a study document, located by JSON pointer.
//
// Every check of a config (JSON syntax, schema, semantics) reports ConfigIssue records instead
// of throwing at the first problem, so that the user sees all errors at once. The CLI prints
// them and exits with status 2 (app/commands.h kExitBadInput).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace interlock {

struct ConfigIssue {
  std::string pointer;  // RFC 6901 JSON pointer of the offending value, e.g. "/design/variables/1/upper"
  std::string value;    // the value found, as compact JSON ("" when the value is missing)
  std::string rule;     // the rule broken, in words: "must be greater than lower (0.3)"

  // "/design/variables/1/upper = 0.2: must be greater than lower (0.3)"
  std::string ToString() const;
};

// Thrown at a study boundary when a config has issues; what() lists them all, one per line.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::vector<ConfigIssue> issues);
  const std::vector<ConfigIssue>& issues() const { return issues_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<ConfigIssue> issues_;
};

}  // namespace interlock
