// Shared by the headline and HTML page tests: a real HDF5 store of a cyclic plate optimization
// with a confirmation stage, made by hand (no DEM run): the best confirmed design (48 mm / 19.2
// mm, 30 % fines on TX190L, two replicates), the BM70 reference, a screened design and a failed
// one.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/reports/report_store_util.h"

namespace interlock {

inline constexpr const char* kCyclicOptimizeConfig = R"({"name": "headline-check",
  "kind": "optimize",
  "test": {"name": "cyclic_plate", "parameters": {"geogrid": {"product": "TX190L"},
           "layer_thickness": 0.15, "cycles": 5, "extrapolate_to": 500}},
  "design": {"variables": [{"name": "dmax_over_rib", "lower": 0.55, "upper": 0.9, "initial": 0.7},
                           {"name": "size_ratio", "lower": 1.5, "upper": 3.0, "initial": 2.1},
                           {"name": "fines_mass_fraction", "lower": 0.2, "upper": 0.5,
                            "initial": 0.4}]},
  "search": {"algorithm": "LN_COBYLA", "maxeval": 3},
  "objective": {"metric": "rut", "sense": "minimize"},
  "confirm": {"best": 1, "replicates": 2, "parameters": {"cycles": 10},
              "references": [{"name": "BM70", "values": {"dmax_over_rib": 0.7, "size_ratio": 2.1,
                                                          "fines_mass_fraction": 0.4}}]}})";

// One record at `point` whose replicates have ruts `ruts` [m] (rut without the geogrid twice
// the first), run with `cycles` cycles.
inline EvaluationRecord CyclicRecord(const std::string& phase, std::vector<double> point,
                                     const std::vector<double>& ruts, int cycles) {
  EvaluationRecord r;
  r.phase = phase;
  r.point = point;
  std::uint64_t seed = 1;
  for (double rut : ruts) {
    ReplicateResult rep;
    rep.seed = seed++;
    rep.value = rut;
    rep.metrics = {{"rut", rut},
                   {"rut_unstabilized", 2 * ruts.front()},
                   {"geogrid_benefit", 1.0 - rut / (2 * ruts.front())},
                   {"giroud_han_rut", 0.009},
                   {"giroud_han_rut_unstabilized", 0.015},
                   {"cycles_run", static_cast<double>(cycles)},
                   // An extrapolation beyond the 0.15 m layer (not shown) and one that holds.
                   {"rut_power_extrapolated", 0.5},
                   {"rut_power_r2", 0.99},
                   {"rut_unstabilized_power_extrapolated", 0.05},
                   {"rut_unstabilized_power_r2", 0.95}};
    std::vector<double> x, y;
    for (int k = 1; k <= cycles; ++k) {
      x.push_back(k);
      y.push_back(rut * std::sqrt(static_cast<double>(k) / cycles));
    }
    rep.series.push_back({"rut_vs_cycle", "cycle", "rut [m]", x, y});
    r.replicates.push_back(rep);
  }
  SummarizeReplicates(r);
  r.resolved_parameters = fmt::format(
      R"({{"dmax_over_rib":{},"size_ratio":{},"fines_mass_fraction":{},)"
      R"("geogrid":{{"product":"TX190L"}},"cycles":{},"layer_thickness":0.15,"extrapolate_to":500}})",
      point[0], point[1], point[2], cycles);
  return r;
}

// The store's directory; the first record (the confirmed best) is the best.
inline std::string CyclicOptimizeStore() {
  std::vector<EvaluationRecord> records;
  records.push_back(CyclicRecord("confirm", {0.8, 2.5, 0.3}, {0.010, 0.012}, 10));
  records.push_back(CyclicRecord("reference:BM70", {0.7, 2.1, 0.4}, {0.014, 0.016}, 10));
  records.push_back(CyclicRecord("design", {0.6, 2.0, 0.25}, {0.013}, 5));
  EvaluationRecord failed = CyclicRecord("search", {0.9, 3.0, 0.5}, {0.02}, 5);
  failed.status = EvaluationStatus::kFailed;
  failed.message = "porosity 0.47 outside 0.42 ± 0.02";
  failed.replicates.clear();
  records.push_back(failed);
  return StoreWith("headline-check", kCyclicOptimizeConfig, std::move(records));
}

}  // namespace interlock
