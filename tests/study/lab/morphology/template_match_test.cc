// Choosing a template for target AI and FE.
#include "study/lab/morphology/template_match.h"

#include <gtest/gtest.h>

#include "engine/error.h"
#include "study/lab/clumps/builtin_templates.h"

namespace interlock::morphology {
namespace {

std::vector<clumps::ClumpTemplate> Family() {
  std::vector<clumps::ClumpTemplate> family;
  for (int k = 0; k <= 8; ++k) family.push_back(clumps::PeraltaClump(k));
  return family;
}

TEST(TemplateMatch, PicksTheTemplateWithTheTargetIndices) {
  MatchOptions no_stretch;
  no_stretch.stretch = false;
  const std::vector<clumps::ClumpTemplate> family = Family();
  // Aim at the measured indices of peralta-7: it must come back, unstretched, at distance 0.
  const MorphologyReport seven = Analyze(family[4].pebbles);
  const TemplateMatch m =
      BestTemplateFor(seven.angularity_index_deg, seven.flat_elongated_ratio, family, no_stretch);
  EXPECT_EQ(m.candidate, "peralta-7");
  EXPECT_EQ(m.clump.name, "peralta-7");
  EXPECT_DOUBLE_EQ(m.stretch, 1.0);
  EXPECT_NEAR(m.distance, 0.0, 1e-12);
}

TEST(TemplateMatch, StretchRaisesFlatAndElongatedUntilPebblesLetGo) {
  const clumps::ClumpTemplate three = clumps::PeraltaClump(0);
  const clumps::ClumpTemplate longer = StretchedAlongZ(three, 1.4);
  EXPECT_EQ(longer.name, "peralta-3@s1.4");
  EXPECT_DOUBLE_EQ(longer.pebbles[1].position.z, 1.4 * three.pebbles[1].position.z);
  EXPECT_DOUBLE_EQ(longer.pebbles[1].radius, three.pebbles[1].radius);
  EXPECT_GT(Analyze(longer.pebbles).flat_elongated_ratio,
            Analyze(three.pebbles).flat_elongated_ratio + 0.3);
  EXPECT_TRUE(StretchedAlongZ(three, 1.6).FindProblem().has_value());  // top pebble detached
}

// Georgia quarries (Peralta Table 3.2): AI 443-551°, FE 2.4-3.1. The family reaches the AI band
// but only the bottom of the FE band (2.4 at most with centre stretching): the match says how
// far off it is.
TEST(TemplateMatch, GeorgiaTargetsWithStretch) {
  const std::vector<clumps::ClumpTemplate> family = Family();
  MatchOptions no_stretch;
  no_stretch.stretch = false;
  const TemplateMatch plain = BestTemplateFor(497.0, 2.75, family, no_stretch);
  const TemplateMatch stretched = BestTemplateFor(497.0, 2.75, family);
  EXPECT_LE(stretched.distance, plain.distance);
  EXPECT_GT(stretched.stretch, 1.0);
  EXPECT_GT(stretched.report.flat_elongated_ratio, plain.report.flat_elongated_ratio);
  EXPECT_GT(stretched.report.angularity_index_deg, 443.0 - 54.0);
  EXPECT_LT(stretched.report.angularity_index_deg, 551.0 + 54.0);
  EXPECT_NO_THROW(stretched.clump.Validate());
}

TEST(TemplateMatch, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(MatchOptions{}.Validate());
  EXPECT_NO_THROW(SurfaceTextureOptions{}.Validate());
  EXPECT_NO_THROW(clumps::PeraltaFamilyOptions{}.Validate());
}

TEST(TemplateMatch, BadInputIsAnError) {
  EXPECT_THROW(BestTemplateFor(500, 2.5, {}), InputError);
  EXPECT_THROW(BestTemplateFor(500, 0.5, Family()), InputError);
  EXPECT_THROW(BestTemplateFor(-1, 2.5, Family()), InputError);
  MatchOptions o;
  o.max_stretch = 0.5;
  EXPECT_THROW(BestTemplateFor(500, 2.5, Family(), o), InputError);
  EXPECT_THROW(BestTemplateFor(500, 2.5, {clumps::ClumpTemplate{"empty", {}}}), InputError);
}

}  // namespace
}  // namespace interlock::morphology
