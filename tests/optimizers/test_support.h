// Helpers shared by the optimizers tests: a two-variable continuous space and a check that a
// call is refused with a message naming what is wrong.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "optimizers/design_space.h"

namespace interlock::optimizers::test {

inline DesignVariable Continuous(std::string name, double lower, double upper) {
  DesignVariable v;
  v.name = std::move(name);
  v.kind = VariableKind::kContinuous;
  v.lower = lower;
  v.upper = upper;
  return v;
}

inline DesignVariable Integer(std::string name, double lower, double upper) {
  DesignVariable v = Continuous(std::move(name), lower, upper);
  v.kind = VariableKind::kInteger;
  return v;
}

inline DesignVariable Categorical(std::string name, std::vector<std::string> choices) {
  DesignVariable v;
  v.name = std::move(name);
  v.kind = VariableKind::kCategorical;
  v.choices = std::move(choices);
  return v;
}

// [-5, 5]²: the box of the shifted-quadratic tests.
inline DesignSpace Box2d() { return DesignSpace{{Continuous("a", -5, 5), Continuous("b", -5, 5)}}; }

// Runs `call`, which must throw std::invalid_argument whose message contains every fragment.
inline void ExpectInvalid(const std::function<void()>& call,
                          const std::vector<std::string>& fragments) {
  try {
    call();
    ADD_FAILURE() << "no std::invalid_argument thrown; expected a message with '"
                  << fragments.front() << "'";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message '" << message << "' lacks '" << fragment << "'";
    }
  }
}

}  // namespace interlock::optimizers::test
