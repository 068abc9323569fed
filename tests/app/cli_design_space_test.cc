// `interlock check` and `interlock run` check every value a study can give its design
// variables (study/runner/design_space_check.h), not only the start point, and a config's
// errors of every stage come in one pass: a misspelt key, a bound and a test parameter.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/cli_util.h"

namespace interlock {
namespace {

using test::FreshDir;
using test::RunInterlock;
using test::WriteText;

// A sweep of the rib's radius multiplier λ from -3 to 5: the start point (λ = 1) is valid,
// the lower bound is not.
constexpr const char* kRibLambdaSweep = R"({
  "name": "rib-lambda", "kind": "sweep",
  "test": {"name": "rib_tensile", "parameters": {}},
  "design": {"variables": [{"name": "radius_multiplier", "lower": LOWER, "upper": 5}]},
  "sweep": {"method": "grid", "levels": 3}
})";

std::string RibSweep(const std::string& lower) {
  std::string text = kRibLambdaSweep;
  text.replace(text.find("LOWER"), 5, lower);
  return text;
}

std::string NoiseChoices(const std::string& choices) {
  return R"({"name": "noise-choices", "kind": "sweep",
  "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0]}},
  "design": {"variables": [{"name": "noise_std", "kind": "categorical", "choices": )" +
         choices + R"(}]},
  "sweep": {"method": "grid"}})";
}

TEST(CliDesignSpace, CheckRefusesASweepWhoseLowerBoundTheTestRefuses) {
  const auto dir = FreshDir("design-space-lambda");
  const auto config = WriteText(dir / "sweep.json", RibSweep("-3"));
  const test::CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/design/variables/0/lower = -3: the value of design variable "
                          "\"radius_multiplier\" at /test/parameters/"),
            std::string::npos)
      << r.output;
  // The test's own rule, not a generic one.
  EXPECT_NE(r.output.find("radius_multiplier must be in (0"), std::string::npos) << r.output;
  // The upper bound and the start point are valid: one issue.
  EXPECT_NE(r.output.find("(1 issue)"), std::string::npos) << r.output;
}

TEST(CliDesignSpace, RunRefusesTheSweepBeforeAnyRun) {
  const auto dir = FreshDir("design-space-run");
  const auto config = WriteText(dir / "sweep.json", RibSweep("-3"));
  const test::CliResult r = RunInterlock("run " + config.string() + " --quiet --out " +
                                         (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/design/variables/0/lower = -3"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "results.h5"));
}

TEST(CliDesignSpace, CheckRefusesEachCategoricalChoiceTheTestRefuses) {
  const auto dir = FreshDir("design-space-choices");
  const test::CliResult negative =
      RunInterlock("check " + WriteText(dir / "negative.json", NoiseChoices("[-1]")).string());
  EXPECT_EQ(negative.status, 2) << negative.output;
  EXPECT_NE(negative.output.find("/design/variables/0/choices/0 = -1: the value of design "
                                 "variable \"noise_std\" at /test/parameters/noise_std must be"),
            std::string::npos)
      << negative.output;
  const test::CliResult text =
      RunInterlock("check " + WriteText(dir / "text.json", NoiseChoices("[\"abc\"]")).string());
  EXPECT_EQ(text.status, 2) << text.output;
  EXPECT_NE(text.output.find("/design/variables/0/choices/0 = \"abc\": the value of design "
                             "variable \"noise_std\" at /test/parameters/noise_std"),
            std::string::npos)
      << text.output;
  // Every bad choice of one variable, each at its own pointer; the good one is not named.
  const test::CliResult mixed = RunInterlock(
      "check " + WriteText(dir / "mixed.json", NoiseChoices("[0.1, -1, \"abc\"]")).string());
  EXPECT_EQ(mixed.status, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("/design/variables/0/choices/1 = -1"), std::string::npos);
  EXPECT_NE(mixed.output.find("/design/variables/0/choices/2 = \"abc\""), std::string::npos);
  EXPECT_EQ(mixed.output.find("/choices/0"), std::string::npos) << mixed.output;
}

TEST(CliDesignSpace, AValidSweepStillPasses) {
  const auto dir = FreshDir("design-space-valid");
  const test::CliResult rib =
      RunInterlock("check " + WriteText(dir / "rib.json", RibSweep("0.5")).string());
  EXPECT_EQ(rib.status, 0) << rib.output;
  const test::CliResult noise = RunInterlock(
      "check " + WriteText(dir / "noise.json", NoiseChoices("[0, 0.1, 1]")).string());
  EXPECT_EQ(noise.status, 0) << noise.output;
}

TEST(CliDesignSpace, AKeyABoundAndATestParameterAreReportedInOnePass) {
  const auto dir = FreshDir("design-space-one-pass");
  const auto config = WriteText(dir / "three.json", R"({
    "name": "three", "kind": "sweep", "colour": "red",
    "test": {"name": "analytic", "parameters": {"function": "sphere", "x": [1.0, 2.0],
                                                "noise_std": -2}},
    "design": {"variables": [{"name": "delay_s", "lower": 0.1, "upper": 0.0}]},
    "sweep": {"method": "grid", "levels": 3}
  })");
  const test::CliResult r = RunInterlock("check " + config.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/colour = \"red\": unknown key"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/design/variables/0/upper = 0.0: must be greater than lower"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("/test/parameters/noise_std = -2: must be"), std::string::npos)
      << r.output;
  // `run` lists the same, before it makes any folder.
  const test::CliResult run = RunInterlock("run " + config.string() + " --quiet --out " +
                                           (dir / "out").string());
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_NE(run.output.find("/test/parameters/noise_std = -2"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace interlock
