// "Did you mean ...?" for misspelt keys and names: the candidate nearest by edit distance.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace interlock {

// Levenshtein distance (insertions, deletions, substitutions), case-sensitive.
std::size_t EditDistance(std::string_view a, std::string_view b);

// The candidate closest to `name`, or "" when none is close enough to be a plausible typo
// (distance at most a third of the name's length, and at least 1 allowed; case differences
// alone always count as close).
std::string ClosestName(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace interlock
