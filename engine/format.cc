#include "engine/format.h"

#include <fmt/format.h>

namespace interlock {

std::string FormatNumber(double value) { return fmt::format("{}", value); }

}  // namespace interlock
