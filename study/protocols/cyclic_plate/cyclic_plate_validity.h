// The cyclic plate test's validity checks on one case (the stabilized specimen or its twin), as
// a function of the case's figures alone, so that they can be tested without the hours a real
// run takes. CyclicPlateTest::Run applies them to each case it ran (run_validity.h: a case
// failing one makes the run failed, with the reasons).
//
//   * every cycle's rut finite and within ±layer_thickness: a plate that sank deeper than the
//     layer is thick punched through it, one that rose above its first contact by as much was
//     thrown up (the engine's anomaly checks stop a NaN; these stop what is absurd but finite);
//   * every cycle's peak plate force at most 10 × stop_force: a cycle ends when the force
//     reaches stop_force, and the quasi-static loading overshoots it by little (the drop from
//     first_drop_height the most); ten times it is a blown-up contact;
//   * the layer's porosity in (0, 1) (a packing with none, or all, is not a layer).
// The time-step fractions (time_step_safety, loading_time_step_safety) are refused above 0.9 at
// check time (cyclic_plate_options.cc). Broken bonds are a finding of the loading, not a fault.
// The energy balance is not checked: the plate is driven through guided degrees of freedom and
// its reaction is not booked by the engine's ledger, and a run is hours long.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "study/protocols/cyclic_plate/plate_load.h"
#include "study/virtual_test/run_validity.h"

namespace interlock {

inline constexpr double kMaxPeakOverStopForce = 10.0;

// Adds to `validity` the reasons the case `which` ("" or "unstabilized twin") is not a
// measurement.
inline void CheckCyclicCase(const std::string& which, double layer_thickness, double stop_force,
                            double layer_porosity, const std::vector<cyclic::CycleRecord>& cycles,
                            RunValidity& validity) {
  const std::string prefix = which.empty() ? "" : which + ": ";
  validity.Require(layer_porosity > 0.0 && layer_porosity < 1.0,
                   fmt::format("{}the layer's porosity is {:.4g}, outside (0, 1)", prefix,
                               layer_porosity));
  for (const cyclic::CycleRecord& r : cycles) {
    if (!(std::isfinite(r.rut) && std::abs(r.rut) <= layer_thickness)) {
      validity.Require(false, fmt::format("{}the rut at cycle {} is {:.4g} m, beyond the layer "
                                          "thickness {:.4g} m: the plate punched through or "
                                          "the run blew up",
                                          prefix, r.cycle, r.rut, layer_thickness));
      break;  // one reason per kind is enough
    }
  }
  for (const cyclic::CycleRecord& r : cycles) {
    if (!(r.peak_force <= kMaxPeakOverStopForce * stop_force)) {
      validity.Require(false, fmt::format("{}the plate force at cycle {} peaked at {:.4g} N, more "
                                          "than {} × the stop force {:.4g} N: a contact blew up",
                                          prefix, r.cycle, r.peak_force, kMaxPeakOverStopForce,
                                          stop_force));
      break;
    }
  }
}

}  // namespace interlock
