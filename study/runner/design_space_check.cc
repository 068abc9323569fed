#include "study/runner/design_space_check.h"

#include <fmt/format.h>

#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "study/protocols/registry.h"
#include "study/runner/study_design.h"
#include "study/text/json_text.h"
#include "study/virtual_test/interface.h"

namespace interlock {
namespace {

constexpr const char* kParametersPointer = "/test/parameters";

// One value a study can give a design variable, and where the config says so.
struct VariableValue {
  std::string pointer;  // "/design/variables/0/lower", ".../choices/1", "/design/variables/0"
  double x = 0.0;       // the point's coordinate (a categorical variable: the choice's index)
  std::string text;     // the value as the config spells it
  std::string where;    // "" for a bound or a choice, "at grid level 2 of 5, " for a level
};

// Shortest round trip, and whole numbers without a fraction ("-3", as a config spells them).
std::string NumberText(double x) { return fmt::format("{}", x); }

std::vector<VariableValue> ValuesOf(const StudySpec& spec, std::size_t i) {
  const VariableSpec& v = spec.design.variables[i];
  const std::string at = ChildPointer("/design/variables", i);
  std::vector<VariableValue> values;
  switch (v.kind) {
    case VariableKind::kCategorical:
      for (std::size_t k = 0; k < v.choices.size(); ++k) {
        values.push_back({ChildPointer(at + "/choices", k), static_cast<double>(k),
                          CompactJson(v.choices[k]), ""});
      }
      break;
    case VariableKind::kContinuous: {
      values.push_back({at + "/lower", v.lower, NumberText(v.lower), ""});
      values.push_back({at + "/upper", v.upper, NumberText(v.upper), ""});
      // A grid's interior levels, as optimizers/doe.cc GridValues spaces them.
      const int levels = spec.sweep.levels;
      if (spec.kind == StudyKind::kSweep && spec.sweep.method == SweepMethod::kGrid &&
          levels > 2) {
        const double step = (v.upper - v.lower) / (levels - 1);
        for (int k = 1; k + 1 < levels; ++k) {
          const double x = v.lower + k * step;
          values.push_back({at, x, NumberText(x),
                            "at grid level " + std::to_string(k + 1) + " of " +
                                std::to_string(levels) + ", "});
        }
      }
      break;
    }
    case VariableKind::kInteger: {
      const double lower = std::ceil(v.lower), upper = std::floor(v.upper);
      values.push_back({at + "/lower", lower, NumberText(lower), ""});
      values.push_back({at + "/upper", upper, NumberText(upper), ""});
      if (upper - lower + 1.0 <= static_cast<double>(kMaxWholeNumbersChecked)) {
        for (double x = lower + 1.0; x < upper; x += 1.0) {
          values.push_back({at, x, NumberText(x), "at the whole number " + NumberText(x) + ", "});
        }
      }
      break;
    }
  }
  return values;
}

using IssueKey = std::tuple<std::string, std::string, std::string>;
IssueKey KeyOf(const ConfigIssue& i) { return {i.pointer, i.value, i.rule}; }

// The issue `found` (of the test, at the parameters with variable `v` at `value`) said at the
// variable: at its own parameter, the test's rule is the value's; elsewhere (a rule over
// several parameters), the parameter and its rule are named.
ConfigIssue AtVariable(const VariableSpec& v, const VariableValue& value,
                       const ConfigIssue& found) {
  const std::string path = VariablePath(v);
  const std::string variable = "design variable \"" + v.name + "\"";
  if (found.pointer == path) {
    return {value.pointer, value.text,
            value.where + "the value of " + variable + " at " + path + " " + found.rule};
  }
  std::string rule = value.where + "with " + variable + " = " + value.text + ", " +
                     (found.pointer.empty() ? std::string(kParametersPointer) : found.pointer);
  if (!found.value.empty()) rule += " = " + found.value;
  return {value.pointer, value.text, rule + ": " + found.rule};
}

// Where the start point's value of variable i comes from: its `initial`, its first choice, or
// the middle of its bounds.
VariableValue StartValueOf(const StudySpec& spec, std::size_t i, double x) {
  const VariableSpec& v = spec.design.variables[i];
  const std::string at = ChildPointer("/design/variables", i);
  if (v.kind == VariableKind::kCategorical) {
    const auto k = static_cast<std::size_t>(std::llround(x));
    return {ChildPointer(at + "/choices", k), x, k < v.choices.size() ? CompactJson(v.choices[k]) : "",
            ""};
  }
  if (v.initial) return {at + "/initial", x, NumberText(x), ""};
  return {at, x, NumberText(x), "at the start point (the middle of the bounds), "};
}

// The start point's issues, those at a design variable's parameter said at the variable.
std::vector<ConfigIssue> AtStartPoint(const StudySpec& spec,
                                      const std::vector<ConfigIssue>& start_issues) {
  const std::vector<double> start = StartPoint(spec);
  std::vector<ConfigIssue> issues;
  for (const ConfigIssue& found : start_issues) {
    std::size_t i = 0;
    while (i < spec.design.variables.size() &&
           VariablePath(spec.design.variables[i]) != found.pointer) {
      ++i;
    }
    issues.push_back(i < spec.design.variables.size()
                         ? AtVariable(spec.design.variables[i], StartValueOf(spec, i, start[i]),
                                      found)
                         : found);
  }
  return issues;
}

}  // namespace

std::vector<ConfigIssue> CheckDesignSpace(const StudySpec& spec, const VirtualTest& test,
                                          const std::vector<ConfigIssue>& start_issues) {
  std::set<IssueKey> known;
  for (const ConfigIssue& i : start_issues) known.insert(KeyOf(i));
  std::vector<ConfigIssue> issues;
  std::set<IssueKey> reported;
  const std::vector<double> start = StartPoint(spec);
  for (std::size_t i = 0; i < spec.design.variables.size(); ++i) {
    const VariableSpec& v = spec.design.variables[i];
    for (const VariableValue& value : ValuesOf(spec, i)) {
      std::vector<double> x = start;
      x[i] = value.x;
      for (const ConfigIssue& found : test.Check(ParametersAt(spec, x), kParametersPointer)) {
        if (known.count(KeyOf(found)) > 0) continue;  // the start point's: listed already
        ConfigIssue issue = AtVariable(v, value, found);
        if (reported.insert(KeyOf(issue)).second) issues.push_back(std::move(issue));
      }
    }
  }
  return issues;
}

std::vector<ConfigIssue> CheckTestParameters(const StudySpec& spec) {
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(spec.test.name);
  if (!test) {
    std::string known;
    for (const std::string& n : KnownVirtualTests()) known += (known.empty() ? "" : ", ") + n;
    return {{"/test/name", CompactJson(spec.test.name),
             "this virtual test is not available yet (available: " + known + ")"}};
  }
  std::vector<ConfigIssue> issues;
  for (std::size_t i = 0; i < spec.design.variables.size(); ++i) {
    const std::string path = VariablePath(spec.design.variables[i]);
    if (path.rfind(std::string(kParametersPointer) + "/", 0) != 0) {
      issues.push_back({ChildPointer("/design/variables", i) + "/path", CompactJson(path),
                        "must point inside /test/parameters"});
    }
  }
  // A variable that writes outside the parameters has no value for the test to check.
  if (!issues.empty()) return issues;
  const std::vector<ConfigIssue> start_issues =
      test->Check(ParametersAt(spec, StartPoint(spec)), kParametersPointer);
  issues = AtStartPoint(spec, start_issues);
  for (ConfigIssue& i : CheckDesignSpace(spec, *test, start_issues)) issues.push_back(std::move(i));
  return issues;
}

}  // namespace interlock
