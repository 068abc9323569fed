// ParameterReader: checks a virtual test's JSON parameters and reads them with defaults, so that
// every test reports bad input the same way (JSON pointer, value, rule) and Check() and Run()
// read the same keys.
#pragma once

#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/config/config_error.h"

namespace interlock {

class ParameterReader {
 public:
  // `issues` may be null when the parameters were already checked (Run()).
  ParameterReader(const nlohmann::json& parameters, std::string pointer,
                  std::vector<ConfigIssue>* issues)
      : p_(parameters), pointer_(std::move(pointer)), issues_(issues) {
    if (!p_.is_object()) Issue("", p_.dump(), "must be an object");
  }

  // A number in [lower, upper] (an open bound when `open_lower`), or the default when absent.
  double Number(const std::string& key, double fallback, double lower, double upper,
                bool open_lower = false) {
    known_.insert(key);
    if (!p_.is_object() || !p_.contains(key)) return fallback;
    const nlohmann::json& v = p_.at(key);
    if (!v.is_number()) {
      Issue(key, v.dump(), "must be a number");
      return fallback;
    }
    const double x = v.get<double>();
    const bool ok = std::isfinite(x) && (open_lower ? x > lower : x >= lower) && x <= upper;
    if (!ok) {
      Issue(key, v.dump(), Range(lower, upper, open_lower));
      return fallback;
    }
    return x;
  }
  // A critical-damping ratio: a number in [0, 1), or the default when absent. The engine
  // refuses beta >= 1 (engine/contact_properties.cc), so the check must too.
  double DampingRatio(const std::string& key, double fallback) {
    const double x = Number(key, fallback, 0.0, 1.0);
    if (x >= 1.0) {
      Issue(key, nlohmann::json(x).dump(),
            "must be in [0, 1) (a critical-damping ratio of 1 or more is overdamped)");
      return fallback;
    }
    return x;
  }
  // A positive number (> 0), or the default when absent.
  double Positive(const std::string& key, double fallback, double upper = HUGE_VAL) {
    return Number(key, fallback, 0.0, upper, true);
  }
  int Integer(const std::string& key, int fallback, int lower, int upper) {
    known_.insert(key);
    if (!p_.is_object() || !p_.contains(key)) return fallback;
    const nlohmann::json& v = p_.at(key);
    if (!v.is_number_integer() || v.get<long long>() < lower || v.get<long long>() > upper) {
      Issue(key, v.dump(), "must be an integer in [" + std::to_string(lower) + ", " +
                               std::to_string(upper) + "]");
      return fallback;
    }
    return v.get<int>();
  }
  bool Boolean(const std::string& key, bool fallback) {
    known_.insert(key);
    if (!p_.is_object() || !p_.contains(key)) return fallback;
    const nlohmann::json& v = p_.at(key);
    if (!v.is_boolean()) {
      Issue(key, v.dump(), "must be true or false");
      return fallback;
    }
    return v.get<bool>();
  }
  std::string String(const std::string& key, const std::string& fallback) {
    known_.insert(key);
    if (!p_.is_object() || !p_.contains(key)) return fallback;
    const nlohmann::json& v = p_.at(key);
    if (!v.is_string()) {
      Issue(key, v.dump(), "must be a string");
      return fallback;
    }
    return v.get<std::string>();
  }
  bool Has(const std::string& key) const { return p_.is_object() && p_.contains(key); }
  // Marks a key the caller reads itself (a nested object, an array) as known.
  void Allow(const std::string& key) { known_.insert(key); }

  // Reports every key that no reader call asked for (call last).
  void RejectUnknownKeys() {
    if (!p_.is_object()) return;
    std::string allowed;
    for (const std::string& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
    for (const auto& [key, value] : p_.items()) {
      if (!known_.count(key)) Issue(key, value.dump(), "unknown key (allowed: " + allowed + ")");
    }
  }

  void Issue(const std::string& key, const std::string& value, const std::string& rule) {
    if (issues_) issues_->push_back({key.empty() ? pointer_ : pointer_ + "/" + key, value, rule});
  }
  const std::string& pointer() const { return pointer_; }
  const nlohmann::json& parameters() const { return p_; }
  std::vector<ConfigIssue>* issues() const { return issues_; }

 private:
  static std::string Range(double lower, double upper, bool open_lower) {
    // Shortest round-trip spelling, but powers of ten for the large and small bounds a
    // person reads ("1e+12", not "1000000000000.0").
    auto text = [](double x) {
      const double magnitude = std::fabs(x);
      if (magnitude != 0.0 && (magnitude >= 1e6 || magnitude < 1e-4)) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.6g", x);
        return std::string(buffer);
      }
      return nlohmann::json(x).dump();
    };
    if (std::isinf(upper)) return open_lower ? "must be > " + text(lower) : "must be >= " + text(lower);
    return std::string("must be in ") + (open_lower ? "(" : "[") + text(lower) + ", " + text(upper) +
           "]";
  }

  const nlohmann::json& p_;
  std::string pointer_;
  std::vector<ConfigIssue>* issues_;
  std::set<std::string> known_;
};

}  // namespace interlock
