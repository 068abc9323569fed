// `interlock describe`: the virtual tests, and each one's options and metrics, from the tests'
// own declarations (study/virtual_test/option_set.h), so that what it prints cannot drift from
// what the tests read.
//   interlock describe                      every test, one line each
//   interlock describe TEST                 its options (unit, default or rule, range or
//                                           choices, description) and metrics (with units)
//   interlock describe TEST --format json   the JSON Schema of its `parameters`
//                                           (configs/schema/tests/TEST.schema.json)
//   interlock describe --write-schemas DIR  DIR/TEST.schema.json for every test with a
//                                           declaration (how configs/schema/tests/ is made;
//                                           a ctest compares the two, so they cannot go stale)
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "study/protocols/registry.h"
#include "study/virtual_test/option_set.h"
#include "study/virtual_test/interface.h"

namespace interlock::cli {
namespace {

struct DescribeArgs {
  std::string test;
  std::string format = "text";
  std::string schemas_dir;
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

// The schema as `--format json` prints it, so that a file written here equals its output.
std::string SchemaText(const OptionSetBase& options) { return options.JsonSchema().dump(2) + "\n"; }

void WriteSchemas(const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (const std::string& n : KnownVirtualTests()) {
    const std::unique_ptr<VirtualTest> test = MakeVirtualTest(n);
    const OptionSetBase* options = test ? test->option_set() : nullptr;
    if (!options) continue;
    const std::filesystem::path path = std::filesystem::path(dir) / (n + ".schema.json");
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << SchemaText(*options);
    if (!out) {
      fmt::print(stderr, "error: cannot write {}\n", path.string());
      throw ExitCode{kExitRunFailed};
    }
    fmt::print("{}\n", path.string());
  }
}

void Describe(const DescribeArgs& a) {
  if (!a.schemas_dir.empty()) {
    WriteSchemas(a.schemas_dir);
    return;
  }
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
    fmt::print("{}", SchemaText(*options));
    return;
  }
  fmt::print("{}: {}\n\noptions (test.parameters):\n", a.test,
             options ? options->description() : kUndeclared);
  if (options) {
    // DescribeText opens with the description, printed above already.
    std::string table = options->DescribeText();
    if (table.rfind(options->description() + "\n", 0) == 0) {
      table.erase(0, options->description().size() + 1);
    }
    fmt::print("{}", table);
  }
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
  describe->add_option("--write-schemas", args->schemas_dir,
                       "Write DIR/TEST.schema.json for every test with an option declaration "
                       "(regenerates configs/schema/tests/)");
  describe->callback([args] { Describe(*args); });
}

}  // namespace interlock::cli
