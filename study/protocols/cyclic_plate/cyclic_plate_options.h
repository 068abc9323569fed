// The cyclic plate test's parameters (the JSON object under /test/parameters): read, checked
// and turned into the specimen's, the plate's and the test's own options. The parameters
// themselves are documented in cyclic_plate_test.h.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/config/config_error.h"
#include "study/protocols/cyclic_plate/layer_specimen.h"
#include "study/protocols/cyclic_plate/plate_load.h"
#include "study/lab/design_methods/giroud_han.h"

namespace interlock {

// Everything one cyclic plate test runs with.
struct CyclicPlateOptions {
  cyclic::SpecimenSpec specimen;
  cyclic::PlateTestOptions plate;
  bool twin = false;
  double fit_first_cycle = 1.0;
  double extrapolate_to = 500.0;
  std::string specimen_cache;
  bool log_progress = false;
  double loading_inertia_scale = 0.0;  // geogrid inertia scale while loading; 0: preparation's
  double aggregate_loading_inertia_scale = 1.0;  // aggregate inertia scale while loading
  // Fraction of the critical step while loading (0: the preparation's time_step_safety). 0.45:
  // the rut and the cycle's course agree with 0.15 and 0.3 within the scatter of a thread
  // count's rounding; 0.6 shortens each cycle by a sixth, 0.8 is unstable (docs/guide.md, "Where the
  // cyclic test stands").
  double loading_time_step_safety = 0.45;
  bool geogrid_inert_while_loading = false;  // the sheet stays but touches nothing (diagnostic)
  // The twin's compaction: to the porosity the stabilized specimen's compaction ended at (the
  // thesis's rule, one target porosity for both cases), or to its own refusal (the same effort).
  bool twin_same_porosity = true;
  design_methods::GiroudHanInput giroud_han;  // load and radius filled from the plate
};

// Reads the parameters at `pointer`; every problem found is appended to `issues` (its JSON path,
// value and rule). `issues` may be null when the parameters were already checked (Run()).
CyclicPlateOptions ReadCyclicPlateOptions(const nlohmann::json& p, const std::string& pointer,
                                          std::vector<ConfigIssue>* issues);

}  // namespace interlock
