// VirtualTest: one virtual lab test (rib tensile, flexural rigidity, angle of repose, cyclic
// plate, or an analytic function for testing the machinery), run for one design point and one
// seed. DESIGN.md: "a virtual test is a protocol: it builds a Scene, drives the engine through
// its stages, reads observables, and returns a summary" — here TestOutcome.
//
// The study runner sees only this interface: it writes the design variables into the test's
// parameters (by JSON pointer), calls Run() once per replicate seed, and stores the outcome.
// A test's failure is recorded in its outcome, never thrown: one bad run must not take the
// study down. Parameters the test cannot use are ConfigIssues from Check(), before any run.
// A run whose figures are not a measurement (a bond broken before the figure is read, a body
// thrown about, ...) is a failure too, with the reason: each test states its own checks at the
// top of its header (run_validity.h). A metric that is not a finite number fails its replicate
// whatever the test (RunTask, task_runner.cc): report only figures that were measured.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/config/config_error.h"
#include "study/store/evaluation_record.h"
#include "study/virtual_test/metric_info.h"

namespace interlock {

// The start of a failed run's message when the engine refused the test's own scene (an
// InputError): parameters `check` should have refused. The config fuzz target
// (tests/fuzz/config_fuzz.cc) counts such a run as a check/run disagreement.
inline constexpr const char* kBadInputPrefix = "bad input: ";

class OptionSetBase;  // option_set.h

struct TestOutcome {
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string message;                    // why it failed, or notes
  std::map<std::string, double> metrics;  // every figure the test measured (SI units)
  std::vector<TimeSeries> series;
  double wall_seconds = 0.0;  // set by whoever ran it (task_runner.h)
};

class VirtualTest {
 public:
  virtual ~VirtualTest() = default;
  virtual std::string name() const = 0;
  // Checks the parameters (after the design variables were written into them); `pointer` is
  // where the parameters sit in the config ("/test/parameters").
  virtual std::vector<ConfigIssue> Check(const nlohmann::json& parameters,
                                         const std::string& pointer) const = 0;
  // Metrics Run() reports (the objective and constraints must name one of these).
  virtual std::vector<std::string> Metrics() const = 0;
  virtual TestOutcome Run(const nlohmann::json& parameters, std::uint64_t seed) const = 0;

  // Figures known before running, from the parameters alone (a particle count, a design
  // method's prediction): cheap and deterministic, so that a study can evaluate a constraint on
  // them at any point without simulating it (a particle budget refuses a design before it asks
  // for millions of fines). Estimates() names what Estimate() returns; both default to none.
  // `estimated_cost`, where a test gives one, grows with the run's time and orders a batch's
  // runs longest first (evaluator.h); `interlock check` prints it. It is seconds (rough, from
  // the steps and the bodies, calibrated by a measured run) for rib_tensile, flexural_rigidity,
  // sheet_compression and angle_of_repose, and particles / time step for cyclic_plate (a
  // constraint of the shipped optimization configs, in those units).
  virtual std::vector<std::string> Estimates() const { return {}; }
  // The unit of `estimated_cost` (what `interlock check` prints beside its total).
  virtual std::string EstimatedCostUnit() const { return "s"; }
  virtual std::map<std::string, double> Estimate(const nlohmann::json& /*parameters*/) const {
    return {};
  }
  // Why `metric` (one of Metrics()) will not be reported with these parameters, or "" if it
  // will: a benefit over an unstabilized twin needs the twin. Checked before any run.
  virtual std::string MetricUnavailable(const nlohmann::json& /*parameters*/,
                                        const std::string& /*metric*/) const {
    return "";
  }

  // The declaration of the test's options (option_set.h), or null for a test that reads its
  // JSON itself: what `interlock describe` prints and the design-space check uses. Tests built
  // on TypedVirtualTest (typed_virtual_test.h) give theirs.
  virtual const OptionSetBase* option_set() const { return nullptr; }
  // Unit and meaning of each metric of Metrics(); by default the names alone.
  virtual std::vector<MetricInfo> MetricInfos() const {
    std::vector<MetricInfo> infos;
    for (const std::string& m : Metrics()) infos.push_back({m, "", ""});
    return infos;
  }
  // The parameters as the run uses them, every default filled in (what the store records as
  // the evaluation's resolved options); by default the parameters as given.
  virtual nlohmann::json ResolvedParameters(const nlohmann::json& parameters) const {
    return parameters;
  }
};

}  // namespace interlock
