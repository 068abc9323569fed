// FormatNumber: the one spelling of numbers in Interlock's error messages (engine, lab, study
// layers alike), so that the same value reads the same wherever it is reported.
//
// Every digit needed to read the value back exactly is kept (the shortest round-trip digits,
// std::to_chars): a message shows exactly the value found, never a rounding of it. The layout is
// printf's %g with the precision widened to those digits: fixed notation while the decimal
// exponent lies in [-4, max(6, digits)), exponent notation otherwise, so that a bound of 1e12
// reads "1e+12" and one of 1e-6 "1e-06" rather than a run of zeros, and every value %.6g shows
// exactly is spelt as %.6g spells it. Non-finite values read "inf", "-inf", "nan".
//
// Header-only so that the lab's libraries, which use only header parts of the engine, need not
// link it.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace interlock {

inline std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value < 0.0 ? "-inf" : "inf";
  // Shortest round-trip digits in exponent form, e.g. "-1.5e-07": mantissa, 'e', exponent.
  char text[64];
  const char* end =
      std::to_chars(text, text + sizeof text, value, std::chars_format::scientific).ptr;
  const std::string_view scientific(text, static_cast<std::size_t>(end - text));
  const std::size_t e = scientific.find('e');
  int exponent = 0;
  const char* exponent_text = scientific.data() + e + 1;
  if (*exponent_text == '+') ++exponent_text;  // from_chars takes no '+'
  std::from_chars(exponent_text, end, exponent);
  const std::string_view mantissa = scientific.substr(0, e);
  const int digits = static_cast<int>(
      std::count_if(mantissa.begin(), mantissa.end(), [](char c) { return c >= '0' && c <= '9'; }));
  if (exponent >= -4 && exponent < std::max(6, digits)) {
    char fixed[400];  // up to 309 integer digits, or 4 leading zeros and 17 digits
    end = std::to_chars(fixed, fixed + sizeof fixed, value, std::chars_format::fixed).ptr;
    return std::string(static_cast<const char*>(fixed), end);
  }
  return std::string(scientific);
}

}  // namespace interlock
