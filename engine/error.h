// Errors the engine reports to its caller.
//
// InputError is tier 2 of DESIGN.md's four tiers: a value the user supplied breaks a rule. It is
// thrown while a scene is being built or validated, never from inside the step loop (numerical
// trouble during a run is reported through World::Status instead).
#pragma once

#include <stdexcept>
#include <string>

namespace interlock {

class InputError : public std::runtime_error {
 public:
  // `where` names the offending field ("body 12 radius", "/design/variables/1/upper"), `value`
  // the value found and `rule` the rule it breaks.
  InputError(std::string where, std::string value, std::string rule)
      : std::runtime_error(where + " = " + value + ": " + rule),
        where_(std::move(where)),
        value_(std::move(value)),
        rule_(std::move(rule)) {}

  const std::string& where() const { return where_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string where_;
  std::string value_;
  std::string rule_;
};

}  // namespace interlock
