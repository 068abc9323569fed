// TypedVirtualTest<Options>: a VirtualTest whose parameters are a typed options struct declared
// once (option_set.h). The JSON side of VirtualTest — Check, Run, Estimate, MetricUnavailable,
// option_set, ResolvedParameters — is implemented here, final, from the declaration, so that
// every test reads its parameters the same way and none can run on a value it silently
// replaced: Run() reads with issues, and any issue gives a failed outcome whose message starts
// with kBadInputPrefix and lists them all (a sweep over radius_multiplier from -3 to 5 records
// λ = -3 failed, not as a run of the default λ). A test implements Declaration() and RunWith()
// and, where it has them, Resolve() (computed defaults), CheckWith() (checks beyond each value's
// own: a scene that cannot be built, a run too long), EstimateWith() and
// MetricUnavailableWith().
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/virtual_test/option_set.h"
#include "study/virtual_test/interface.h"

namespace interlock {

// Where the runner puts a test's parameters in the config: the pointer Run()'s messages name.
inline constexpr const char* kTestParametersPointer = "/test/parameters";

// "bad input: /p/a = 3: must be > 0; /p/b = 1: ..." — a run refused for its parameters.
inline std::string BadInputMessage(const std::vector<ConfigIssue>& issues) {
  std::string message = kBadInputPrefix;
  for (std::size_t i = 0; i < issues.size(); ++i) {
    message += (i ? "; " : "") + issues[i].ToString();
  }
  return message;
}

template <class Options>
class TypedVirtualTest : public VirtualTest {
 public:
  virtual const OptionSet<Options>& Declaration() const = 0;
  // Computed defaults (OptionalNumber fields) and derived values, after a successful Read.
  virtual void Resolve(Options& /*options*/) const {}
  // Issues of resolved, individually valid options taken together (`parameters` as given, for
  // naming the key the user wrote). Check() and Run() both ask: a run refuses what check does.
  virtual std::vector<ConfigIssue> CheckWith(const Options& /*options*/,
                                             const nlohmann::json& /*parameters*/,
                                             const std::string& /*pointer*/) const {
    return {};
  }
  virtual TestOutcome RunWith(const Options& options, std::uint64_t seed) const = 0;
  virtual std::map<std::string, double> EstimateWith(const Options& /*options*/) const {
    return {};
  }
  virtual std::string MetricUnavailableWith(const Options& /*options*/,
                                            const std::string& /*metric*/) const {
    return "";
  }

  // Reads and resolves the parameters; false (issues appended) when they are not valid.
  bool ReadOptions(const nlohmann::json& parameters, const std::string& pointer, Options* out,
                   std::vector<ConfigIssue>* issues) const {
    if (!Declaration().Read(parameters, pointer, out, issues)) return false;
    Resolve(*out);
    return true;
  }

  std::vector<ConfigIssue> Check(const nlohmann::json& parameters,
                                 const std::string& pointer) const final {
    std::vector<ConfigIssue> issues;
    Options o;
    if (!ReadOptions(parameters, pointer, &o, &issues)) return issues;
    return CheckWith(o, parameters, pointer);
  }

  TestOutcome Run(const nlohmann::json& parameters, std::uint64_t seed) const final {
    std::vector<ConfigIssue> issues;
    Options o;
    if (ReadOptions(parameters, kTestParametersPointer, &o, &issues)) {
      issues = CheckWith(o, parameters, kTestParametersPointer);
    }
    if (!issues.empty()) {
      TestOutcome out;
      out.status = EvaluationStatus::kFailed;
      out.message = BadInputMessage(issues);
      return out;
    }
    return RunWith(o, seed);
  }

  std::map<std::string, double> Estimate(const nlohmann::json& parameters) const final {
    Options o;
    if (!ReadOptions(parameters, "", &o, nullptr)) return {};  // Check() says why
    return EstimateWith(o);
  }

  std::string MetricUnavailable(const nlohmann::json& parameters,
                                const std::string& metric) const final {
    Options o;
    if (!ReadOptions(parameters, "", &o, nullptr)) return "";  // Check() says why
    return MetricUnavailableWith(o, metric);
  }

  const OptionSetBase* option_set() const final { return &Declaration(); }

  // Every option with its default or computed value filled in; the parameters as given when
  // they are not valid (the run is then refused, and records why).
  nlohmann::json ResolvedParameters(const nlohmann::json& parameters) const final {
    Options o;
    if (!ReadOptions(parameters, "", &o, nullptr)) return parameters;
    return Declaration().ToJson(o);
  }
};

}  // namespace interlock
