#include "study/virtual_tests/virtual_test.h"

#include "study/virtual_tests/analytic_test.h"

namespace interlock {

std::unique_ptr<VirtualTest> MakeVirtualTest(const std::string& name) {
  if (name == "analytic") return std::make_unique<AnalyticTest>();
  return nullptr;
}

std::vector<std::string> KnownVirtualTests() { return {"analytic"}; }

}  // namespace interlock
