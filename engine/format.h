// Number formatting for error messages: shortest round-trip form, so a message shows exactly
// the value the user wrote.
#pragma once

#include <string>

namespace interlock {

std::string FormatNumber(double value);

}  // namespace interlock
