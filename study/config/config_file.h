// Reading a config file: the verbatim text (stored with the results for provenance) and the
// parsed document. Syntax problems are ConfigErrors located by line and column, so that the
// CLI reports them like schema problems (exit status 2), never as a crash.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace interlock {

struct LoadedConfig {
  std::string file;         // the path as given
  std::string text;         // the file's bytes, verbatim
  nlohmann::json document;  // the parsed document
};

// Reads and parses a JSON file. Throws ConfigError when the file cannot be read (one issue,
// pointer "") or is not valid JSON: one issue, pointer "", rule
// "malformed JSON at line 3, column 14: <what the parser expected>". A key repeated within
// one object is an error too (one issue per repetition, at the key's pointer): a JSON parser
// keeps only the last, so the first would be silently ignored.
LoadedConfig LoadConfigFile(const std::string& path);

// The same for text already in memory; `file` only names the source in the error.
nlohmann::json ParseConfigText(const std::string& text, const std::string& file = "");

}  // namespace interlock
