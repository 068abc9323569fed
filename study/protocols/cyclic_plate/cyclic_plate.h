// CyclicPlateTest ("cyclic_plate"): thesis chapter V's experiment as a virtual test — a layer of a
// binary mixture (or a sieve gradation) prepared on a soft subgrade, with or without a geogrid,
// loaded by repeated drops of a 300 mm plate (layer_specimen.h, plate_load.h); the surface rut is
// the answer. With `twin` the same gradation and seed also run without the geogrid, from the
// identical lower lifts, and the benefit is reported.
//
// Options (units, defaults, ranges): `interlock describe cyclic_plate`, from the one declaration
// in cyclic_plate_options.cc. Metrics and their units: MetricInfos() (cyclic_plate.cc).
// Validity (cyclic_plate_validity.h): a case whose rut leaves ±layer_thickness, whose plate force
// peaks above 10 × stop_force or whose porosity leaves (0, 1) is recorded failed, with the reason.
// Estimates (before running): the particle counts, the time step and estimated_cost =
// particles / time step (particle-steps per simulated second: a ranking of designs by run time,
// not seconds), and the Giroud & Han (2004) ruts.
#pragma once

#include "study/protocols/cyclic_plate/cyclic_plate_options.h"
#include "study/virtual_test/typed_interface.h"

namespace interlock {

class CyclicPlateTest : public TypedVirtualTest<CyclicPlateOptions> {
 public:
  std::string name() const override { return "cyclic_plate"; }
  const OptionSet<CyclicPlateOptions>& Declaration() const override {
    return CyclicPlateOptionSet();
  }
  void Resolve(CyclicPlateOptions& options) const override { ResolveCyclicPlateOptions(options); }
  std::vector<std::string> Metrics() const override;
  std::vector<MetricInfo> MetricInfos() const override;
  TestOutcome RunWith(const CyclicPlateOptions& options, std::uint64_t seed) const override;
  std::vector<std::string> Estimates() const override;
  // particles / time step: proportional to a run's time, not a time (virtual_test.h).
  std::string EstimatedCostUnit() const override { return "particle-steps per simulated second"; }
  std::map<std::string, double> EstimateWith(const CyclicPlateOptions& options) const override;
  std::string MetricUnavailableWith(const CyclicPlateOptions& options,
                                    const std::string& metric) const override;
};

}  // namespace interlock
