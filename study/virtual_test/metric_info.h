// MetricInfo: the unit and meaning of one metric a virtual test reports, for `interlock
// describe` and the reports (VirtualTest::MetricInfos()).
#pragma once

#include <string>

namespace interlock {

struct MetricInfo {
  std::string name;
  std::string unit;  // SI ("N/m", "m", "s", "rad"), "1" for a ratio, "" when not given
  std::string description;
};

}  // namespace interlock
