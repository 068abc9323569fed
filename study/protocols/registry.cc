#include "study/protocols/registry.h"

#include "study/protocols/analytic/analytic.h"
#include "study/protocols/compression/compression.h"
#include "study/protocols/cyclic_plate/cyclic_plate.h"
#include "study/protocols/flexural/flexural.h"
#include "study/protocols/repose/repose.h"
#include "study/protocols/rib_tensile/rib_tensile.h"

namespace interlock {

std::unique_ptr<VirtualTest> MakeVirtualTest(const std::string& name) {
  if (name == "analytic") return std::make_unique<AnalyticTest>();
  if (name == "rib_tensile") return std::make_unique<RibTensileTest>();
  if (name == "angle_of_repose") return std::make_unique<ReposeTest>();
  if (name == "flexural_rigidity") return std::make_unique<FlexuralTest>();
  if (name == "sheet_compression") return std::make_unique<CompressionTest>();
  if (name == "cyclic_plate") return std::make_unique<CyclicPlateTest>();
  return nullptr;
}

std::vector<std::string> KnownVirtualTests() {
  return {"analytic", "rib_tensile", "flexural_rigidity", "sheet_compression", "angle_of_repose",
          "cyclic_plate"};
}

}  // namespace interlock
