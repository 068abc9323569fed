// `interlock describe`: every test listed, one test's options and metrics, its parameters'
// JSON Schema from the declaration, and an unknown name refused with the known ones.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "study/protocols/registry.h"
#include "study/virtual_test/option_set.h"
#include "study/virtual_test/interface.h"
#include "tests/support/cli_util.h"

namespace interlock {
namespace {

using test::RunInterlock;

TEST(CliDescribe, ListsEveryTest) {
  const test::CliResult r = RunInterlock("describe");
  EXPECT_EQ(r.status, 0) << r.output;
  for (const std::string& name : KnownVirtualTests()) {
    EXPECT_NE(r.output.find(name + " "), std::string::npos) << name << "\n" << r.output;
  }
}

TEST(CliDescribe, UnknownTestIsBadInputNamingTheKnownOnes) {
  const test::CliResult r = RunInterlock("describe rib_tensil");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no virtual test 'rib_tensil'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rib_tensile, "), std::string::npos) << r.output;
}

TEST(CliDescribe, ATestsOptionsMetricsAndSchema) {
  for (const std::string& name : KnownVirtualTests()) {
    SCOPED_TRACE(name);
    const std::unique_ptr<VirtualTest> test = MakeVirtualTest(name);
    const test::CliResult text = RunInterlock("describe " + name);
    EXPECT_EQ(text.status, 0) << text.output;
    EXPECT_NE(text.output.find("metrics:"), std::string::npos) << text.output;
    for (const MetricInfo& m : test->MetricInfos()) {
      EXPECT_NE(text.output.find(m.name), std::string::npos) << m.name;
    }
    const test::CliResult json = RunInterlock("describe " + name + " --format json");
    if (const OptionSetBase* options = test->option_set()) {
      EXPECT_EQ(json.status, 0) << json.output;
      EXPECT_EQ(nlohmann::json::parse(json.output), options->JsonSchema());
      for (const OptionInfo& info : options->infos()) {
        EXPECT_NE(text.output.find(info.name), std::string::npos) << info.name;
      }
    } else {
      EXPECT_EQ(json.status, 2) << json.output;  // no declaration, no schema
    }
  }
}

}  // namespace
}  // namespace interlock
