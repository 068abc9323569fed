// A study's identity is its config's content, not its bytes: the same JSON document with other
// whitespace or another key order is the same study (and resumes), while a changed value is
// another study, and the message names what changed.
#pragma once

#include <cstddef>
#include <string>

namespace interlock {

// The parsed document dumped with sorted keys and no whitespace; the text itself if it is not
// JSON (then only identical texts are the same study).
std::string CanonicalConfig(const std::string& text);

// Whether two config texts are the same study (equal canonical forms).
bool SameStudyConfig(const std::string& a, const std::string& b);

// What differs between the stored config and the new one, for a message: up to `limit` JSON
// pointers with both values (cut to about 60 characters), e.g.
//   "/search/maxeval: 40 -> 60; /replicates/count: 2 -> 3 (and 1 more)".
std::string DescribeConfigChange(const std::string& stored, const std::string& now,
                                 std::size_t limit = 4);

}  // namespace interlock
