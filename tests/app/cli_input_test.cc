// Hostile input through the real `interlock` executable: every case ends in exit status 2 with
// a message that points at the offending value — never a crash, raw library text, an unbounded
// allocation, a file written outside the results folder, or a `check` that accepts what `run`
// then refuses.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/cli_util.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::FreshDir;
using test::RunInterlock;
using test::WriteText;

constexpr const char* kTinyStudy = R"({
  "name": "tiny", "kind": "single",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0]}}
})";

// No library's own wording reaches the user.
void ExpectNoRawText(const CliResult& r) {
  for (const char* raw : {"[json.exception", "filesystem error", "what():", "bad_alloc"}) {
    EXPECT_EQ(r.output.find(raw), std::string::npos) << raw << " in:\n" << r.output;
  }
}

TEST(CliInput, ASuiteThatListsItselfIsRefusedByCheckAndRun) {
  const fs::path dir = FreshDir("self-suite");
  const fs::path suite = WriteText(dir / "suite.json", R"({
    "name": "loop", "kind": "suite", "studies": ["suite.json"]
  })");
  for (const std::string& command :
       std::vector<std::string>{"check", "run --out " + (dir / "o").string()}) {
    const CliResult r = RunInterlock(command + " " + suite.string());
    EXPECT_EQ(r.status, 2) << command << r.output;  // was a segmentation fault (139) in check
    EXPECT_NE(r.output.find("/studies/0"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("suites do not nest"), std::string::npos) << r.output;
  }
}

TEST(CliInput, NestedSuitesAndRepeatedMembersAreRefusedByCheck) {
  const fs::path dir = FreshDir("nested-suite");
  WriteText(dir / "a.json", kTinyStudy);
  WriteText(dir / "b.json", kTinyStudy);  // another file, the same study name
  WriteText(dir / "inner.json", R"({"name": "inner", "kind": "suite", "studies": ["a.json"]})");
  const fs::path outer = WriteText(dir / "outer.json", R"({
    "name": "outer", "kind": "suite", "studies": ["inner.json", "a.json", "./a.json", "b.json"]
  })");
  const CliResult r = RunInterlock("check " + outer.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/studies/0"), std::string::npos) << r.output;  // a suite
  EXPECT_NE(r.output.find("/studies/2"), std::string::npos) << r.output;  // a.json again
  EXPECT_NE(r.output.find("/studies/3"), std::string::npos) << r.output;  // name 'tiny' again
  EXPECT_EQ(r.output.find("/studies/1 ="), std::string::npos) << r.output;  // fine
}

TEST(CliInput, ASuiteChecksEveryMemberBeforeRunningAny) {
  const fs::path dir = FreshDir("suite-late-error");
  WriteText(dir / "good.json", kTinyStudy);
  WriteText(dir / "bad.json", R"({"name": "bad", "kind": "single", "test": {"name": "nope"}})");
  const fs::path suite = WriteText(dir / "suite.json", R"({
    "name": "mixed", "kind": "suite", "studies": ["good.json", "bad.json"]
  })");
  const CliResult r = RunInterlock("run " + suite.string() + " --quiet --out " +
                                   (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "tiny")) << "the good member ran before the check";
}

TEST(CliInput, ASuiteDescriptionThatIsNotTextIsAPointedError) {
  const fs::path dir = FreshDir("suite-description");
  WriteText(dir / "a.json", kTinyStudy);
  const fs::path suite = WriteText(dir / "suite.json", R"({
    "name": "s", "kind": "suite", "description": 42, "studies": ["a.json"]
  })");
  const CliResult r = RunInterlock("check " + suite.string());
  EXPECT_EQ(r.status, 2) << r.output;  // was exit 1 with "[json.exception.type_error.302]"
  EXPECT_NE(r.output.find("/description = 42: must be a string"), std::string::npos) << r.output;
  ExpectNoRawText(r);
}

TEST(CliInput, ANumberBeyondDoubleRangeIsLocatedByLineAndColumn) {
  const fs::path dir = FreshDir("overflow");
  const fs::path config = WriteText(dir / "s.json", R"({
  "name": "tiny", "kind": "single",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1e400, 2.0]}}
})");
  const CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("line 3, column 75"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("beyond the range of a double"), std::string::npos) << r.output;
  ExpectNoRawText(r);
}

TEST(CliInput, DeepNestingIsRefusedBeforeParsing) {
  const fs::path dir = FreshDir("deep");
  // 100,000 levels: nlohmann's parser ran out of memory (std::bad_alloc) on these.
  const std::size_t depth = 100000;
  const fs::path config =
      WriteText(dir / "deep.json", std::string(depth, '[') + std::string(depth, ']'));
  const CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("nested deeper than 64 levels"), std::string::npos) << r.output;
  ExpectNoRawText(r);
}

TEST(CliInput, ALongMemberPathIsCutInTheMessage) {
  const fs::path dir = FreshDir("long-path");
  const std::string member(10000, 'p');
  const fs::path suite = WriteText(
      dir / "suite.json",
      R"({"name": "s", "kind": "suite", "studies": [")" + member + R"("]})");
  const CliResult r = RunInterlock("check " + suite.string());
  EXPECT_EQ(r.status, 2) << r.output.substr(0, 2000);  // was a raw "filesystem error"
  EXPECT_NE(r.output.find("/studies/0"), std::string::npos) << r.output.substr(0, 2000);
  EXPECT_LT(r.output.size(), 1000u) << "the value is echoed in full";
  ExpectNoRawText(r);
}

TEST(CliInput, CountsThatWouldExhaustMemoryAreRefusedByCheck) {
  const fs::path dir = FreshDir("counts");
  const fs::path config = WriteText(dir / "s.json", R"({
    "name": "many", "kind": "single", "replicates": {"count": 1000000000},
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0]}}
  })");
  const CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;  // passed check, then took 2 GB and died of bad_alloc
  EXPECT_NE(r.output.find("/replicates/count"), std::string::npos) << r.output;

  // Each count within its bound, but their product too large: a grid of 1000^3 points.
  const fs::path grid = WriteText(dir / "grid.json", R"({
    "name": "grid", "kind": "sweep",
    "test": {"name": "analytic", "parameters": {"function": "sphere"}},
    "design": {"variables": [{"name": "x0", "lower": 0, "upper": 1},
                             {"name": "x1", "lower": 0, "upper": 1},
                             {"name": "x2", "lower": 0, "upper": 1}]},
    "sweep": {"method": "grid", "levels": 1000}
  })");
  const CliResult g = RunInterlock("check " + grid.string());
  EXPECT_EQ(g.status, 2) << g.output;
  EXPECT_NE(g.output.find("/sweep"), std::string::npos) << g.output;
  EXPECT_NE(g.output.find("1e+09 test runs"), std::string::npos) << g.output;
}

TEST(CliInput, AStudyNameCannotLeaveTheResultsFolder) {
  const fs::path dir = FreshDir("escape");
  const fs::path work = dir / "work" / "deeper";
  fs::create_directories(work);
  const std::vector<std::string> names = {"../../../x", "..",      ".",
                                          "/",          "a/b",     "x\\u0000y",
                                          "\\u0007bell", ".hidden", std::string(101, 'n')};
  for (const std::string& name : names) {
    const fs::path config = WriteText(
        dir / "s.json", R"({"name": ")" + name + R"(", "kind": "single",
        "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0]}}})");
    const CliResult check = RunInterlock("check " + config.string());
    EXPECT_EQ(check.status, 2) << name << ": " << check.output;
    EXPECT_NE(check.output.find("/name"), std::string::npos) << check.output;
    // run, from a working directory two levels down, with the default output folder
    const CliResult run =
        RunInterlock("run " + config.string() + " --quiet; cd " + work.string() + " && " +
                     INTERLOCK_CLI + " run " + config.string() + " --quiet");
    EXPECT_EQ(run.status, 2) << name << ": " << run.output;
  }
  // Nothing was written anywhere a name could have reached.
  EXPECT_FALSE(fs::exists(dir / "x"));
  EXPECT_FALSE(fs::exists(dir / "work" / "results"));
  EXPECT_FALSE(fs::exists(work / "results"));
  // An ordinary name with dots and dashes is fine.
  const fs::path fine = WriteText(dir / "fine.json", R"({"name": "bm50-tx190l.v2", "kind": "single",
      "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0]}}})");
  EXPECT_EQ(RunInterlock("check " + fine.string()).status, 0);
}

TEST(CliInput, AValueOfTenThousandCharactersIsCutInTheMessage) {
  const fs::path dir = FreshDir("long-value");
  const fs::path config = WriteText(dir / "s.json", R"({"name": ")" + std::string(10000, 'v') +
                                                        R"(", "kind": "single",
      "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0]}}})");
  const CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.output.size(), 1000u) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("..."), std::string::npos) << r.output.substr(0, 2000);
}

TEST(CliInput, CheckRefusesWhatTheEngineWouldRefuseAtRun) {
  const fs::path dir = FreshDir("engine-rules");
  // The engine refuses a critical-damping ratio of 1 (overdamped) and a shear stiffness of 0;
  // check accepted both, and the run then failed on "bad input".
  const fs::path config = WriteText(dir / "s.json", R"({
    "name": "heap", "kind": "single",
    "test": {"name": "angle_of_repose", "parameters": {"normal_damping": 1.0,
                                                       "shear_stiffness": 0.0}}
  })");
  const CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/test/parameters/normal_damping"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/test/parameters/shear_stiffness"), std::string::npos) << r.output;
  const fs::path cyclic = WriteText(dir / "c.json", R"({
    "name": "plate", "kind": "single",
    "test": {"name": "cyclic_plate", "parameters": {"aggregate": {"normal_damping": 1.0,
                                                                  "shear_stiffness": 0.0}}}
  })");
  const CliResult c = RunInterlock("check " + cyclic.string());
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("/test/parameters/aggregate/normal_damping"), std::string::npos)
      << c.output;
  EXPECT_NE(c.output.find("/test/parameters/aggregate/shear_stiffness"), std::string::npos)
      << c.output;
}

TEST(CliInput, ATemplatePebbleThatScalingWouldRoundToZeroIsRefusedByCheck) {
  // Found by the fuzz target: one pebble of 1e308 m beside one of 1 cm passed check; scaled to
  // a 40 mm stone the small one became 0 and the engine refused the clump at run.
  const fs::path dir = FreshDir("tiny-pebble");
  const fs::path config = WriteText(dir / "s.json", R"({
    "name": "heap", "kind": "single",
    "test": {"name": "angle_of_repose", "parameters": {"template": {"name": "odd", "pebbles": [
      {"position": [0, 0, 0], "radius": 0.01}, {"position": [0, 0, 0.005], "radius": 1e308}]}}}
  })");
  const CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/test/parameters/template/pebbles/0/radius"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("of the largest pebble's radius"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace interlock
