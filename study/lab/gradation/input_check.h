// Small helpers for the InputError messages of the gradation code (DESIGN.md, errors tier 2:
// the path of the offending field, the value found and the rule it breaks).
#pragma once

#include <cmath>
#include <string>
#include <string_view>

#include "engine/error.h"
#include "engine/format.h"

namespace interlock::gradation {

// A value in a message, spelt as everywhere else (engine/format.h: every digit the value
// needs, "1e+12" and "1e-06" for large and small ones).
inline std::string Number(double value) { return FormatNumber(value); }

// "prefix/name", or "name" when the prefix is empty.
inline std::string Path(std::string_view prefix, std::string_view name) {
  std::string out(prefix);
  if (!out.empty()) out += '/';
  out += name;
  return out;
}

// Throws InputError(where, Number(value), rule) unless `ok`.
inline void Require(bool ok, const std::string& where, double value, std::string_view rule) {
  if (!ok) throw InputError(where, Number(value), std::string(rule));
}

// Finite and > 0.
inline void RequirePositive(const std::string& where, double value) {
  Require(std::isfinite(value) && value > 0.0, where, value, "must be a finite number > 0");
}

}  // namespace interlock::gradation
