// "Default options are valid": every shipped config in configs/examples/ parses without an
// issue, and one per study kind exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "study/config/study_parser.h"

namespace interlock {
namespace {

const std::filesystem::path kExamples =
    std::filesystem::path(INTERLOCK_SOURCE_DIR) / "configs/examples";

TEST(ExampleConfigs, EveryShippedConfigIsValid) {
  std::set<StudyKind> kinds;
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    try {
      const StudySpec spec = LoadStudyFile(entry.path().string());
      kinds.insert(spec.kind);
      EXPECT_EQ(spec.test.name, "analytic") << entry.path();
    } catch (const ConfigError& error) {
      ADD_FAILURE() << error.what();
    }
  }
  EXPECT_GE(count, 4);
  EXPECT_EQ(kinds, (std::set<StudyKind>{StudyKind::kSingle, StudyKind::kSweep, StudyKind::kOptimize,
                                        StudyKind::kCalibrate}));
}

TEST(ExampleConfigs, OptimizeExampleValues) {
  const StudySpec spec = LoadStudyFile((kExamples / "analytic_optimize.json").string());
  EXPECT_EQ(spec.test.parameters.at("function"), "rosenbrock");
  EXPECT_EQ(spec.test.parameters.at("noise_std"), 0.0);
  ASSERT_EQ(spec.design.variables.size(), 2u);
  EXPECT_EQ(spec.design.variables[0].initial, -1.2);
  EXPECT_EQ(spec.search.algorithm, "LN_COBYLA");
  EXPECT_EQ(spec.search.maxeval, 200);
}

}  // namespace
// The study schema sends an editor to each test's parameters schema: every test name it allows
// has a branch whose file is shipped in configs/schema/tests/ (written by interlock describe).
TEST(ExampleConfigs, TheStudySchemaReferencesEveryTestsParametersSchema) {
  const nlohmann::json schema = nlohmann::json::parse(StudySchemaText());
  const nlohmann::json& test = schema.at("$defs").at("test");
  std::set<std::string> referenced;
  for (const nlohmann::json& branch : test.at("allOf")) {
    const std::string name = branch.at("if").at("properties").at("name").at("const");
    const std::string ref =
        branch.at("then").at("properties").at("parameters").at("$ref").get<std::string>();
    EXPECT_EQ(ref, "tests/" + name + ".schema.json");
    EXPECT_TRUE(std::filesystem::exists(std::string(INTERLOCK_SOURCE_DIR) + "/configs/schema/" +
                                        ref))
        << ref;
    referenced.insert(name);
  }
  for (const nlohmann::json& name : test.at("properties").at("name").at("enum")) {
    EXPECT_TRUE(referenced.count(name.get<std::string>())) << name;
  }
}

}  // namespace interlock
