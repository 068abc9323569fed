// Clump templates: validation, size and scaling, and the built-ins.
#include "study/lab/clumps/clump_template.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/error.h"
#include "study/lab/clumps/builtin_templates.h"

namespace interlock::clumps {
namespace {

// The InputError a call throws (fails the test when it throws none).
template <typename F>
InputError ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", "", "");
}

ClumpTemplate Pair() { return {"pair", {{{0, 0, 0}, 1.0}, {{1.5, 0, 0}, 0.5}}}; }

TEST(ClumpTemplate, ValidTemplatesPass) {
  EXPECT_NO_THROW(Pair().Validate());
  for (const std::string& name : BuiltinTemplateNames()) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(BuiltinTemplate(name).Validate());
  }
}

TEST(ClumpTemplate, EmptyIsAnError) {
  const InputError e = ErrorOf([] { ClumpTemplate{"nothing", {}}.Validate(); });
  EXPECT_NE(e.where().find("'nothing'"), std::string::npos) << e.what();
  EXPECT_NE(e.rule().find("at least one pebble"), std::string::npos) << e.what();
}

TEST(ClumpTemplate, NonPositiveOrNonFiniteRadiusIsAnError) {
  for (double r : {0.0, -0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    ClumpTemplate t = Pair();
    t.pebbles[1].radius = r;
    const InputError e = ErrorOf([&] { t.Validate(); });
    EXPECT_EQ(e.where(), "clump template 'pair' pebble 1 radius") << e.what();
    EXPECT_NE(e.rule().find("positive"), std::string::npos) << e.what();
  }
}

TEST(ClumpTemplate, NonFinitePositionIsAnError) {
  ClumpTemplate t = Pair();
  t.pebbles[0].position.y = std::nan("");
  EXPECT_EQ(ErrorOf([&] { t.Validate(); }).where(), "clump template 'pair' pebble 0 position");
}

TEST(ClumpTemplate, DisconnectedNamesTheFirstPebbleOfTheDetachedPiece) {
  // Pebbles 0-1 and 3 form one piece (3 touches 1 exactly); 2 and 4 form another.
  ClumpTemplate t{"broken",
                  {{{0, 0, 0}, 1.0},
                   {{1.5, 0, 0}, 1.0},
                   {{10, 0, 0}, 1.0},
                   {{3.5, 0, 0}, 1.0},
                   {{11, 0, 0}, 0.5}}};
  const InputError e = ErrorOf([&] { t.Validate(); });
  EXPECT_EQ(e.where(), "clump template 'broken' pebble 2") << e.what();
  EXPECT_NE(e.rule().find("connected"), std::string::npos) << e.what();
}

TEST(ClumpTemplate, TouchingPebblesAreConnected) {
  ClumpTemplate t{"tangent", {{{0, 0, 0}, 0.3}, {{0.1, 0.5, 0}, 0.7}}};
  t.pebbles[1].position = {0.0, 1.0, 0.0};  // distance 1 = 0.3 + 0.7
  EXPECT_NO_THROW(t.Validate());
  t.pebbles[1].position.y = 1.001;
  EXPECT_THROW(t.Validate(), InputError);
}

TEST(ClumpTemplate, SizesOfTwoPebbles) {
  const ClumpTemplate t = Pair();
  EXPECT_DOUBLE_EQ(t.LargestDimension(), 1.0 + 1.5 + 0.5);
  const Extent e = t.Bounds();
  EXPECT_DOUBLE_EQ(e.lower.x, -1.0);
  EXPECT_DOUBLE_EQ(e.upper.x, 2.0);
  EXPECT_DOUBLE_EQ(e.Size().y, 2.0);
  EXPECT_DOUBLE_EQ(e.LargestSide(), 3.0);
}

TEST(ClumpTemplate, UnionVolumeCountsOverlapsOnce) {
  const double sphere = 4.0 / 3.0 * std::numbers::pi;
  EXPECT_NEAR(UnionVolume({{{0, 0, 0}, 1.0}}), sphere, 2e-4 * sphere);
  // Two unit spheres d apart: 2 V - lens, lens = π (4 + d)(2 - d)² / 12.
  const double d = 1.2;
  const double lens = std::numbers::pi * (4 + d) * (2 - d) * (2 - d) / 12.0;
  EXPECT_NEAR(UnionVolume({{{0, 0, 0}, 1.0}, {{0, 0.6 * d, 0.8 * d}, 1.0}}), 2 * sphere - lens,
              3e-4 * sphere);
  EXPECT_NEAR(UnionVolume({{{0, 0, 0}, 1.0}, {{5, 0, 0}, 1.0}}), 2 * sphere, 5e-4 * sphere);
}

TEST(ClumpTemplate, ScaledToLargestDimension) {
  const ClumpTemplate s = Pair().Scaled(0.03);
  EXPECT_NEAR(s.LargestDimension(), 0.03, 1e-15);
  EXPECT_DOUBLE_EQ(s.pebbles[1].radius / s.pebbles[0].radius, 0.5);
  EXPECT_EQ(s.name, "pair");
}

TEST(ClumpTemplate, ScaledToVolumeEquivalentDiameter) {
  const ClumpTemplate t = BuiltinTemplate("peralta-6");
  const ClumpTemplate s = t.Scaled(0.02, SizeMeasure::kVolumeEquivalentDiameter);
  EXPECT_NEAR(s.VolumeEquivalentDiameter(), 0.02, 1e-9);
  EXPECT_GT(s.LargestDimension(), 0.02);  // a clump is longer than its equivalent sphere
  const ClumpTemplate sphere =
      BuiltinTemplate("sphere").Scaled(0.05, SizeMeasure::kVolumeEquivalentDiameter);
  EXPECT_NEAR(sphere.pebbles[0].radius, 0.025, 0.025 * 1e-4);
}

TEST(ClumpTemplate, NonPositiveTargetSizeNamesTheTemplate) {
  for (double size : {0.0, -1.0, std::nan("")}) {
    const InputError e = ErrorOf([&] { Pair().Scaled(size); });
    EXPECT_EQ(e.where(), "clump template 'pair' target size") << e.what();
  }
}

TEST(BuiltinTemplates, ThesisFamilyCounts) {
  EXPECT_EQ(BuiltinTemplate("sphere").pebbles.size(), 1u);
  for (const std::string family : {"peralta-", "peralta-round-"}) {
    for (int n = 3; n <= 11; ++n) {
      SCOPED_TRACE(family + std::to_string(n));
      const ClumpTemplate t = BuiltinTemplate(family + std::to_string(n));
      EXPECT_EQ(t.name, family + std::to_string(n));
      EXPECT_EQ(t.pebbles.size(), static_cast<std::size_t>(n));
      // Each member holds the previous one plus one mid-section pebble.
      if (n > 3) {
        const ClumpTemplate prev = BuiltinTemplate(family + std::to_string(n - 1));
        for (std::size_t i = 0; i < prev.pebbles.size(); ++i) {
          EXPECT_EQ(t.pebbles[i].position, prev.pebbles[i].position);
        }
      }
    }
  }
  EXPECT_EQ(BuiltinTemplate("surcharge-66").pebbles.size(), 66u);
}

// The rounder family (builtin_templates.h) moves only the top and bottom pebbles: 0.6 R from the
// middle centre instead of 1.1 R, so the 3-pebble unit is 2.6 R long instead of 3.6 R.
TEST(BuiltinTemplates, RoundFamilyMovesOnlyTheTopAndBottomPebbles) {
  for (int n = 3; n <= 11; ++n) {
    SCOPED_TRACE(n);
    const ClumpTemplate round = BuiltinTemplate("peralta-round-" + std::to_string(n));
    const ClumpTemplate elongated = BuiltinTemplate("peralta-" + std::to_string(n));
    ASSERT_EQ(round.pebbles.size(), elongated.pebbles.size());
    for (std::size_t i = 0; i < round.pebbles.size(); ++i) {
      EXPECT_EQ(round.pebbles[i].radius, elongated.pebbles[i].radius);
      if (i == 1 || i == 2) continue;
      EXPECT_EQ(round.pebbles[i].position, elongated.pebbles[i].position);
    }
    EXPECT_DOUBLE_EQ(round.pebbles[1].position.z, 0.006);
    EXPECT_DOUBLE_EQ(round.pebbles[2].position.z, -0.006);
  }
  EXPECT_NEAR(BuiltinTemplate("peralta-round-3").Bounds().Size().z, 0.026, 1e-15);
  EXPECT_NEAR(BuiltinTemplate("peralta-3").Bounds().Size().z, 0.036, 1e-15);
  EXPECT_EQ(RoundUnitFamily().name_prefix, "peralta-round");
  EXPECT_NO_THROW(RoundUnitFamily().Validate());
}

TEST(BuiltinTemplates, PlatesReachTheirDiameter) {
  const ClumpTemplate plate = BuiltinTemplate("loading-plate");
  const Extent e = plate.Bounds();
  EXPECT_NEAR(e.Size().x, 0.3, 0.3 * 0.01);
  EXPECT_LE(e.LargestSide(), 0.3 + 1e-12);
  EXPECT_DOUBLE_EQ(e.Size().z, 0.02);
  const ClumpTemplate small = LoadingPlate(0.2, 0.005);
  EXPECT_NEAR(small.Bounds().Size().y, 0.2, 0.2 * 0.01);
  EXPECT_NO_THROW(small.Validate());
  EXPECT_NEAR(SurchargeClump(0.5).Bounds().Size().x, 0.5, 0.5 * 0.01);
  EXPECT_EQ(LoadingPlate(0.02, 0.01).pebbles.size(), 1u);  // a plate one pebble wide
}

TEST(BuiltinTemplates, BadPlateArgumentsAreErrors) {
  EXPECT_EQ(ErrorOf([] { LoadingPlate(0.01, 0.01); }).where(), "loading plate diameter");
  EXPECT_EQ(ErrorOf([] { LoadingPlate(0.3, 0.0); }).where(), "loading plate pebble radius");
  EXPECT_EQ(ErrorOf([] { SurchargeClump(-1); }).where(), "surcharge clump diameter");
  EXPECT_THROW(PeraltaClump(9), InputError);
  PeraltaFamilyOptions detached;
  detached.axial_offset_ratio = 1.8;  // top pebble (0.7 R) would float above the middle one
  EXPECT_EQ(ErrorOf([&] { PeraltaClump(0, detached); }).where(), "clump family axial_offset_ratio");
  PeraltaFamilyOptions nameless;
  nameless.name_prefix.clear();
  EXPECT_EQ(ErrorOf([&] { PeraltaClump(0, nameless); }).where(), "clump family name_prefix");
}

TEST(BuiltinTemplates, UnknownNameSuggestsTheClosest) {
  const InputError e = ErrorOf([] { BuiltinTemplate("peralta_11"); });
  EXPECT_EQ(e.where(), "clump template");
  EXPECT_EQ(e.value(), "\"peralta_11\"");
  EXPECT_NE(e.rule().find("did you mean 'peralta-11'?"), std::string::npos) << e.what();
  EXPECT_NE(e.rule().find("loading-plate"), std::string::npos) << e.what();
  EXPECT_NE(ErrorOf([] { BuiltinTemplate("Sphere"); }).rule().find("'sphere'"), std::string::npos);
}

}  // namespace
}  // namespace interlock::clumps
