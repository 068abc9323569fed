// `interlock describe`: the virtual tests, and each one's options and metrics, from the tests'
// own declarations (study/virtual_test/option_set.h), so that what it prints cannot drift from
// what the tests read.
//   interlock describe                      every test, one line each
//   interlock describe TEST                 its options (unit, default or rule, range or
//                                           choices, description) and metrics (with units)
//   interlock describe TEST --format json   the JSON Schema of its `parameters`
//                                           (configs/schema/tests/TEST.schema.json)
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <string>

#include "app/commands.h"
#include "study/protocols/registry.h"
#include "study/virtual_test/option_set.h"
#include "study/virtual_test/virtual_test.h"

namespace interlock::cli {
namespace {

struct DescribeArgs {
  std::string test;
  std::string format = "text";
};

constexpr const char* kUndeclared = "(its options are not declared yet: see docs/guide.md)";

std::string KnownTests() {
  std::string list;
  for (const std::string& n : KnownVirtualTests()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

void ListTests() {
  std::size_t width = 0;
  for (const std::string& n : KnownVirtualTests()) width = std::max(width, n.size());
  for (const std::string& n : KnownVirtualTests()) {
    const std::unique_ptr<VirtualTest> test = MakeVirtualTest(n);
    const OptionSetBase* options = test ? test->option_set() : nullptr;
    fmt::print("{:<{}}  {}\n", n, width, options ? options->description() : kUndeclared);
  }
}

void PrintMetrics(const VirtualTest& test) {
  const std::vector<MetricInfo> metrics = test.MetricInfos();
  std::size_t name_width = 6, unit_width = 4;
  for (const MetricInfo& m : metrics) {
    name_width = std::max(name_width, m.name.size());
    unit_width = std::max(unit_width, m.unit.size());
  }
  fmt::print("\nmetrics:\n  {:<{}}  {:<{}}  {}\n", "metric", name_width, "unit", unit_width,
             "description");
  for (const MetricInfo& m : metrics) {
    fmt::print("  {:<{}}  {:<{}}  {}\n", m.name, name_width, m.unit.empty() ? "-" : m.unit,
               unit_width, m.description);
  }
  if (!test.Estimates().empty()) {
    std::string list;
    for (const std::string& e : test.Estimates()) list += (list.empty() ? "" : ", ") + e;
    fmt::print("\nestimates (before any run, for pre-run constraints): {}\n", list);
  }
}

void Describe(const DescribeArgs& a) {
  if (a.test.empty()) {
    if (a.format == "json") {
      fmt::print(stderr, "error: --format json describes one test: interlock describe TEST "
                         "--format json (tests: {})\n",
                 KnownTests());
      throw ExitCode{kExitBadInput};
    }
    ListTests();
    return;
  }
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(a.test);
  if (!test) {
    fmt::print(stderr, "error: no virtual test '{}' (known: {})\n", a.test, KnownTests());
    throw ExitCode{kExitBadInput};
  }
  const OptionSetBase* options = test->option_set();
  if (a.format == "json") {
    if (!options) {
      fmt::print(stderr, "error: test '{}' has no option declaration yet, so no schema\n",
                 a.test);
      throw ExitCode{kExitBadInput};
    }
    fmt::print("{}\n", options->JsonSchema().dump(2));
    return;
  }
  fmt::print("{}: {}\n\noptions (test.parameters):\n", a.test,
             options ? options->description() : kUndeclared);
  if (options) fmt::print("{}", options->DescribeText());
  PrintMetrics(*test);
}

}  // namespace

void AddDescribeCommand(CLI::App& app) {
  auto args = std::make_shared<DescribeArgs>();
  CLI::App* describe = app.add_subcommand(
      "describe", "List the virtual tests, or one test's options (unit, default, range, "
                  "description) and metrics; --format json prints its parameters' JSON Schema");
  describe->add_option("TEST", args->test, "A virtual test (none: list them all)");
  describe->add_option("--format", args->format, "text or json (the JSON Schema)")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  describe->callback([args] { Describe(*args); });
}

}  // namespace interlock::cli
