// Small text helpers shared by the config checks: JSON pointer tokens (RFC 6901) and the
// compact, truncated rendering of a value that a ConfigIssue quotes.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace interlock {

// One reference token of a JSON pointer: "~" becomes "~0" and "/" becomes "~1" (RFC 6901 §3).
std::string EscapePointerToken(std::string_view token);

// parent + "/" + escaped token: the pointer of a member or element.
std::string ChildPointer(const std::string& parent, std::string_view token);
std::string ChildPointer(const std::string& parent, std::size_t index);

// The value as compact JSON, cut to at most max_chars characters (ending in "...") so that a
// large object does not flood an error listing. Never cuts inside a UTF-8 sequence.
std::string CompactJson(const nlohmann::json& value, std::size_t max_chars = 80);

// `text` cut to at most max_chars bytes, ending in "..." when cut, never inside a UTF-8
// sequence: for echoing user input (a 10,000-character value or path) in a message.
std::string CutText(std::string_view text, std::size_t max_chars = 80);

}  // namespace interlock
