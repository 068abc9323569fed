#include "study/config/json_limits.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace interlock {
namespace {

bool IsNumberStart(char c) { return c == '-' || (c >= '0' && c <= '9'); }
bool IsNumberChar(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

}  // namespace

std::string LineAndColumnOf(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(offset - line_start + 1);
}

std::vector<ConfigIssue> ScanJsonLimits(const std::string& text, const JsonLimits& limits) {
  std::vector<ConfigIssue> issues;
  if (text.size() > limits.max_bytes) {
    issues.push_back({"", "",
                      "the file has " + std::to_string(text.size()) +
                          " bytes; a config may have at most " + std::to_string(limits.max_bytes) +
                          " (is this the right file?)"});
    return issues;
  }
  constexpr std::size_t kMaxNumberIssues = 5;
  std::size_t number_issues = 0;
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character, whatever it is, does not end the string
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limits.max_depth) {
        issues.push_back({"", "",
                          "nested deeper than " + std::to_string(limits.max_depth) +
                              " levels of arrays and objects at " + LineAndColumnOf(text, i) +
                              " (a study config needs fewer than 10)"});
        return issues;
      }
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (IsNumberStart(c)) {
      std::size_t end = i;
      while (end < text.size() && IsNumberChar(text[end])) ++end;
      const std::string token = text.substr(i, end - i);
      errno = 0;
      char* parsed_end = nullptr;
      const double value = std::strtod(token.c_str(), &parsed_end);
      // Overflow only: an underflow to 0 or a denormal (1e-400) is a representable reading.
      if (errno == ERANGE && std::isinf(value) && number_issues < kMaxNumberIssues) {
        ++number_issues;
        const std::string shown = token.size() > 40 ? token.substr(0, 37) + "..." : token;
        issues.push_back({"", shown,
                          "number at " + LineAndColumnOf(text, i) +
                              " is beyond the range of a double (about 1.8e308)"});
      }
      i = end - 1;
    }
  }
  return issues;
}

}  // namespace interlock
