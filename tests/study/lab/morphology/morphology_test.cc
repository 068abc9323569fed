// Shape indices of whole clumps: spheres, chains, the thesis family; resolution and scale.
#include "study/lab/morphology/morphology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/error.h"
#include "study/lab/clumps/builtin_templates.h"

namespace interlock::morphology {
namespace {

using clumps::BuiltinTemplate;
using clumps::Pebble;

std::vector<Pebble> Chain(int k, double r = 0.005) {
  std::vector<Pebble> chain;
  for (int i = 0; i < k; ++i) chain.push_back({{(2 * i - (k - 1)) * r, 0.0, 0.0}, r});
  return chain;
}

// A sphere, then one built-in family's members from 3 to 11 pebbles ("peralta-", the elongated
// main unit, or "peralta-round-").
std::vector<std::string> Family(const std::string& prefix = "peralta-") {
  std::vector<std::string> names = {"sphere"};
  for (int n = 3; n <= 11; ++n) names.push_back(prefix + std::to_string(n));
  return names;
}

TEST(Morphology, SphereIsRoundAndEquant) {
  const MorphologyReport r = Analyze(BuiltinTemplate("sphere").pebbles);
  EXPECT_LE(r.angularity_index_deg, 10.0);
  EXPECT_NEAR(r.flat_elongated_ratio, 1.0, 0.01);
  EXPECT_LT(r.surface_texture_index, 0.5);
  for (const ViewReport& v : r.views) {
    EXPECT_NEAR(v.dimensions.longest, 0.02, 0.02 * 0.01);
    EXPECT_NEAR(v.dimensions.perpendicular, 0.02, 0.02 * 0.01);
  }
}

TEST(Morphology, ChainHasItsAspectRatio) {
  for (int k : {2, 3, 5}) {
    SCOPED_TRACE(k);
    const MorphologyReport r = Analyze(Chain(k));
    EXPECT_NEAR(r.flat_elongated_ratio, k, 0.03 * k);
    // Dimensions within 1.5 pixels (flat_elongated.h); a pixel is 1/200 of the chain's length.
    const double pixel = 0.01 * k / 200;
    EXPECT_NEAR(r.views[0].dimensions.longest, 0.01 * k, 1.5 * pixel);  // front: along x
    EXPECT_NEAR(r.views[2].dimensions.longest, 0.01, 1.5 * pixel);      // side: a disc
    // The literal reading (width across the longest chord) agrees to a few percent: the longest
    // chord of a digital chain runs slightly askew, corner to corner, so its width is larger.
    EXPECT_NEAR(r.flat_elongated_literal, k, 0.03 * k);
  }
}

// Peralta (§3.3, Figure 3.15): adding mid-section pebbles raises the clump's AI. With our
// proportions (builtin_templates.h) it rises at every added pebble, in both families.
TEST(Morphology, AngularityGrowsWithMidSectionPebbles) {
  for (const std::string prefix : {"peralta-", "peralta-round-"}) {
    double previous = -std::numeric_limits<double>::infinity();
    for (const std::string& name : Family(prefix)) {
      SCOPED_TRACE(name);
      const double ai = Analyze(BuiltinTemplate(name).pebbles).angularity_index_deg;
      EXPECT_GT(ai, previous + 20.0);
      previous = ai;
    }
  }
}

// FE of the three-pebble units from their dimensions: the longest (front view, along z: 3.6 R
// elongated, 2.6 R round) over the smallest perpendicular one (the middle pebble's 2 R), within
// the 1% stated in morphology.h.
TEST(Morphology, MainUnitsHaveTheirAspectRatio) {
  EXPECT_NEAR(Analyze(BuiltinTemplate("peralta-3").pebbles).flat_elongated_ratio, 1.8, 0.018);
  EXPECT_NEAR(Analyze(BuiltinTemplate("peralta-round-3").pebbles).flat_elongated_ratio, 1.3, 0.013);
}

TEST(Morphology, GeorgiaBandIsInsideTheFamilyRange) {
  // Peralta's Table 3.2 quarries (AI 443-551°) fall between the family's ends.
  EXPECT_LT(Analyze(BuiltinTemplate("peralta-3").pebbles).angularity_index_deg, 443.0);
  EXPECT_GT(Analyze(BuiltinTemplate("peralta-11").pebbles).angularity_index_deg, 551.0);
}

// Tolerance stated in morphology.h: 200 vs 400 pixels within 3% in AI, 1% in FE (measured:
// about 1% and 0.5%). The flat plates are left out: their 2-radius thickness spans a dozen
// pixels at 200.
TEST(Morphology, StableUnderResolution) {
  MorphologyOptions fine;
  fine.silhouette.resolution = 400;
  std::vector<std::string> names = Family();
  for (int n = 3; n <= 11; ++n) names.push_back("peralta-round-" + std::to_string(n));
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const std::vector<Pebble> pebbles = BuiltinTemplate(name).pebbles;
    const MorphologyReport coarse = Analyze(pebbles);
    const MorphologyReport sharp = Analyze(pebbles, fine);
    EXPECT_NEAR(coarse.angularity_index_deg, sharp.angularity_index_deg,
                std::max(3.0, 0.03 * sharp.angularity_index_deg));
    EXPECT_NEAR(coarse.flat_elongated_ratio, sharp.flat_elongated_ratio,
                0.01 * sharp.flat_elongated_ratio);
  }
}

TEST(Morphology, IndependentOfSizeAndPosition) {
  const clumps::ClumpTemplate t = BuiltinTemplate("peralta-7");
  const double factor = 0.2 / t.LargestDimension();
  clumps::ClumpTemplate moved = t.Scaled(0.2);
  for (Pebble& p : moved.pebbles) p.position += Vec3{3.0, -1.0, 0.5};
  const MorphologyReport a = Analyze(t.pebbles);
  const MorphologyReport b = Analyze(moved.pebbles);
  EXPECT_NEAR(a.angularity_index_deg, b.angularity_index_deg, 0.01 * a.angularity_index_deg);
  EXPECT_NEAR(a.flat_elongated_ratio, b.flat_elongated_ratio, 1e-3);
  EXPECT_NEAR(a.views[1].area * factor * factor, b.views[1].area, 1e-3 * b.views[1].area);
}

TEST(Morphology, AreaWeightedMeanOfViews) {
  const MorphologyReport r = Analyze(BuiltinTemplate("peralta-5").pebbles);
  double weighted = 0.0;
  double area = 0.0;
  for (const ViewReport& v : r.views) {
    weighted += v.angularity_deg * v.area;
    area += v.area;
  }
  EXPECT_NEAR(r.angularity_index_deg, weighted / area, 1e-9);
  EXPECT_EQ(r.views[1].view, View::kTop);
}

TEST(SurfaceTexture, AsperitiesBelowTheDiscAreLost) {
  // A smooth disc loses almost nothing; one ringed with pebbles narrower than the opening disc
  // (2 cycles × 0.5% of the extent) loses its ring.
  std::vector<Pebble> rough = {{{0, 0, 0}, 1.0}};
  for (int k = 0; k < 72; ++k) {
    const double a = 2 * 3.141592653589793 * k / 72;
    rough.push_back({{1.0 * std::cos(a), 1.0 * std::sin(a), 0.0}, 0.012});
  }
  const MorphologyReport smooth = Analyze({{{0, 0, 0}, 1.0}});
  const MorphologyReport textured = Analyze(rough);
  // The ring's bumps hold about 0.5% of the top view's area; a pixel-wide disc resolves them
  // only partly, so about 0.2% is lost.
  EXPECT_LT(smooth.views[1].surface_texture, 0.02);
  EXPECT_GT(textured.views[1].surface_texture, 0.1);
}

TEST(SurfaceTexture, OpeningRemovesThinSpikes) {
  BinaryImage image;
  image.width = image.height = 40;
  image.pixel_size = 1.0;
  image.pixels.assign(40 * 40, 0);
  for (int j = 5; j < 25; ++j) {
    for (int i = 5; i < 25; ++i) image.pixels[image.Index(i, j)] = 1;
  }
  for (int i = 25; i < 35; ++i) image.pixels[image.Index(i, 15)] = 1;  // a 1-pixel spike
  const BinaryImage opened = Opening(image, 2.0);
  EXPECT_FALSE(opened.At(30, 15));
  EXPECT_TRUE(opened.At(15, 15));
  EXPECT_FALSE(opened.At(5, 5));  // the square's corner pixel is rounded off (√8 > 2)
  EXPECT_TRUE(opened.At(6, 6));
  // 2 cycles × 0.5% of a 200-pixel extent: the same 2-pixel opening.
  EXPECT_NEAR(SurfaceTexture(image, 200.0),
              100.0 * (410.0 - static_cast<double>(opened.Count())) / 410.0, 1e-9);
}

TEST(Morphology, BadInputIsAnError) {
  EXPECT_THROW(Analyze({}), InputError);
  EXPECT_THROW(Analyze({{{0, 0, 0}, -1.0}}), InputError);
  MorphologyOptions o;
  o.silhouette.resolution = 8;
  EXPECT_THROW(Analyze(BuiltinTemplate("sphere").pebbles, o), InputError);
  EXPECT_NO_THROW(MorphologyOptions{}.Validate());
}

}  // namespace
}  // namespace interlock::morphology
