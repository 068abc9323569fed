// Binary mixtures against Peralta (2016), chapter V: §5.2 (40 % fines, PSR 2.1, Dmax tied to
// the rib length) and §5.3 ("Preparation and cyclic loading test"): BM50 444 coarse (30 mm) +
// 2,752 fine (14.3 mm) spheres; BM70 280 coarse + 1,732 fine (20 mm) spheres, the coarse size
// 0.7 × 60 mm = 42 mm (the text's "40 mm" is a slip, see ThesisCountsImplyFortyPercentFines).
//
// What the counts say about the thesis's box (it gives a 250 mm layer in a periodic domain and
// a 300 mm plate, not the domain's plan size):
//   solid volume BM50 = 444·π/6·0.030³ + 2752·π/6·0.0143³ = 10.49 L,
//   solid volume BM70 = 280·π/6·0.042³ + 1732·π/6·0.020³  = 18.12 L,
// so A·(1 − n) = 0.0420 m² and 0.0725 m² over a 250 mm layer. One box and one porosity cannot
// give both: BM70 holds 1.73 times BM50's solids. BM70 fits a plan a little wider than the
// plate at an ordinary loose porosity: 0.35 m × 0.35 m at n = 0.408 (or 0.3476 m square at
// n = 0.40). BM50 in that box would need n = 0.657, or a box only 0.26 m wide (narrower than
// the plate) at n = 0.40. But the BM50 counts are, to 0.2 %, what the BM70 volume holds of a
// mixture with Dmax = 36.0 mm = 0.6 × rib and Dmin = 17.1 mm (the fitted Dmax is 35.99 mm):
// the thesis's BM50 counts look computed for that size and then used with 30/14.3 mm spheres.
// These tests fix the inferred box (LayerBox's defaults) and check both readings.
#include "study/lab/gradation/binary_mixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/error.h"
#include "study/lab/gradation/sphere_volume.h"

namespace interlock::gradation {
namespace {

constexpr double kInferredPorosity = 0.408;  // BM70's counts in LayerBox{} (0.35 × 0.35 × 0.25)

double RelativeError(double value, double reference) {
  return std::abs(value - reference) / reference;
}

TEST(BinaryMixture, ThesisDiameters) {
  EXPECT_DOUBLE_EQ(ThesisBm50().CoarseDiameter(), 0.030);
  EXPECT_NEAR(ThesisBm50().FineDiameter(), 0.0143, 0.00005);  // 14.29 mm, rounded 14.3
  EXPECT_NEAR(ThesisBm70().CoarseDiameter(), 0.042, 1e-15);
  EXPECT_NEAR(ThesisBm70().FineDiameter(), 0.020, 1e-15);
}

TEST(BinaryMixture, ThesisCountsImplyFortyPercentFines) {
  auto fines = [](double dc, double nc, double df, double nf) {
    const double vf = nf * SphereVolume(df);
    return vf / (vf + nc * SphereVolume(dc));
  };
  EXPECT_NEAR(fines(0.030, 444, 0.0143, 2752), 0.40, 0.002);  // 0.4017
  EXPECT_NEAR(fines(0.042, 280, 0.020, 1732), 0.40, 0.001);   // 0.4005
  // With the text's 40 mm the BM70 counts would hold 43.6 % fines: 42 mm is meant.
  EXPECT_NEAR(fines(0.040, 280, 0.020, 1732), 0.436, 0.001);
}

TEST(BinaryMixture, ThesisSolidVolumes) {
  const double bm50 = 444 * SphereVolume(0.030) + 2752 * SphereVolume(0.0143);
  const double bm70 = 280 * SphereVolume(0.042) + 1732 * SphereVolume(0.020);
  EXPECT_NEAR(bm50, 10.49e-3, 0.01e-3);
  EXPECT_NEAR(bm70, 18.12e-3, 0.01e-3);
  // The inferred box holds the BM70 volume at the inferred porosity, to 0.1 %.
  EXPECT_NEAR(LayerBox{}.Volume() * (1.0 - kInferredPorosity), bm70, 0.001 * bm70);
  // A Dmax of 0.6 × rib at PSR 2.1 in BM70's volume: Dmax = 30 mm × (18.12 / 10.49)^(1/3).
  EXPECT_NEAR(0.030 * std::cbrt(bm70 / bm50), 0.036, 0.0001);
}

TEST(BinaryMixture, Bm70CountsInTheInferredBox) {
  const ParticleCounts c = BinaryMixtureCounts(ThesisBm70(), LayerBox{}, kInferredPorosity);
  EXPECT_EQ(c.coarse, 280);  // thesis 280
  EXPECT_EQ(c.fine, 1731);   // thesis 1,732
  EXPECT_LT(RelativeError(static_cast<double>(c.fine), 1732), 0.01);
  EXPECT_DOUBLE_EQ(c.porosity_used, kInferredPorosity);
  EXPECT_NEAR(c.CountedFinesMassFraction(), 0.40, 0.002);
}

TEST(BinaryMixture, Bm50CountsAreThoseOfA36MillimetreMixtureInTheSameBox) {
  BinaryMixtureSpec spec = ThesisBm50();
  spec.dmax_over_rib = 0.6;  // 36 mm, Dmin 17.14 mm
  const ParticleCounts c = BinaryMixtureCounts(spec, LayerBox{}, kInferredPorosity);
  EXPECT_LT(RelativeError(static_cast<double>(c.coarse), 444), 0.01);  // 445
  EXPECT_LT(RelativeError(static_cast<double>(c.fine), 2752), 0.01);   // 2,749
}

TEST(BinaryMixture, Bm50CountsWithThirtyMillimetreSpheresNeedALooserLayer) {
  // The literal reading: 30/14.3 mm spheres (PSR 30/14.3) fill the inferred box at n = 0.657.
  BinaryMixtureSpec spec = ThesisBm50();
  spec.size_ratio = 0.030 / 0.0143;
  const ParticleCounts c = BinaryMixtureCounts(spec, LayerBox{}, 0.657);
  EXPECT_LT(RelativeError(static_cast<double>(c.coarse), 444), 0.02);
  EXPECT_LT(RelativeError(static_cast<double>(c.fine), 2752), 0.02);
  // At the BM70 porosity the same box takes 1.73 times as many.
  const ParticleCounts dense = BinaryMixtureCounts(spec, LayerBox{}, kInferredPorosity);
  EXPECT_NEAR(static_cast<double>(dense.fine) / 2752, 1.72, 0.02);
}

TEST(BinaryMixture, CountsFollowTheVolumeAndRound) {
  const LayerBox layer{0.3, 0.4, 0.25};
  const ParticleCounts c = BinaryMixtureCounts(ThesisBm50(), layer, 0.4);
  EXPECT_DOUBLE_EQ(c.solid_volume, 0.3 * 0.4 * 0.25 * 0.6);
  EXPECT_EQ(c.coarse, std::llround(0.6 * c.solid_volume / SphereVolume(0.030)));
  EXPECT_EQ(c.fine, std::llround(0.4 * c.solid_volume / SphereVolume(0.030 / 2.1)));
  // Rounding leaves under half a sphere of each size.
  EXPECT_LE(std::abs(c.CountedSolidVolume() - c.solid_volume),
            0.5 * (SphereVolume(0.030) + SphereVolume(0.030 / 2.1)));
}

TEST(BinaryMixture, SingleSizeEnds) {
  BinaryMixtureSpec spec = ThesisBm50();
  spec.fines_mass_fraction = 0.0;
  EXPECT_EQ(BinaryMixtureCounts(spec, LayerBox{}, 0.4).fine, 0);
  spec.fines_mass_fraction = 1.0;
  EXPECT_EQ(BinaryMixtureCounts(spec, LayerBox{}, 0.4).coarse, 0);
  spec.size_ratio = 1.0;
  const ParticleCounts c = BinaryMixtureCounts(spec, LayerBox{}, 0.4);
  EXPECT_DOUBLE_EQ(c.fine_diameter, c.coarse_diameter);
}

// The InputError's path for a spec, layer and porosity.
std::string ErrorPath(const BinaryMixtureSpec& spec, const LayerBox& layer, double porosity) {
  try {
    BinaryMixtureCounts(spec, layer, porosity);
  } catch (const InputError& e) {
    EXPECT_FALSE(e.rule().empty());
    EXPECT_FALSE(e.value().empty());
    return e.where();
  }
  return "no error";
}

TEST(BinaryMixture, BadInputNamesTheField) {
  const LayerBox layer;
  BinaryMixtureSpec s = ThesisBm50();
  s.fines_mass_fraction = 1.2;
  EXPECT_EQ(ErrorPath(s, layer, 0.4), "gradation/fines_mass_fraction");
  s.fines_mass_fraction = -0.1;
  EXPECT_EQ(ErrorPath(s, layer, 0.4), "gradation/fines_mass_fraction");
  s = ThesisBm50();
  s.size_ratio = 0.9;
  EXPECT_EQ(ErrorPath(s, layer, 0.4), "gradation/size_ratio");
  s = ThesisBm50();
  s.dmax_over_rib = 0.0;
  EXPECT_EQ(ErrorPath(s, layer, 0.4), "gradation/dmax_over_rib");
  s = ThesisBm50();
  s.rib_length = -0.06;
  EXPECT_EQ(ErrorPath(s, layer, 0.4), "gradation/rib_length");
  s = ThesisBm50();
  s.dmax_over_rib = std::nan("");
  EXPECT_EQ(ErrorPath(s, layer, 0.4), "gradation/dmax_over_rib");
  EXPECT_EQ(ErrorPath(ThesisBm50(), layer, 1.0), "gradation/target_porosity");
  EXPECT_EQ(ErrorPath(ThesisBm50(), layer, -0.1), "gradation/target_porosity");
  EXPECT_EQ(ErrorPath(ThesisBm50(), LayerBox{0.35, 0.0, 0.25}, 0.4), "layer/length_y");
}

TEST(BinaryMixture, SpheresThatCannotFitAreRefused) {
  BinaryMixtureSpec s = ThesisBm50();
  s.dmax_over_rib = 5.0;  // Dmax 300 mm in a 250 mm layer
  try {
    BinaryMixtureCounts(s, LayerBox{}, 0.4);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "gradation/dmax_over_rib");
    EXPECT_NE(e.rule().find("layer thickness"), std::string::npos) << e.what();
  }
  s.dmax_over_rib = 2.0;  // 120 mm: fits the layer, not a 0.1 m box
  try {
    BinaryMixtureCounts(s, LayerBox{0.1, 0.3, 0.25}, 0.4);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.rule().find("periodic box"), std::string::npos) << e.what();
  }
}

TEST(BinaryMixture, AnEmptyLayerIsRefused) {
  EXPECT_THROW(BinaryMixtureCounts(ThesisBm70(), LayerBox{0.05, 0.05, 0.05}, 0.99), InputError);
}

TEST(BinaryMixture, TableIsTheDegenerateSieveCurve) {
  const SieveTable t = BinaryMixtureTable(ThesisBm50());
  ASSERT_EQ(t.sizes.size(), 4u);
  EXPECT_DOUBLE_EQ(t.sizes[0], t.sizes[1]);
  EXPECT_DOUBLE_EQ(t.sizes[2], 0.030);
  EXPECT_DOUBLE_EQ(t.percent_passing[1], 40.0);
  EXPECT_DOUBLE_EQ(t.percent_passing[2], 40.0);
  EXPECT_NO_THROW(Validate(t));
  BinaryMixtureSpec one = ThesisBm50();
  one.size_ratio = 1.0;
  EXPECT_EQ(BinaryMixtureTable(one).sizes.size(), 2u);
  EXPECT_NO_THROW(Validate(BinaryMixtureTable(one)));
}

}  // namespace
}  // namespace interlock::gradation
