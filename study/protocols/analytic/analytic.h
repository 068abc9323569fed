// AnalyticTest: closed-form objectives run through the whole study pipeline (configs, search,
// store, reports), so the machinery is tested in milliseconds and benchmarked without DEM.
//
// Options: `interlock describe analytic` (AnalyticOptionSet() in analytic.cc): the function, the
// point ("x": [...], or the keys x0, x1, ..., one design variable each), noise_std and delay_s,
// which makes each run last that long (a stand-in for a DEM run in tests of interruption and
// resume). Metric "value" = f(x) + noise_std·z(seed), z standard normal drawn from the seed
// alone, so that replicate k carries the same noise at every design point
// (common random numbers). Also "x_norm" (|x|), for constraints. Estimate (before running):
// "x_norm_estimate", the same |x|, for pre-run constraints (the way a particle budget works),
// and "estimated_cost", the run's delay_s (what orders a batch's runs, longest first).
#pragma once

#include "study/virtual_test/typed_interface.h"

namespace interlock {

// Defaults: AnalyticOptionSet().
struct AnalyticOptions {
  std::string function;            // required
  std::vector<double> x;           // the point; after Resolve() also when given as x0, x1, ...
  std::vector<double> coordinate_keys;  // x0, x1, ... (empty after Resolve())
  std::vector<double> weights;     // linear: coefficients; missing ones are 1
  double noise_std;
  double delay_s;
};

const OptionSet<AnalyticOptions>& AnalyticOptionSet();

class AnalyticTest : public TypedVirtualTest<AnalyticOptions> {
 public:
  std::string name() const override { return "analytic"; }
  std::vector<std::string> Metrics() const override { return {"value", "x_norm"}; }
  std::vector<MetricInfo> MetricInfos() const override;
  std::vector<std::string> Estimates() const override {
    return {"x_norm_estimate", "estimated_cost"};
  }
  const OptionSet<AnalyticOptions>& Declaration() const override { return AnalyticOptionSet(); }
  void Resolve(AnalyticOptions& options) const override;
  TestOutcome RunWith(const AnalyticOptions& options, std::uint64_t seed) const override;
  std::map<std::string, double> EstimateWith(const AnalyticOptions& options) const override;
};

// The functions themselves (global minima: sphere 0 at 0; rosenbrock 0 at (1, ..., 1);
// rastrigin 0 at 0).
double SphereFunction(const std::vector<double>& x);
double RosenbrockFunction(const std::vector<double>& x);
double RastriginFunction(const std::vector<double>& x);
// Σ w_k x_k (a missing weight is 1): residuals linear in the variables, whose least-squares
// solution and covariance are known by hand (multi-target calibration tests).
double LinearFunction(const std::vector<double>& weights, const std::vector<double>& x);

}  // namespace interlock
