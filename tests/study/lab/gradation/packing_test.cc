// Random loose packing: no overlaps (checked pair by pair), everything inside, determinism,
// the errors for an overfull region and for spheres that cannot fit, and the solid fractions.
#include "study/lab/gradation/packing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/error.h"
#include "study/lab/gradation/binary_mixture.h"
#include "study/lab/gradation/sieve_gradation.h"
#include "study/lab/gradation/sphere_volume.h"

namespace interlock::gradation {
namespace {

// Every pair by the minimum image (periodic x, y as flagged): the smallest surface clearance.
double SmallestClearance(const std::vector<Vec3>& c, const std::vector<double>& d,
                         const PackingRegion& region, const PackingOptions& o) {
  const Vec3 l = region.Lengths();
  double smallest = 1e300;
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      Vec3 s = c[j] - c[i];
      if (o.periodic_x) s.x -= l.x * std::round(s.x / l.x);
      if (o.periodic_y) s.y -= l.y * std::round(s.y / l.y);
      smallest = std::min(smallest, Norm(s) - 0.5 * (d[i] + d[j]));
    }
  }
  return smallest;
}

void ExpectInside(const std::vector<Vec3>& c, const std::vector<double>& d,
                  const PackingRegion& region, const PackingOptions& o) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double r = 0.5 * d[i];
    EXPECT_GE(c[i].z - r, region.lower.z) << i;
    EXPECT_LE(c[i].z + r, region.upper.z) << i;
    EXPECT_GE(c[i].x - (o.periodic_x ? 0.0 : r), region.lower.x) << i;
    EXPECT_LE(c[i].x + (o.periodic_x ? 0.0 : r), region.upper.x) << i;
    EXPECT_GE(c[i].y - (o.periodic_y ? 0.0 : r), region.lower.y) << i;
    EXPECT_LE(c[i].y + (o.periodic_y ? 0.0 : r), region.upper.y) << i;
  }
}

// A BM50-like mix, 60/40 by mass, n spheres in all.
std::vector<double> SmallMix(int n) {
  std::vector<double> d;
  for (int i = 0; i < n; ++i) d.push_back(i % 7 == 0 ? 0.030 : 0.030 / 2.1);
  return d;
}

TEST(Packing, NoOverlapsAndAllInside) {
  const std::vector<double> d = SmallMix(600);
  const PackingRegion region{{-0.05, 0.1, 0.2}, {0.15, 0.3, 0.4}};
  const PackingOptions o;
  const PackingResult r = PackRandomLoose(d, region, 11, o);
  ASSERT_EQ(r.centers.size(), d.size());
  EXPECT_GE(SmallestClearance(r.centers, d, region, o), 0.0);
  ExpectInside(r.centers, d, region, o);
  EXPECT_NEAR(r.solid_fraction, SolidFraction(d, region), 1e-15);
  EXPECT_GT(r.solid_fraction, 0.2);  // dense enough that the periodic sides are exercised
  EXPECT_GE(r.attempts, static_cast<std::int64_t>(d.size()));
}

TEST(Packing, KeepsTheGapAndBoundedSides) {
  const std::vector<double> d = SmallMix(300);
  const PackingRegion region{{0.0, 0.0, 0.0}, {0.15, 0.12, 0.3}};
  PackingOptions o;
  o.gap = 0.002;
  o.periodic_x = false;
  const PackingResult r = PackRandomLoose(d, region, 5, o);
  EXPECT_GE(SmallestClearance(r.centers, d, region, o), o.gap);
  ExpectInside(r.centers, d, region, o);
}

TEST(Packing, DeterministicPerSeed) {
  const std::vector<double> d = SmallMix(400);
  const PackingRegion region{{0.0, 0.0, 0.0}, {0.15, 0.15, 0.2}};
  const PackingResult a = PackRandomLoose(d, region, 99);
  const PackingResult b = PackRandomLoose(d, region, 99);
  const PackingResult c = PackRandomLoose(d, region, 100);
  ASSERT_EQ(a.centers.size(), b.centers.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.centers.size(); ++i) {
    EXPECT_TRUE(a.centers[i] == b.centers[i]) << i;
    differs = differs || !(a.centers[i] == c.centers[i]);
  }
  EXPECT_EQ(a.attempts, b.attempts);
  EXPECT_TRUE(differs);
}

TEST(Packing, OverfullRegionFailsWithHowFarItGot) {
  // 0.45 solid fraction of one size: beyond random sequential addition's jamming (0.38).
  const double dia = 0.01;
  const PackingRegion region{{0.0, 0.0, 0.0}, {0.1, 0.1, 0.1}};
  const auto n = static_cast<int>(0.45 * region.Volume() / SphereVolume(dia));
  const std::vector<double> d(static_cast<std::size_t>(n), dia);
  PackingOptions o;
  o.attempts_per_sphere = 2000;
  try {
    PackRandomLoose(d, region, 1, o);
    FAIL() << "no error";
  } catch (const PackingError& e) {
    EXPECT_EQ(e.requested(), n);
    EXPECT_LT(e.placed(), n);
    EXPECT_GT(e.placed(), 0);
    EXPECT_NEAR(e.solid_fraction_requested(), 0.45, 0.001);
    EXPECT_NEAR(e.solid_fraction_reached(),
                static_cast<double>(e.placed()) * SphereVolume(dia) / region.Volume(), 1e-12);
    EXPECT_GT(e.solid_fraction_reached(), 0.25);
    EXPECT_LT(e.solid_fraction_reached(), 0.45);
    EXPECT_EQ(e.where(), "packing");
    const std::string what = e.what();
    EXPECT_NE(what.find("placed " + std::to_string(e.placed()) + " of " + std::to_string(n)),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("solid fraction reached"), std::string::npos) << what;
  }
}

std::string ErrorPath(const std::vector<double>& d, const PackingRegion& region,
                      const PackingOptions& o = {}) {
  try {
    PackRandomLoose(d, region, 1, o);
  } catch (const InputError& e) {
    EXPECT_FALSE(e.rule().empty());
    return e.where();
  }
  return "no error";
}

TEST(Packing, BadInputNamesTheField) {
  const PackingRegion region{{0.0, 0.0, 0.0}, {0.1, 0.1, 0.1}};
  EXPECT_EQ(ErrorPath({0.01, -0.01}, region), "packing/diameters/1");
  EXPECT_EQ(ErrorPath({0.01, 0.2}, region), "packing/diameters/1");  // wider than the region
  PackingRegion tall = region;
  tall.upper.z = 1.0;
  EXPECT_EQ(ErrorPath({0.12}, tall), "packing/diameters/0");  // meets its own periodic image
  EXPECT_EQ(ErrorPath(std::vector<double>(3000, 0.01), region), "packing/diameters");  // > 1
  PackingRegion flat = region;
  flat.upper.z = 0.0;
  EXPECT_EQ(ErrorPath({0.01}, flat), "packing/region/upper/z");
  PackingOptions o;
  o.gap = -1.0;
  EXPECT_EQ(ErrorPath({0.01}, region, o), "packing/options/gap");
  o = {};
  o.attempts_per_sphere = 0;
  EXPECT_EQ(ErrorPath({0.01}, region, o), "packing/options/attempts_per_sphere");
  EXPECT_EQ(ErrorPath({}, region), "no error");
}

TEST(Packing, ThesisBm50LiftPours) {
  // The thesis's BM50 counts (444 + 2,752) in the inferred 0.35 m box, raised to a 0.5 m tall
  // pour region: a loose cloud (solid fraction 0.17) the engine then settles.
  std::vector<double> d(444, 0.030);
  d.insert(d.end(), 2752, 0.0143);
  const PackingRegion region{{0.0, 0.0, 0.0}, {0.35, 0.35, 0.5}};
  const PackingResult r = PackRandomLoose(d, region, 2016);
  EXPECT_NEAR(r.solid_fraction, 10.49e-3 / region.Volume(), 1e-4);
  EXPECT_NEAR(SolidFractionInSlab(r.centers, d, region, 0.0, 0.5), r.solid_fraction, 1e-12);
  ExpectInside(r.centers, d, region, PackingOptions{});
}

TEST(Packing, WideSizeRatioSampledGradation) {
  // PSR 7 (McGeary's effective ratio) from a sieve table: the cell grid sized by the fines.
  const SieveTable t{{0.005, 0.005, 0.035, 0.035}, {0.0, 30.0, 30.0, 100.0}};
  const std::vector<double> d = SampleParticles(t, 0.001, 3);
  ASSERT_GT(d.size(), 4000u);
  const PackingRegion region{{0.0, 0.0, 0.0}, {0.12, 0.12, 0.28}};
  const PackingResult r = PackRandomLoose(d, region, 8);
  EXPECT_GE(SmallestClearance(r.centers, d, region, PackingOptions{}), 0.0);
}

TEST(Packing, SlabSolidFraction) {
  const PackingRegion region{{0.0, 0.0, 0.0}, {0.1, 0.1, 0.1}};
  const std::vector<Vec3> c{{0.05, 0.05, 0.05}};
  const std::vector<double> d{0.04};
  const double v = SphereVolume(0.04);
  EXPECT_NEAR(SolidFractionInSlab(c, d, region, 0.0, 0.05), 0.5 * v / (0.01 * 0.05), 1e-12);
  EXPECT_NEAR(SolidFractionInSlab(c, d, region, 0.0, 0.1), v / 0.001, 1e-12);
  EXPECT_DOUBLE_EQ(SolidFractionInSlab(c, d, region, 0.08, 0.1), 0.0);
  EXPECT_THROW(SolidFractionInSlab(c, std::vector<double>{}, region, 0.0, 0.1), InputError);
  EXPECT_NEAR(SolidVolume(d), v, 1e-18);
}

}  // namespace
}  // namespace interlock::gradation
