// Dense random packing of monodisperse spheres poured under gravity (slow: ctest label `long`).
//
// Frictionless monodisperse spheres deposited under gravity reach random close packing,
// solid fraction ~0.64 (Scott & Kilgour 1969, J. Phys. D 2:863: 0.637; Silbert, Ertas, Grest,
// Halsey & Levine 2002, Phys. Rev. E 65:031304, "Geometry of frictionless and frictional sphere
// packings": ~0.64 at mu = 0). Friction stabilises looser structures: the same pour with
// mu = 0.5 settles clearly below, between random loose and poured packing (~0.56-0.60;
// Silbert et al. 2002 find the solid fraction falling with mu and levelling off near 0.59).
//
// Measured (3,072 spheres, 1 s of settling): 0.6458 at mu = 0 (0.647 after 3 s), 0.5747 at
// mu = 0.5 (0.5753 after 1.4 s); coordination numbers 4.49 and 4.10. About 80 s on one core.
//
// Scene: the pour-periodic benchmark (engine/scenes/pour_periodic.h, 12 layers of the jittered
// 16 × 16 lattice of engine/scenes/settle_demo.h: 3,072 spheres of r = 5 mm in a 0.2 m × 0.2 m
// box periodic in x and y, floor z = 0, dt = 1e-5 s, e = 0.5 pair damping). The frictional run
// is that scene unchanged (mu = 0.5); the frictionless run overrides the grain-grain pair with
// mu = 0 and no shear dashpot (the floor keeps the scene's law; it lies outside the measured
// slab). The solid fraction is measured in a slab two diameters above the floor and two
// diameters below the bed top, away from the wall-ordered layers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <vector>

#include "engine/world.h"
#include "study/lab/metrics/solid_fraction.h"
#include "engine/scenes/pour_periodic.h"
#include "engine/scenes/settle_demo.h"

namespace interlock {
namespace {

constexpr int kLayers = 12;            // 3,072 spheres
constexpr std::uint64_t kSeed = 1;
constexpr double kRadius = 0.005;       // [m]
constexpr std::int64_t kChunk = 10000;   // steps between progress samples (0.1 s)
constexpr std::int64_t kSteps = 100000;  // 1 s: the last layer lands at ~0.2 s

struct Packing {
  double solid_fraction = 0.0;  // in the slab, at the end
  double drift = 0.0;           // change of the slab solid fraction over the last 0.3 s
  double kinetic = 0.0;         // [J] at the end
  double kinetic_limit = 0.0;   // [J] quasi-static bound, see Pour()
  double bed_top = 0.0;
  double coordination = 0.0;
  bool ok = true;
};

double SlabFraction(const World& world) {
  const double top = BedTop(world);
  return SolidFractionInSlab(world, 4.0 * kRadius, top - 4.0 * kRadius);
}

Packing Pour(double friction) {
  const auto start = std::chrono::steady_clock::now();
  PourSceneOptions options;
  World world = MakePourScene(JitteredLattice(kLayers, kSeed), {}, options);
  if (friction != 0.5) {
    ContactProperties c = world.model().materials[0].contact;
    c.friction = friction;
    c.shear_damping = 0.0;  // frictionless: no tangential force at all
    world.SetPairProperties(0, 0, c);
  }
  world.Prepare();
  const std::size_t n = world.bodies().size();
  const double mass = world.bodies().mass[0];
  Packing out;
  // Quasi-static at the end: kinetic energy below 1e-3 of the energy to lift every sphere by
  // one radius (an r.m.s. speed of ~1 cm/s, v²/(g·d) ~ 1e-3). A frictionless bed never comes
  // fully to rest: it keeps creeping in intermittent rearrangements (measured kinetic energy
  // 2e-6 .. 1e-4 J between 1 and 3 s, bed top 0.2 mm lower at 3 s than at 1 s).
  out.kinetic_limit = 1e-3 * n * mass * 9.81 * kRadius;
  std::vector<double> fraction;
  while (world.step_count() < kSteps) {
    const RunStatus status = world.Run(kChunk);
    if (!status.ok()) {
      ADD_FAILURE() << status.message;
      out.ok = false;
      return out;
    }
    fraction.push_back(SlabFraction(world));
    std::cout << std::setprecision(4) << "  mu = " << friction << ": t = " << world.time()
              << " s, kinetic " << world.Energy().Kinetic() << " J, bed top "
              << BedTop(world) << " m, slab solid fraction " << fraction.back() << ", "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
              << " s wall" << std::endl;
  }
  out.bed_top = BedTop(world);
  out.solid_fraction = fraction.back();
  out.drift = fraction.back() - fraction[fraction.size() - 4];
  out.kinetic = world.Energy().Kinetic();
  out.coordination = world.CoordinationNumber();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << std::setprecision(4) << "[packing mu = " << friction << "] " << n
            << " spheres, " << world.step_count() << " steps (" << world.time()
            << " s simulated, " << seconds << " s wall, " << world.thread_count()
            << " threads): bed top " << out.bed_top << " m, solid fraction in z = "
            << 4.0 * kRadius << " .. " << out.bed_top - 4.0 * kRadius << " m: "
            << out.solid_fraction << " (change over the last 0.3 s " << out.drift
            << "), coordination number " << out.coordination << ", kinetic energy "
            << out.kinetic << " J\n";
  return out;
}

TEST(LongPacking, FrictionlessReachesRandomClosePackingAndFrictionLowersIt) {
  const Packing frictionless = Pour(0.0);
  const Packing frictional = Pour(0.5);
  ASSERT_TRUE(frictionless.ok && frictional.ok);
  for (const Packing* p : {&frictionless, &frictional}) {
    // Settled: quasi-static, and the measured fraction no longer moves (0.003 over 0.3 s).
    EXPECT_LT(p->kinetic, p->kinetic_limit);
    EXPECT_LT(std::abs(p->drift), 0.003);
  }
  std::cout << std::setprecision(4) << "[packing] solid fraction: mu = 0: "
            << frictionless.solid_fraction << ", mu = 0.5: " << frictional.solid_fraction
            << " (difference " << frictionless.solid_fraction - frictional.solid_fraction
            << ")\n";
  // Random close packing ~0.64 (Scott & Kilgour 1969; Silbert et al. 2002): 0.60 .. 0.66.
  EXPECT_GT(frictionless.solid_fraction, 0.60);
  EXPECT_LT(frictionless.solid_fraction, 0.66);
  // Friction 0.5 packs clearly looser (Silbert et al. 2002: ~0.59): at least 0.02 lower.
  EXPECT_LT(frictional.solid_fraction, frictionless.solid_fraction - 0.02);
  // Isostatic limits: a frictionless packing needs ~6 contacts per sphere, a frictional one
  // ~4-6 (Silbert et al. 2002); checked loosely (rattlers and the free top lower the mean).
  EXPECT_GT(frictionless.coordination, frictional.coordination);
}

}  // namespace
}  // namespace interlock
