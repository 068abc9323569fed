// AnalyticTest: closed-form objectives run through the whole study pipeline (configs, search,
// store, reports), so the machinery is tested in milliseconds and benchmarked without DEM.
//
// Parameters: {"function": "sphere" | "rosenbrock" | "rastrigin", "x": [x0, x1, ...] (or the
//              keys "x0", "x1", ..., one design variable each), "noise_std": 0.0,
//              "delay_s": 0.0}. delay_s makes each run last that long (a stand-in for a DEM
//              run in tests of interruption and resume). Metric "value" = f(x) + noise_std·z(seed), z standard normal
// drawn from the seed alone, so that replicate k carries the same noise at every design point
// (common random numbers). Also "x_norm" (|x|), for constraints. Estimate (before running):
// "x_norm_estimate", the same |x|, for pre-run constraints (the way a particle budget works),
// and "estimated_cost", the run's delay_s (what orders a batch's runs, longest first).
#pragma once

#include "study/virtual_test/virtual_test.h"

namespace interlock {

class AnalyticTest : public VirtualTest {
 public:
  std::string name() const override { return "analytic"; }
  std::vector<ConfigIssue> Check(const nlohmann::json& parameters,
                                 const std::string& pointer) const override;
  std::vector<std::string> Metrics() const override { return {"value", "x_norm"}; }
  TestOutcome Run(const nlohmann::json& parameters, std::uint64_t seed) const override;
  std::vector<std::string> Estimates() const override {
    return {"x_norm_estimate", "estimated_cost"};
  }
  std::map<std::string, double> Estimate(const nlohmann::json& parameters) const override;
};

// The functions themselves (global minima: sphere 0 at 0; rosenbrock 0 at (1, ..., 1);
// rastrigin 0 at 0).
double SphereFunction(const std::vector<double>& x);
double RosenbrockFunction(const std::vector<double>& x);
double RastriginFunction(const std::vector<double>& x);

}  // namespace interlock
