// Limits on a config file checked on its raw text, before the JSON parser allocates anything:
// a config is a few kilobytes written by a person, so a file that is huge, nested hundreds of
// levels deep, or holds a number no double can represent is refused with its line and column
// instead of exhausting memory (nlohmann's parser grows with the nesting depth, and the
// duplicate-key pass with its square) or surfacing a parser exception.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "study/config/config_error.h"

namespace interlock {

struct JsonLimits {
  // The largest config file [bytes]. The biggest shipped config is under 10 KB.
  std::size_t max_bytes = 4 * 1024 * 1024;
  // The deepest nesting of arrays and objects. Study configs use at most 6 levels; inline clump
  // templates 8.
  int max_depth = 64;
};

// Scans `text` for a breach of `limits` and for numbers outside the range of a double (JSON
// allows any digits; "1e400" would overflow). Returns one issue per problem found (at most a
// few: the scan stops at the first nesting or size breach), each located by line and column.
// Text that is not JSON at all is left to the parser, which reports it.
std::vector<ConfigIssue> ScanJsonLimits(const std::string& text, const JsonLimits& limits = {});

// "line L, column C" of byte `offset` (0-based) of `text`.
std::string LineAndColumnOf(const std::string& text, std::size_t offset);

}  // namespace interlock
