// Sieve tables: validation, interpolation, sampling (the sampled volume curve against the
// table), determinism, and the binary mixture as a degenerate table.
#include "study/lab/gradation/sieve_gradation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>

#include "engine/error.h"
#include "study/lab/gradation/binary_mixture.h"
#include "study/lab/gradation/sphere_volume.h"

namespace interlock::gradation {
namespace {

// A dense-graded base course in the spirit of AASHTO M 147 grading C (sieves 4.75 .. 37.5 mm
// here; the fines below 4.75 mm left out, as a DEM specimen would).
SieveTable BaseCourse() {
  return {{0.00475, 0.0095, 0.0125, 0.019, 0.025, 0.0375}, {0.0, 22.0, 38.0, 62.0, 80.0, 100.0}};
}

std::string ErrorPath(const SieveTable& t) {
  try {
    Validate(t);
  } catch (const InputError& e) {
    EXPECT_FALSE(e.rule().empty());
    return e.where();
  }
  return "no error";
}

TEST(SieveTable, DefaultsAndGoodTablesAreValid) {
  EXPECT_NO_THROW(Validate(BaseCourse()));
  EXPECT_NO_THROW(Validate(SampleOptions{}));
}

TEST(SieveTable, BadTablesNameTheEntry) {
  EXPECT_EQ(ErrorPath({{0.01}, {100.0}}), "gradation/sieve/sizes");
  EXPECT_EQ(ErrorPath({{0.01, 0.02}, {0.0}}), "gradation/sieve/percent_passing");
  EXPECT_EQ(ErrorPath({{0.01, -0.02}, {0.0, 100.0}}), "gradation/sieve/sizes/1");
  EXPECT_EQ(ErrorPath({{0.02, 0.01}, {0.0, 100.0}}), "gradation/sieve/sizes/1");
  EXPECT_EQ(ErrorPath({{0.01, 0.01, 0.01}, {0.0, 50.0, 100.0}}), "gradation/sieve/sizes/2");
  EXPECT_EQ(ErrorPath({{0.01, 0.02, 0.03}, {0.0, 120.0, 100.0}}),
            "gradation/sieve/percent_passing/1");
  EXPECT_EQ(ErrorPath({{0.01, 0.02, 0.03}, {0.0, 60.0, 50.0}}),
            "gradation/sieve/percent_passing/2");
  EXPECT_EQ(ErrorPath({{0.01, 0.02}, {5.0, 100.0}}), "gradation/sieve/percent_passing/0");
  EXPECT_EQ(ErrorPath({{0.01, 0.02}, {0.0, 90.0}}), "gradation/sieve/percent_passing/1");
  EXPECT_EQ(ErrorPath({{0.01, 0.02}, {0.0, std::nan("")}}), "gradation/sieve/percent_passing/1");
  SampleOptions o;
  o.max_particles = 0;
  EXPECT_THROW(Validate(o), InputError);
}

TEST(SieveTable, PercentPassingAtInterpolates) {
  const SieveTable t = BaseCourse();
  EXPECT_DOUBLE_EQ(PercentPassingAt(t, 0.001), 0.0);
  EXPECT_DOUBLE_EQ(PercentPassingAt(t, 0.05), 100.0);
  EXPECT_DOUBLE_EQ(PercentPassingAt(t, 0.019), 62.0);
  // Log-uniform: half way at the geometric mean; linear: at the arithmetic mean.
  EXPECT_NEAR(PercentPassingAt(t, std::sqrt(0.019 * 0.025)), 71.0, 1e-9);
  EXPECT_NEAR(PercentPassingAt(t, 0.022, IntervalLaw::kLinear), 71.0, 1e-9);
  // At a size listed twice, the upper value (d <= size passes).
  const SieveTable binary = BinaryMixtureTable(ThesisBm50());
  EXPECT_DOUBLE_EQ(PercentPassingAt(binary, binary.sizes[0]), 40.0);
  EXPECT_DOUBLE_EQ(PercentPassingAt(binary, 0.02), 40.0);
}

TEST(SieveTable, PercentPassingOfKnownParticles) {
  const std::vector<double> d{0.01, 0.02, 0.02};  // volumes 1 : 8 : 8 (× π/6·1e-6)
  const std::vector<double> sizes{0.005, 0.01, 0.015, 0.02};
  const std::vector<double> p = PercentPassing(d, sizes);
  EXPECT_DOUBLE_EQ(p[0], 0.0);
  EXPECT_NEAR(p[1], 100.0 / 17.0, 1e-12);
  EXPECT_NEAR(p[2], 100.0 / 17.0, 1e-12);
  EXPECT_DOUBLE_EQ(p[3], 100.0);
  EXPECT_THROW(PercentPassing(std::vector<double>{}, sizes), InputError);
  EXPECT_THROW(PercentPassing(std::vector<double>{0.01, -1.0}, sizes), InputError);
}

// The sample's volume curve at each sieve and half way between sieves, against the table.
void ExpectFollowsTable(const SieveTable& t, IntervalLaw law, double tolerance_points) {
  SampleOptions o;
  o.interval_law = law;
  const double volume = 0.08;  // [m³]
  const std::vector<double> d = SampleParticles(t, volume, 7, o);
  ASSERT_GT(d.size(), 20'000u);
  std::vector<double> sizes = t.sizes;
  for (std::size_t k = 0; k + 1 < t.sizes.size(); ++k) {
    sizes.push_back(std::sqrt(t.sizes[k] * t.sizes[k + 1]));
  }
  const std::vector<double> p = PercentPassing(d, sizes);
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    EXPECT_NEAR(p[k], PercentPassingAt(t, sizes[k], law), tolerance_points)
        << "at " << sizes[k] * 1e3 << " mm";
  }
  // The volume is on target to half a particle per interval.
  const double sampled = std::accumulate(d.begin(), d.end(), 0.0,
                                         [](double s, double x) { return s + SphereVolume(x); });
  EXPECT_NEAR(sampled, volume, 0.5 * (t.sizes.size() - 1) * SphereVolume(t.sizes.back()));
  // The mean count is the expected one.
  EXPECT_NEAR(static_cast<double>(d.size()), ExpectedParticleCount(t, volume, law),
              0.02 * static_cast<double>(d.size()));
}

TEST(SampleParticles, FollowsTheTableLogUniform) {
  ExpectFollowsTable(BaseCourse(), IntervalLaw::kLogUniform, 1.0);
}

TEST(SampleParticles, FollowsTheTableLinear) {
  ExpectFollowsTable(BaseCourse(), IntervalLaw::kLinear, 1.0);
}

TEST(SampleParticles, DiametersStayInTheirIntervals) {
  const SieveTable t = BaseCourse();
  for (double d : SampleParticles(t, 0.01, 3)) {
    EXPECT_GE(d, t.sizes.front());
    EXPECT_LE(d, t.sizes.back());
  }
}

TEST(SampleParticles, DeterministicPerSeed) {
  const std::vector<double> a = SampleParticles(BaseCourse(), 0.01, 42);
  const std::vector<double> b = SampleParticles(BaseCourse(), 0.01, 42);
  const std::vector<double> c = SampleParticles(BaseCourse(), 0.01, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SampleParticles, BinaryTableReproducesTheCounts) {
  for (const BinaryMixtureSpec& spec : {ThesisBm50(), ThesisBm70()}) {
    const ParticleCounts counts = BinaryMixtureCounts(spec, LayerBox{}, 0.408);
    const std::vector<double> d = SampleParticles(BinaryMixtureTable(spec), counts.solid_volume, 1);
    std::int64_t coarse = 0, fine = 0;
    for (double x : d) {
      if (x == counts.coarse_diameter) {
        ++coarse;
      } else if (x == counts.fine_diameter) {
        ++fine;
      } else {
        ADD_FAILURE() << "diameter " << x;
      }
    }
    EXPECT_EQ(coarse, counts.coarse);
    EXPECT_EQ(fine, counts.fine);
  }
}

TEST(SampleParticles, RefusesBadVolumesAndHugeSamples) {
  EXPECT_THROW(SampleParticles(BaseCourse(), 0.0, 1), InputError);
  EXPECT_THROW(SampleParticles(BaseCourse(), std::nan(""), 1), InputError);
  SampleOptions o;
  o.max_particles = 1000;
  try {
    SampleParticles(BaseCourse(), 1.0, 1, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "gradation/solid_volume");
    EXPECT_NE(e.rule().find("max_particles"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SampleParticles({{0.01, 0.02}, {0.0, 90.0}}, 0.01, 1), InputError);
}

}  // namespace
}  // namespace interlock::gradation
