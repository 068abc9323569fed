// The registry of virtual test protocols: the one place that knows every folder of
// study/protocols/. The runner and the command line make a test by its config name here.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "study/virtual_test/interface.h"

namespace interlock {

// The test of a given name, or nullptr if unknown. Known names: KnownVirtualTests().
std::unique_ptr<VirtualTest> MakeVirtualTest(const std::string& name);
std::vector<std::string> KnownVirtualTests();

}  // namespace interlock
