#include "study/protocols/analytic/analytic.h"

#include <cmath>
#include <numbers>
#include <random>
#include <thread>
#include <chrono>

namespace interlock {

double SphereFunction(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s;
}

double RosenbrockFunction(const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i];
    const double b = 1.0 - x[i];
    s += 100.0 * a * a + b * b;
  }
  return s;
}

double RastriginFunction(const std::vector<double>& x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += v * v - 10.0 * std::cos(2.0 * std::numbers::pi * v);
  return s;
}

double LinearFunction(const std::vector<double>& weights, const std::vector<double>& x) {
  double s = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) s += (k < weights.size() ? weights[k] : 1.0) * x[k];
  return s;
}

const OptionSet<AnalyticOptions>& AnalyticOptionSet() {
  using O = AnalyticOptions;
  static const OptionSet<O> set =
      OptionSet<O>("closed-form objectives for testing the study machinery")
          .String("function", &O::function, "", {"sphere", "rosenbrock", "rastrigin", "linear"},
                  "the function (required; linear: the weights' dot product with x)")
          .NumberList("x", &O::x, "", OptionRange::Any(), "the point")
          .IndexedNumbers("x", &O::coordinate_keys, "", OptionRange::Any(),
                          "the point's coordinates, one key (design variable) each")
          .NumberList("weights", &O::weights, "", OptionRange::Any(),
                      "linear: the coefficients of x's coordinates (missing ones: 1)")
          .Number("noise_std", &O::noise_std, "", 0.0, OptionRange::NonNegative(),
                  "standard deviation of the noise added to the value, drawn from the seed")
          .Number("delay_s", &O::delay_s, "s", 0.0, OptionRange::Closed(0, 60),
                  "how long each run lasts (a stand-in for a DEM run)")
          .Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
            if (o.function.empty()) {
              issues->push_back({pointer + "/function", "", "required key 'function' is missing"});
            }
            if (o.x.empty() && o.coordinate_keys.empty()) {
              issues->push_back({pointer + "/x", "",
                                 "required: a non-empty 'x' or the coordinates x0, x1, ..."});
            }
            if (!o.weights.empty() && o.function != "linear") {
              issues->push_back({pointer + "/weights", nlohmann::json(o.weights).dump(),
                                 "only used by function \"linear\""});
            }
            if (!o.x.empty() && !o.coordinate_keys.empty()) {
              issues->push_back({pointer + "/x", nlohmann::json(o.x).dump(),
                                 "give 'x' or the coordinates x0, x1, ..., not both"});
            }
          });
  return set;
}

std::vector<MetricInfo> AnalyticTest::MetricInfos() const {
  return {{"value", "", "f(x) + noise_std·z(seed)"}, {"x_norm", "", "|x|"}};
}

void AnalyticTest::Resolve(AnalyticOptions& o) const {
  if (o.x.empty()) o.x = o.coordinate_keys;
  o.coordinate_keys.clear();
}

std::map<std::string, double> AnalyticTest::EstimateWith(const AnalyticOptions& o) const {
  return {{"x_norm_estimate", std::sqrt(SphereFunction(o.x))}, {"estimated_cost", o.delay_s}};
}

TestOutcome AnalyticTest::RunWith(const AnalyticOptions& o, std::uint64_t seed) const {
  TestOutcome out;
  const std::vector<double>& x = o.x;
  const std::string& f = o.function;
  double value = f == "sphere"       ? SphereFunction(x)
                 : f == "rosenbrock" ? RosenbrockFunction(x)
                 : f == "linear"     ? LinearFunction(o.weights, x)
                                     : RastriginFunction(x);
  const double noise_std = o.noise_std;
  if (noise_std > 0.0) {
    // Box–Muller from the seed alone (common random numbers), independent of the library's
    // distribution implementations so the numbers are the same everywhere.
    std::mt19937_64 rng(seed);
    const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    value += noise_std * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  if (o.delay_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(o.delay_s));
  out.metrics["value"] = value;
  out.metrics["x_norm"] = std::sqrt(SphereFunction(x));
  return out;
}

}  // namespace interlock
