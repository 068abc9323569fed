#include "study/protocols/analytic/analytic.h"

#include <fmt/format.h>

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

namespace {

bool IsCoordinateKey(const std::string& key) {
  return key.size() > 1 && key[0] == 'x' &&
         key.find_first_not_of("0123456789", 1) == std::string::npos;
}

// The point: "x": [...], or the keys x0, x1, ... (one design variable each), in index order.
std::vector<double> Coordinates(const nlohmann::json& p) {
  if (p.contains("x")) return p.at("x").get<std::vector<double>>();
  std::vector<double> x;
  for (std::size_t i = 0;; ++i) {
    const auto it = p.find(fmt::format("x{}", i));
    if (it == p.end()) break;
    x.push_back(it->get<double>());
  }
  return x;
}

}  // namespace

std::vector<ConfigIssue> AnalyticTest::Check(const nlohmann::json& p,
                                             const std::string& pointer) const {
  std::vector<ConfigIssue> issues;
  if (!p.is_object()) {
    issues.push_back({pointer, p.dump(), "must be an object"});
    return issues;
  }
  for (const auto& [key, value] : p.items()) {
    if (key != "function" && key != "x" && key != "noise_std" && key != "delay_s" &&
        !IsCoordinateKey(key)) {
      issues.push_back({pointer + "/" + key, value.dump(),
                        "unknown key (allowed: function, x or x0, x1, ..., noise_std, delay_s)"});
    } else if (IsCoordinateKey(key) && !value.is_number()) {
      issues.push_back({pointer + "/" + key, value.dump(), "must be a number"});
    }
  }
  const auto f = p.find("function");
  if (f == p.end()) {
    issues.push_back({pointer + "/function", "", "required key 'function' is missing"});
  } else if (!f->is_string() || (*f != "sphere" && *f != "rosenbrock" && *f != "rastrigin")) {
    issues.push_back({pointer + "/function", f->dump(),
                      "must be one of [\"sphere\", \"rosenbrock\", \"rastrigin\"]"});
  }
  const auto x = p.find("x");
  if (x == p.end()) {
    bool any = false;
    for (const auto& [key, value] : p.items()) any = any || IsCoordinateKey(key);
    if (!any) issues.push_back({pointer + "/x", "", "required: 'x' or the coordinates x0, x1, ..."});
    if (any && !p.contains("x0")) {
      issues.push_back({pointer + "/x0", "", "coordinates must start at x0 and have no gaps"});
    }
  } else if (!x->is_array() || x->empty()) {
    issues.push_back({pointer + "/x", x->dump(), "must be a non-empty array of numbers"});
  } else {
    for (std::size_t i = 0; i < x->size(); ++i) {
      if (!(*x)[i].is_number()) {
        issues.push_back({fmt::format("{}/x/{}", pointer, i), (*x)[i].dump(), "must be a number"});
      }
    }
  }
  const auto delay = p.find("delay_s");
  if (delay != p.end() && (!delay->is_number() || delay->get<double>() < 0.0 ||
                           delay->get<double>() > 60.0)) {
    issues.push_back({pointer + "/delay_s", delay->dump(), "must be a number in [0, 60]"});
  }
  const auto n = p.find("noise_std");
  if (n != p.end() && (!n->is_number() || n->get<double>() < 0.0)) {
    issues.push_back({pointer + "/noise_std", n->dump(), "must be a number >= 0"});
  }
  return issues;
}

std::map<std::string, double> AnalyticTest::Estimate(const nlohmann::json& p) const {
  return {{"x_norm_estimate", std::sqrt(SphereFunction(Coordinates(p)))},
          {"estimated_cost", p.value("delay_s", 0.0)}};
}

TestOutcome AnalyticTest::Run(const nlohmann::json& p, std::uint64_t seed) const {
  TestOutcome out;
  const std::vector<double> x = Coordinates(p);
  const std::string f = p.at("function").get<std::string>();
  double value = f == "sphere" ? SphereFunction(x)
                 : f == "rosenbrock" ? RosenbrockFunction(x)
                                     : RastriginFunction(x);
  const double noise_std = p.value("noise_std", 0.0);
  if (noise_std > 0.0) {
    // Box–Muller from the seed alone (common random numbers), independent of the library's
    // distribution implementations so the numbers are the same everywhere.
    std::mt19937_64 rng(seed);
    const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    value += noise_std * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  const double delay_s = p.value("delay_s", 0.0);
  if (delay_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  out.metrics["value"] = value;
  out.metrics["x_norm"] = std::sqrt(SphereFunction(x));
  return out;
}

}  // namespace interlock
