// RunValidity: a virtual test's own checks that a finished run's figures are a measurement at
// all — not merely that the engine did not stop (RunStatus), but that what it computed means
// something: no bond broken before the point where a figure is read, no body thrown about
// absurdly for the scene, a time step clear of the stability limit. Each test states its checks
// at the top of its header.
//
// A run that fails a check is recorded as failed (EvaluationStatus::kFailed) with the reasons in
// its message, "invalid run: <reason>; <reason>", before any note the test had. Its metrics are
// kept (the store keeps a failed replicate's metrics, for diagnosis), but no mean, best, fit or
// search uses them: a search moves away from the point as from any failed run. A separate
// "flagged" status was not added: the store format and its readers stay as they are, and a
// figure that is not a measurement must not be averaged into one.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/virtual_test/interface.h"

namespace interlock {

// The largest fraction of the engine's critical time step (World::critical_time_step) a test
// may run at. The engine's estimate, sqrt(m/k) per body, is itself conservative (the exact
// limit of one linear contact is 2·sqrt(m*/k)), but several contacts and bonds act on a body at
// once; 0.8 is the largest fraction a shipped test runs at (flexural, stable), and the cyclic
// loading blew up at 0.8 (docs/guide.md, "Where the cyclic test stands"). Above 0.9 a result is not
// trusted: refused at check time.
inline constexpr double kMaxTimeStepFraction = 0.9;

// Why a time-step fraction above kMaxTimeStepFraction is refused.
inline std::string TimeStepFractionRule() {
  return "must be at most " + nlohmann::json(kMaxTimeStepFraction).dump() +
         ": closer to the critical time step the integration is near its stability limit "
         "and the results are not trusted (use a smaller fraction)";
}
// The rule for a declared option (an OptionSet Rule): `pointer` names the option.
inline void CheckTimeStepFraction(double x, const std::string& pointer,
                                  std::vector<ConfigIssue>* issues) {
  if (x > kMaxTimeStepFraction) {
    issues->push_back({pointer, nlohmann::json(x).dump(), TimeStepFractionRule()});
  }
}

class RunValidity {
 public:
  // Records `reason` when `valid` is false.
  void Require(bool valid, std::string reason) {
    if (!valid) reasons_.push_back(std::move(reason));
  }
  bool ok() const { return reasons_.empty(); }
  const std::vector<std::string>& reasons() const { return reasons_; }

  // "invalid run: a; b", or "" when every check passed.
  std::string Text() const {
    std::string text;
    for (const std::string& r : reasons_) text += (text.empty() ? "invalid run: " : "; ") + r;
    return text;
  }

  // Marks `out` failed with the reasons before its message (a test's notes are kept after
  // them); does nothing when every check passed.
  void ApplyTo(TestOutcome& out) const {
    if (ok()) return;
    out.status = EvaluationStatus::kFailed;
    out.message = Text() + (out.message.empty() ? "" : "; " + out.message);
  }

 private:
  std::vector<std::string> reasons_;
};

}  // namespace interlock
