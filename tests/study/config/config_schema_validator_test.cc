// SchemaValidator: each supported keyword, pointers, several issues at once, oneOf/anyOf
// reporting, and refusal of schemas it cannot honour.
#include <gtest/gtest.h>

#include <stdexcept>

#include "study/text/json_text.h"
#include "study/config/schema_validator.h"

namespace interlock {
namespace {

using nlohmann::json;

std::vector<ConfigIssue> Issues(const json& schema, const json& instance) {
  return SchemaValidator(schema).Validate(instance);
}

// The one issue expected (the test fails, listing them, when there are more or fewer).
ConfigIssue One(const json& schema, const json& instance) {
  const std::vector<ConfigIssue> issues = Issues(schema, instance);
  EXPECT_EQ(issues.size(), 1u) << [&] {
    std::string all;
    for (const ConfigIssue& issue : issues) all += issue.ToString() + "\n";
    return all;
  }();
  return issues.empty() ? ConfigIssue{} : issues[0];
}

TEST(SchemaValidator, TypeNamesAndArraysOfTypes) {
  EXPECT_TRUE(Issues({{"type", "string"}}, "x").empty());
  EXPECT_EQ(One({{"type", "string"}}, 3).rule, "must be of type string (found integer)");
  EXPECT_TRUE(Issues({{"type", {"string", "null"}}}, nullptr).empty());
  EXPECT_EQ(One({{"type", {"string", "null"}}}, true).rule,
            "must be of type string or null (found boolean)");
  EXPECT_EQ(One({{"type", "object"}}, json::array()).value, "[]");
}

TEST(SchemaValidator, IntegerVersusNumber) {
  const json integer = {{"type", "integer"}};
  EXPECT_TRUE(Issues(integer, 3).empty());
  EXPECT_TRUE(Issues(integer, -3).empty());
  EXPECT_TRUE(Issues(integer, 2.0).empty());  // JSON Schema: a number with zero fraction
  const ConfigIssue issue = One(integer, 2.5);
  EXPECT_EQ(issue.rule, "must be an integer");
  EXPECT_EQ(issue.value, "2.5");
  EXPECT_EQ(One(integer, "2").rule, "must be of type integer (found string)");
  EXPECT_TRUE(Issues({{"type", "number"}}, 7).empty());
  EXPECT_TRUE(Issues({{"type", "number"}}, 7.5).empty());
  EXPECT_FALSE(Issues({{"type", "number"}}, "7").empty());
}

TEST(SchemaValidator, EnumListsTheChoicesAndSuggests) {
  const json schema = {{"enum", {"single", "sweep", "optimize", "calibrate"}}};
  EXPECT_TRUE(Issues(schema, "sweep").empty());
  const ConfigIssue issue = One(schema, "optimise");
  EXPECT_EQ(issue.value, "\"optimise\"");
  EXPECT_EQ(issue.rule,
            "must be one of [\"single\", \"sweep\", \"optimize\", \"calibrate\"]; did you mean "
            "\"optimize\"?");
  EXPECT_EQ(One(schema, 3).rule.find("did you mean"), std::string::npos);
  EXPECT_TRUE(Issues({{"enum", {1, 2}}}, 1.0).empty());  // numbers compare by value
}

TEST(SchemaValidator, Const) {
  EXPECT_TRUE(Issues({{"const", "a"}}, "a").empty());
  EXPECT_EQ(One({{"const", "a"}}, "b").rule, "must be \"a\"");
  EXPECT_EQ(One({{"const", json::object({{"k", 1}})}}, json::object({{"k", 2}})).rule,
            "must be {\"k\":1}");
}

TEST(SchemaValidator, NumericBounds) {
  EXPECT_EQ(One({{"minimum", 0}}, -1).rule, "must be >= 0");
  EXPECT_TRUE(Issues({{"minimum", 0}}, 0).empty());
  EXPECT_EQ(One({{"maximum", 1.5}}, 2).rule, "must be <= 1.5");
  EXPECT_TRUE(Issues({{"maximum", 1.5}}, 1.5).empty());
  EXPECT_EQ(One({{"exclusiveMinimum", 0}}, 0).rule, "must be > 0");
  EXPECT_TRUE(Issues({{"exclusiveMinimum", 0}}, 1e-300).empty());
  EXPECT_EQ(One({{"exclusiveMaximum", 0.0001}}, 0.0001).rule, "must be < 0.0001");
  // Bounds apply to numbers only; other types pass (type is a separate keyword).
  EXPECT_TRUE(Issues({{"minimum", 0}}, "x").empty());
  // 64-bit integers compare exactly, not through double.
  EXPECT_FALSE(Issues({{"maximum", 9007199254740992LL}}, 9007199254740993LL).empty());
}

TEST(SchemaValidator, StringLengthAndPattern) {
  EXPECT_EQ(One({{"minLength", 1}}, "").rule, "must not be empty");
  EXPECT_EQ(One({{"minLength", 3}}, "ab").rule, "must have at least 3 characters");
  EXPECT_TRUE(Issues({{"maxLength", 2}}, "\xc3\xa9\xc3\xa9").empty());  // "éé": 2 code points
  EXPECT_EQ(One({{"maxLength", 1}}, "ab").rule, "must have at most 1 character");
  const json pattern = {{"pattern", "^[a-z_]+$"}};
  EXPECT_TRUE(Issues(pattern, "dmax_over_rib").empty());
  EXPECT_EQ(One(pattern, "Dmax").rule, "must match the pattern \"^[a-z_]+$\"");
  EXPECT_TRUE(Issues({{"pattern", "b"}}, "abc").empty());  // unanchored search
}

TEST(SchemaValidator, ArrayKeywords) {
  EXPECT_EQ(One({{"minItems", 1}}, json::array()).rule, "must have at least 1 item");
  EXPECT_EQ(One({{"maxItems", 2}}, {1, 2, 3}).rule, "must have at most 2 items");
  const std::vector<ConfigIssue> issues =
      Issues({{"items", {{"type", "number"}}}}, json::array({1, "a", 2, "b"}));
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].pointer, "/1");
  EXPECT_EQ(issues[1].pointer, "/3");
}

TEST(SchemaValidator, RequiredNamesTheMissingKey) {
  const ConfigIssue issue = One(json::parse(R"({"properties": {"a": {"required": ["upper"]}}})"),
                                {{"a", json::object()}});
  EXPECT_EQ(issue.pointer, "/a/upper");
  EXPECT_EQ(issue.value, "");
  EXPECT_EQ(issue.rule, "required key 'upper' is missing");
}

TEST(SchemaValidator, UnknownKeysAreErrorsWithSuggestion) {
  const json schema = {{"properties", {{"lower", json::object()}, {"upper", json::object()}}},
                       {"additionalProperties", false}};
  const ConfigIssue issue = One(schema, {{"lower", 0}, {"uper", 1}});
  EXPECT_EQ(issue.pointer, "/uper");
  EXPECT_EQ(issue.value, "1");
  EXPECT_EQ(issue.rule, "unknown key (allowed: lower, upper); did you mean 'upper'?");
  EXPECT_EQ(One(schema, {{"zzzzzzzz", 1}}).rule, "unknown key (allowed: lower, upper)");
  EXPECT_EQ(One({{"additionalProperties", false}}, {{"a", 1}}).rule,
            "unknown key (no keys are allowed here)");
}

TEST(SchemaValidator, AdditionalPropertiesAsASchema) {
  const json schema = {{"properties", {{"a", json::object()}}},
                       {"additionalProperties", {{"type", "number"}}}};
  EXPECT_TRUE(Issues(schema, {{"a", "x"}, {"b", 1}}).empty());
  EXPECT_EQ(One(schema, {{"a", "x"}, {"b", "y"}}).pointer, "/b");
}

TEST(SchemaValidator, PointersEscapeTildeAndSlash) {
  const json schema = {{"additionalProperties", {{"type", "number"}}}};
  EXPECT_EQ(One(schema, {{"a/b~c", "x"}}).pointer, "/a~1b~0c");
  EXPECT_EQ(EscapePointerToken("~/"), "~0~1");
}

TEST(SchemaValidator, NestedPointersThroughRefs) {
  const json schema = json::parse(R"({
    "properties": {"design": {"properties": {"variables": {"items": {"$ref": "#/$defs/var"}}}}},
    "$defs": {"var": {"properties": {"upper": {"type": "number"}}}}
  })");
  const ConfigIssue issue =
      One(schema, json::parse(R"({"design": {"variables": [{"upper": 1}, {"upper": "x"}]}})"));
  EXPECT_EQ(issue.pointer, "/design/variables/1/upper");
  EXPECT_EQ(issue.value, "\"x\"");
}

TEST(SchemaValidator, CollectsEveryIssueNotJustTheFirst) {
  const json schema = json::parse(R"({
    "type": "object", "additionalProperties": false, "required": ["name", "kind"],
    "properties": {"name": {"type": "string", "minLength": 1},
                   "threads": {"type": "integer", "minimum": 0},
                   "list": {"type": "array", "items": {"minimum": 0}}}
  })");
  const std::vector<ConfigIssue> issues =
      Issues(schema, json::parse(R"({"name": "", "threads": -1, "list": [-1, 0, -2], "x": 1})"));
  std::vector<std::string> pointers;
  for (const ConfigIssue& issue : issues) pointers.push_back(issue.pointer);
  EXPECT_EQ(pointers,
            (std::vector<std::string>{"/list/0", "/list/2", "/name", "/threads", "/kind", "/x"}));
}

TEST(SchemaValidator, LongValuesAreTruncated) {
  json big = json::array();
  for (int i = 0; i < 100; ++i) big.push_back(i);
  const ConfigIssue issue = One({{"type", "object"}}, big);
  EXPECT_LE(issue.value.size(), 80u);
  EXPECT_EQ(issue.value.substr(issue.value.size() - 3), "...");
  EXPECT_EQ(issue.value.substr(0, 5), "[0,1,");
}

TEST(SchemaValidator, OneOfReportsTheMeantBranch) {
  // Branches discriminated by "method": the issues of the branch whose const matches.
  const json schema = json::parse(R"({"oneOf": [
    {"properties": {"method": {"const": "grid"}, "levels": {"type": "integer", "minimum": 2}},
     "required": ["method", "levels"]},
    {"properties": {"method": {"const": "latin_hypercube"}, "points": {"type": "integer"}},
     "required": ["method", "points"]}
  ]})");
  EXPECT_TRUE(Issues(schema, {{"method", "grid"}, {"levels", 3}}).empty());
  const ConfigIssue issue = One(schema, {{"method", "grid"}, {"levels", 1}});
  EXPECT_EQ(issue.pointer, "/levels");
  EXPECT_EQ(issue.rule, "must be >= 2");
  EXPECT_EQ(One(schema, {{"method", "latin_hypercube"}}).rule, "required key 'points' is missing");
}

TEST(SchemaValidator, OneOfSummaryWhenNoBranchStandsOut) {
  const json schema = json::parse(R"({"oneOf": [{"type": "string"}, {"type": "number"}]})");
  const ConfigIssue issue = One(schema, true);
  EXPECT_EQ(issue.rule,
            "must match exactly one of the alternatives: (0) must be of type string (found "
            "boolean); (1) must be of type number (found boolean)");
}

TEST(SchemaValidator, OneOfRejectsSeveralMatches) {
  const json schema = json::parse(R"({"oneOf": [{"type": "number"}, {"minimum": 0}]})");
  EXPECT_TRUE(Issues(schema, -1).empty());
  EXPECT_EQ(One(schema, 1).rule,
            "must match exactly one alternative (oneOf), but matches alternatives 0, 1");
}

TEST(SchemaValidator, AnyOf) {
  const json schema =
      json::parse(R"({"anyOf": [{"required": ["lower"]}, {"required": ["upper"]}]})");
  EXPECT_TRUE(Issues(schema, {{"upper", 1}}).empty());
  EXPECT_TRUE(Issues(schema, {{"lower", 1}, {"upper", 2}}).empty());
  // Neither branch is "meant" more than the other: the first one with fewest issues.
  EXPECT_EQ(One(schema, json::object()).rule, "required key 'lower' is missing");
}

TEST(SchemaValidator, AllOfNotIfThenElse) {
  EXPECT_EQ(Issues(json::parse(R"({"allOf": [{"minimum": 0}, {"maximum": -1}]})"), 5).size(), 1u);
  EXPECT_EQ(One(json::parse(R"({"not": {"type": "null"}})"), nullptr).rule,
            "must not match the schema {\"type\":\"null\"}");
  const json conditional = json::parse(R"({
    "if": {"properties": {"kind": {"const": "categorical"}}, "required": ["kind"]},
    "then": {"required": ["choices"]}, "else": {"required": ["lower"]}})");
  EXPECT_EQ(One(conditional, {{"kind", "categorical"}}).pointer, "/choices");
  EXPECT_EQ(One(conditional, {{"kind", "continuous"}}).pointer, "/lower");
  EXPECT_TRUE(Issues(conditional, {{"lower", 0}}).empty());
}

TEST(SchemaValidator, BooleanSchemasAndAnnotations) {
  EXPECT_TRUE(Issues(true, 1).empty());
  EXPECT_EQ(One(false, 1).rule, "no value is allowed here");
  EXPECT_TRUE(Issues({{"description", "x"}, {"default", 3}, {"title", "t"}}, "anything").empty());
}

TEST(SchemaValidator, RefToRootAndDefinitions) {
  const json tree = json::parse(R"({
    "properties": {"child": {"$ref": "#"}, "n": {"$ref": "#/definitions/n"}},
    "definitions": {"n": {"type": "integer"}}, "additionalProperties": false})");
  EXPECT_TRUE(Issues(tree, json::parse(R"({"child": {"child": {"n": 1}}})")).empty());
  EXPECT_EQ(One(tree, json::parse(R"({"child": {"child": {"n": 1.5}}})")).pointer,
            "/child/child/n");
}

TEST(SchemaValidator, RefusesSchemasItCannotHonour) {
  EXPECT_THROW(SchemaValidator(json{{"uniqueItems", true}}), std::invalid_argument);
  EXPECT_THROW(SchemaValidator(json::parse(R"({"properties": {"a": {"format": "email"}}})")),
               std::invalid_argument);
  EXPECT_THROW(SchemaValidator(json{{"$ref", "#/$defs/missing"}}), std::invalid_argument);
  EXPECT_THROW(SchemaValidator(json{{"$ref", "other.json#/a"}}), std::invalid_argument);
  EXPECT_THROW(SchemaValidator(json{{"pattern", "(unclosed"}}), std::invalid_argument);
  EXPECT_THROW(SchemaValidator(json{{"type", "float"}}), std::invalid_argument);
  EXPECT_THROW(SchemaValidator(json::parse(R"({"items": [{"type": "number"}]})")),
               std::invalid_argument);
  try {
    SchemaValidator(json::parse(R"({"properties": {"a": {"uniqueItems": true}}})"));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("/properties/a/uniqueItems"), std::string::npos)
        << error.what();
  }
}

TEST(SchemaValidator, RefLoopIsReportedNotInfinite) {
  const json loop =
      json::parse(R"({"$defs": {"a": {"$ref": "#/$defs/b"}, "b": {"$ref": "#/$defs/a"}},
                                    "$ref": "#/$defs/a"})");
  EXPECT_FALSE(Issues(loop, 1).empty());
}

// A virtual test's parameters schema (configs/schema/tests/) is referenced for editors and not
// followed: the test checks its parameters itself. Any other outside reference is refused.
TEST(SchemaValidator, ATestParametersSchemaIsReferencedNotFollowed) {
  const json schema = {{"properties", {{"p", {{"$ref", "tests/cyclic_plate.schema.json"}}}}}};
  EXPECT_TRUE(Issues(schema, {{"p", {{"anything", -1}}}}).empty());
  EXPECT_THROW(SchemaValidator(json{{"$ref", "other.schema.json"}}), std::invalid_argument);
  EXPECT_THROW(SchemaValidator(json{{"$ref", "tests/../x.schema.json"}}), std::invalid_argument);
}

}  // namespace
}  // namespace interlock
