// Layer measurements against hand-computed values on small scenes.
#include "study/protocols/cyclic_plate/layer_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace interlock::cyclic {
namespace {

World Box(double lx, double ly) {
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {lx, ly, 1.0};
  d.periodic[0] = d.periodic[1] = true;
  WorldOptions o;
  o.threads = 1;
  World w(o, d);
  w.AddMaterial(Material{});
  return w;
}

void Add(World& w, Vec3 p, double r, std::uint32_t groups) {
  SphereSpec s;
  s.position = p;
  s.radius = r;
  s.groups = groups;
  w.AddSphere(s);
}

TEST(LayerMetrics, SlabPorosityCountsOnlyTheGroupAndCutsSpheresExactly) {
  World w = Box(0.1, 0.1);
  Add(w, {0.05, 0.05, 0.05}, 0.02, 1);
  Add(w, {0.02, 0.02, 0.05}, 0.01, 2);  // another group: ignored
  const double sphere = 4.0 / 3.0 * std::numbers::pi * std::pow(0.02, 3);
  EXPECT_NEAR(SolidVolumeInSlab(w, 1, 0.0, 0.1), sphere, 1e-15);
  // The slab through the centre holds half the sphere.
  EXPECT_NEAR(SolidVolumeInSlab(w, 1, 0.05, 0.1), 0.5 * sphere, 1e-15);
  EXPECT_NEAR(SlabPorosity(w, 1, 0.0, 0.1), 1.0 - sphere / 1e-3, 1e-12);
  const std::vector<double> profile = PorosityProfile(w, 1, 0.0, 0.1, 0.05);
  ASSERT_EQ(profile.size(), 2u);
  EXPECT_NEAR(profile[0], 1.0 - 0.5 * sphere / 5e-4, 1e-12);
  EXPECT_NEAR(profile[0], profile[1], 1e-12);
}

TEST(LayerMetrics, SurfaceHeightIsTheMeanOfColumnMaxima) {
  World w = Box(0.2, 0.1);
  // Two columns of 0.1 m: tops 0.06 and 0.10 (a lower sphere in the second is hidden).
  Add(w, {0.05, 0.05, 0.05}, 0.01, 1);
  Add(w, {0.15, 0.05, 0.09}, 0.01, 1);
  Add(w, {0.15, 0.05, 0.03}, 0.01, 1);
  EXPECT_NEAR(SurfaceHeight(w, 1, 0.1), 0.5 * (0.06 + 0.10), 1e-12);
}

TEST(LayerMetrics, HighestTopUnderUsesTheMinimumImage) {
  World w = Box(0.2, 0.2);
  Add(w, {0.195, 0.10, 0.05}, 0.01, 1);  // just inside the +x face
  Add(w, {0.10, 0.10, 0.02}, 0.01, 1);
  // A footprint of radius 0.02 about x = 0.005 reaches the first sphere across the face.
  EXPECT_NEAR(HighestTopUnder(w, 1, 0.005, 0.10, 0.02), 0.06, 1e-12);
  EXPECT_NEAR(HighestTopUnder(w, 1, 0.10, 0.10, 0.02), 0.03, 1e-12);
  EXPECT_TRUE(std::isinf(HighestTopUnder(w, 1, 0.10, 0.03, 0.02)));
}

TEST(LayerMetrics, SpeedsAndMeanHeight) {
  World w = Box(0.2, 0.2);
  Add(w, {0.05, 0.05, 0.02}, 0.01, 1);
  Add(w, {0.15, 0.05, 0.04}, 0.01, 1);
  w.SetBodyVelocity(0, {3.0, 0.0, 4.0});
  EXPECT_NEAR(MaxSpeed(w, 1), 5.0, 1e-12);
  EXPECT_NEAR(RmsSpeed(w, 1), std::sqrt(25.0 / 2.0), 1e-12);
  EXPECT_NEAR(MeanHeight(w, 1), 0.03, 1e-12);
  EXPECT_EQ(MaxSpeed(w, 4), 0.0);
}

}  // namespace
}  // namespace interlock::cyclic
