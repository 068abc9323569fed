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
}  // namespace interlock
