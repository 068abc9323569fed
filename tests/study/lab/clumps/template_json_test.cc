// User clump templates from JSON: errors name the JSON path, the value and the rule.
#include "study/lab/clumps/template_json.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "engine/error.h"
#include "study/lab/clumps/builtin_templates.h"

namespace interlock::clumps {
namespace {

using nlohmann::json;

InputError ErrorOf(const std::string& text) {
  try {
    ParseClumpTemplates(json::parse(text));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << text;
  return InputError("", "", "");
}

constexpr const char* kTwo = R"({"templates": [
  {"name": "pair", "pebbles": [{"position": [0, 0, 0], "radius": 0.01},
                               {"position": [0.015, 0, 0], "radius": 0.005}]},
  {"name": "single", "pebbles": [{"position": [0, 0, 0], "radius": 0.02}]}]})";

TEST(TemplateJson, ReadsAListAndASingleTemplate) {
  const std::vector<ClumpTemplate> list = ParseClumpTemplates(json::parse(kTwo));
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].name, "pair");
  ASSERT_EQ(list[0].pebbles.size(), 2u);
  EXPECT_DOUBLE_EQ(list[0].pebbles[1].position.x, 0.015);
  EXPECT_DOUBLE_EQ(list[0].pebbles[1].radius, 0.005);
  const std::vector<ClumpTemplate> one = ParseClumpTemplates(
      json::parse(R"({"name": "s", "pebbles": [{"position": [1, 2, 3], "radius": 0.5}]})"));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_DOUBLE_EQ(one[0].pebbles[0].position.z, 3.0);
}

TEST(TemplateJson, BadRadiusNamesItsPath) {
  const InputError e = ErrorOf(R"({"templates": [{"name": "t", "pebbles": [
      {"position": [0, 0, 0], "radius": 0.01}, {"position": [0, 0, 0.01], "radius": 0.01},
      {"position": [0, 0, 0.02], "radius": 0.01},
      {"position": [0, 0, 0.03], "radius": -0.01}]}]})");
  EXPECT_EQ(e.where(), "templates[0].pebbles[3].radius") << e.what();
  EXPECT_EQ(e.value(), "-0.01");
  EXPECT_NE(e.rule().find("positive"), std::string::npos);
  const InputError text = ErrorOf(
      R"({"templates": [{"name": "t", "pebbles": [{"position": [0, 0, 0], "radius": "big"}]}]})");
  EXPECT_EQ(text.where(), "templates[0].pebbles[0].radius");
  EXPECT_EQ(text.value(), "\"big\"");
  EXPECT_EQ(text.rule(), "must be a number");
}

TEST(TemplateJson, BadPositionNamesItsPath) {
  EXPECT_EQ(ErrorOf(R"({"name": "t", "pebbles": [{"position": [0, 0], "radius": 1}]})").where(),
            "pebbles[0].position");
  EXPECT_EQ(
      ErrorOf(R"({"name": "t", "pebbles": [{"position": [0, null, 0], "radius": 1}]})").where(),
      "pebbles[0].position[1]");
}

TEST(TemplateJson, DetachedPebbleNamesThePebble) {
  const InputError e = ErrorOf(R"({"templates": [
      {"name": "ok", "pebbles": [{"position": [0, 0, 0], "radius": 1}]},
      {"name": "apart", "pebbles": [{"position": [0, 0, 0], "radius": 1},
                                    {"position": [1, 0, 0], "radius": 1},
                                    {"position": [9, 0, 0], "radius": 1}]}]})");
  EXPECT_EQ(e.where(), "templates[1].pebbles[2]") << e.what();
  EXPECT_NE(e.rule().find("connected"), std::string::npos);
}

TEST(TemplateJson, StructureErrors) {
  const InputError typo =
      ErrorOf(R"({"name": "t", "pebbles": [{"position": [0, 0, 0], "radus": 1}]})");
  EXPECT_EQ(typo.where(), "pebbles[0].radus");
  EXPECT_NE(typo.rule().find("did you mean 'radius'?"), std::string::npos) << typo.what();
  EXPECT_EQ(ErrorOf(R"({"name": "t", "pebbles": [{"position": [0, 0, 0]}]})").where(),
            "pebbles[0].radius");  // missing
  EXPECT_EQ(ErrorOf(R"({"name": "t", "pebbles": []})").where(), "pebbles");
  EXPECT_EQ(ErrorOf(R"({"name": "", "pebbles": [{"position": [0, 0, 0], "radius": 1}]})").where(),
            "name");
  EXPECT_EQ(ErrorOf(R"({"templates": []})").where(), "templates");
  EXPECT_EQ(ErrorOf(R"({"templates": [3]})").where(), "templates[0]");
  EXPECT_EQ(ErrorOf(R"([1, 2])").where(), "(document)");
  const InputError twice = ErrorOf(R"({"templates": [
      {"name": "a", "pebbles": [{"position": [0, 0, 0], "radius": 1}]},
      {"name": "a", "pebbles": [{"position": [0, 0, 0], "radius": 2}]}]})");
  EXPECT_EQ(twice.where(), "templates[1].name");
  EXPECT_NE(twice.rule().find("repeats"), std::string::npos);
}

// The stored heaps docs/studies/repose/repose-round-unit-N/ were poured from configs (kept there
// as config.json) that wrote the rounder family as inline templates before it was built in
// (docs/repose-test-log.md); their positions were written to 1e-12 m. Those heaps stand
// for "peralta-round-N" only while the two are the same clump.
TEST(TemplateJson, RoundUnitConfigsHoldTheBuiltInRoundFamily) {
  for (int n : {3, 5, 6, 9, 11}) {
    const std::string path = std::string(INTERLOCK_SOURCE_DIR) +
                             "/docs/studies/repose/repose-round-unit-" + std::to_string(n) +
                             "/config.json";
    SCOPED_TRACE(path);
    std::ifstream file(path);
    ASSERT_TRUE(file) << "cannot open " << path;
    const json config = json::parse(file);
    const std::vector<ClumpTemplate> inline_template =
        ParseClumpTemplates(config.at("test").at("parameters").at("template"));
    ASSERT_EQ(inline_template.size(), 1u);
    const ClumpTemplate built_in = BuiltinTemplate("peralta-round-" + std::to_string(n));
    ASSERT_EQ(inline_template[0].pebbles.size(), built_in.pebbles.size());
    for (std::size_t i = 0; i < built_in.pebbles.size(); ++i) {
      SCOPED_TRACE(i);
      EXPECT_NEAR(inline_template[0].pebbles[i].radius, built_in.pebbles[i].radius, 1e-15);
      EXPECT_LT(Norm(inline_template[0].pebbles[i].position - built_in.pebbles[i].position), 1e-12);
    }
  }
}

}  // namespace
}  // namespace interlock::clumps
