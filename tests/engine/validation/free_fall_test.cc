// Free fall and projectile motion: a lone sphere under gravity, no contacts.
//
// Velocity Verlet (kick-drift-kick, the engine's integrator: world.h) is exact for a constant
// force: with a = g, x_{n+1} = x_n + dt·v_n + dt²·g/2 and v_{n+1} = v_n + dt·g reproduce
//   x(t) = x0 + v0·t + g·t²/2,   v(t) = v0 + g·t
// at every sample (e.g. Allen & Tildesley, "Computer Simulation of Liquids", 2nd ed., §3.2:
// the Verlet update is the Taylor series truncated after the t² term, which is exact when the
// third derivative vanishes). The only error left is floating-point round-off, so positions
// must match to a relative 1e-12 after 10,000 steps (round-off accumulates like ~steps·eps).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "engine/world.h"

namespace interlock {
namespace {

constexpr double kRadius = 0.005;      // [m]
constexpr double kDensity = 2650.0;    // [kg/m³]
// The material needs a contact stiffness for the time step check only (no contact happens):
// kn = 100 N/m gives a critical step sqrt(m/kn) = 3.7 ms, above the 0.1 ms used here.
constexpr double kStiffness = 100.0;   // [N/m]
constexpr double kTimeStep = 1.0e-4;   // [s], explicit
constexpr int kSteps = 10000;          // t = 1 s

struct Trajectory {
  Vec3 position;
  Vec3 velocity;
  Vec3 angular_velocity;
};

// A non-periodic domain large enough for the whole flight (10 m each way).
World LoneSphere(const Vec3& x0, const Vec3& v0, const Vec3& w0, const Vec3& gravity,
                 BodyId& id) {
  WorldOptions o;
  o.gravity = gravity;
  o.time_step = kTimeStep;
  o.threads = 1;
  o.track_energy = true;
  Domain d;
  d.lower = {-10.0, -10.0, -10.0};
  d.upper = {10.0, 10.0, 10.0};
  World world(o, d);
  ContactProperties c;
  c.normal_stiffness = kStiffness;
  c.shear_stiffness = kStiffness;
  const MaterialId mat = world.AddMaterial({"grain", kDensity, c});
  SphereSpec s;
  s.position = x0;
  s.radius = kRadius;
  s.material = mat;
  s.velocity = v0;
  s.angular_velocity = w0;
  id = world.AddSphere(s);
  world.Prepare();
  return world;
}

// Relative error of `measured` against x0 + v0·t + g·t²/2, component by component, scaled by
// the sum of the magnitudes of the three terms (so a component that passes through zero is
// still measured against the size of what was added up).
double PositionError(const Vec3& measured, const Vec3& x0, const Vec3& v0, const Vec3& g,
                     double t) {
  double worst = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double exact = x0[a] + v0[a] * t + 0.5 * g[a] * t * t;
    const double scale = std::abs(x0[a]) + std::abs(v0[a] * t) + std::abs(0.5 * g[a] * t * t);
    if (scale == 0.0) {
      worst = std::max(worst, std::abs(measured[a]));  // nothing moves: must stay exactly 0
      continue;
    }
    worst = std::max(worst, std::abs(measured[a] - exact) / scale);
  }
  return worst;
}

double VelocityError(const Vec3& measured, const Vec3& v0, const Vec3& g, double t) {
  double worst = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double exact = v0[a] + g[a] * t;
    const double scale = std::abs(v0[a]) + std::abs(g[a] * t);
    if (scale == 0.0) {
      worst = std::max(worst, std::abs(measured[a]));
      continue;
    }
    worst = std::max(worst, std::abs(measured[a] - exact) / scale);
  }
  return worst;
}

void CheckFlight(const Vec3& x0, const Vec3& v0, const Vec3& w0, const Vec3& g,
                 const char* label) {
  BodyId id = 0;
  World world = LoneSphere(x0, v0, w0, g, id);
  ASSERT_EQ(world.time_step(), kTimeStep);
  const double e0 = world.Energy().Total();
  double worst_x = 0.0, worst_v = 0.0;
  for (int chunk = 1; chunk <= 10; ++chunk) {
    const RunStatus status = world.Run(kSteps / 10);
    ASSERT_TRUE(status.ok()) << status.message;
    const double t = (chunk * (kSteps / 10)) * kTimeStep;  // n·dt, not the summed clock
    const std::size_t i = world.IndexOf(id);
    worst_x = std::max(worst_x, PositionError(world.bodies().position[i], x0, v0, g, t));
    worst_v = std::max(worst_v, VelocityError(world.bodies().velocity[i], v0, g, t));
  }
  const std::size_t i = world.IndexOf(id);
  const Vec3 w = world.bodies().angular_velocity[i];
  const double e1 = world.Energy().Total();
  std::cout << std::setprecision(3) << "[" << label << "] after " << kSteps
            << " steps: max relative position error " << worst_x << ", velocity " << worst_v
            << ", energy drift " << (e1 - e0) / std::abs(e0 == 0.0 ? 1.0 : e0) << "\n";
  // x0 + v0·t + g·t²/2, exact for velocity Verlet: relative 1e-12 (round-off only).
  EXPECT_LT(worst_x, 1e-12);
  // v0 + g·t: relative 1e-12.
  EXPECT_LT(worst_v, 1e-12);
  // No torque: the spin stays exactly what it was.
  EXPECT_EQ(w.x, w0.x);
  EXPECT_EQ(w.y, w0.y);
  EXPECT_EQ(w.z, w0.z);
  // The clock: step count and time n·dt (summed: relative 1e-12).
  EXPECT_EQ(world.step_count(), kSteps);
  EXPECT_NEAR(world.time(), kSteps * kTimeStep, 1e-12 * kSteps * kTimeStep);
  // Kinetic + potential energy is conserved exactly by the exact trajectory: relative 1e-12
  // of the largest of the kinetic and potential energy changes (~m·|g|·|dz|).
  const EnergyReport r = world.Energy();
  const double scale = std::max({std::abs(r.Kinetic()), std::abs(r.potential), std::abs(e0)});
  EXPECT_NEAR(e1, e0, 1e-12 * scale);
}

TEST(FreeFall, DropFromRest) {
  const Vec3 g{0.0, 0.0, -9.81};
  CheckFlight({0.0, 0.0, 5.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, g, "free fall");
}

TEST(FreeFall, ProjectileWithSpin) {
  // Thrown up and sideways, spinning; it passes through its apex at t = 0.31 s and falls 1.9 m
  // below its start by t = 1 s.
  const Vec3 g{0.0, 0.0, -9.81};
  CheckFlight({0.25, -0.5, 1.0}, {1.5, -0.7, 3.0}, {10.0, -20.0, 5.0}, g, "projectile");
}

TEST(FreeFall, TiltedGravity) {
  // Gravity along all three axes (a tilted lab frame): each component independent.
  const Vec3 g{2.0, -3.0, -9.0};
  CheckFlight({-1.0, 2.0, 3.0}, {0.4, 0.3, -0.2}, {0.0, 0.0, 0.0}, g, "tilted gravity");
}

}  // namespace
}  // namespace interlock
