// Small helpers for the InputError messages of the gradation code (DESIGN.md, errors tier 2:
// the path of the offending field, the value found and the rule it breaks).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "engine/error.h"

namespace interlock::gradation {

// A value as the user would write it: up to 6 significant digits, no trailing zeros.
inline std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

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
