// The official JSON Schema Test Suite (Debian package json-schema-test-suite, draft 7 files)
// run through SchemaValidator for every keyword it supports. A test group whose schema uses
// anything else is skipped: the validator refuses such schemas at construction, which is the
// behaviour the suite then confirms for the rest.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "study/config/schema_validator.h"

namespace interlock {
namespace {

using nlohmann::json;

const std::filesystem::path kSuiteDir =
    std::filesystem::path(INTERLOCK_JSON_SCHEMA_SUITE_DIR) / "draft7";

// Groups whose expected result depends on draft-7 semantics Interlock deliberately differs
// from: in draft 7 "$ref" makes sibling keywords ignored; the validator follows 2020-12 and
// applies them (Interlock's schema relies on that nowhere, but it is the modern meaning).
const std::set<std::string> kDifferentSemantics = {"ref overrides any sibling keywords"};

class SchemaSuite : public ::testing::TestWithParam<std::string> {};

TEST_P(SchemaSuite, SupportedGroupsPass) {
  const std::filesystem::path file = kSuiteDir / (GetParam() + ".json");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "json-schema-test-suite not installed";
  const json groups = json::parse(std::ifstream(file));
  int run = 0, skipped = 0;
  for (const json& group : groups) {
    const std::string description = group.at("description").get<std::string>();
    if (kDifferentSemantics.count(description) > 0) {
      ++skipped;
      continue;
    }
    std::unique_ptr<SchemaValidator> validator;
    try {
      validator = std::make_unique<SchemaValidator>(group.at("schema"));
    } catch (const std::invalid_argument&) {
      ++skipped;
      continue;
    }
    for (const json& test : group.at("tests")) {
      const bool expected = test.at("valid").get<bool>();
      const std::vector<ConfigIssue> issues = validator->Validate(test.at("data"));
      EXPECT_EQ(issues.empty(), expected)
          << GetParam() << ": " << description << " / " << test.at("description").get<std::string>()
          << "\n  schema " << group.at("schema").dump() << "\n  data " << test.at("data").dump()
          << (issues.empty() ? "" : "\n  first issue: " + issues[0].ToString());
      ++run;
    }
  }
  RecordProperty("tests_run", run);
  RecordProperty("groups_skipped", skipped);
  EXPECT_GT(run, 0) << "no group of " << GetParam() << " uses only supported keywords";
}

INSTANTIATE_TEST_SUITE_P(Draft7, SchemaSuite,
                         ::testing::Values("additionalProperties", "allOf", "anyOf",
                                           "boolean_schema", "const", "default", "enum",
                                           "exclusiveMaximum", "exclusiveMinimum", "if-then-else",
                                           "items", "maxItems", "maxLength", "maximum", "minItems",
                                           "minLength", "minimum", "not", "oneOf", "pattern",
                                           "properties", "ref", "required", "type"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace interlock
