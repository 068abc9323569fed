// Linear momentum across periodic boundaries.
//
// Newton's third law: every contact force acts with equal magnitude and opposite sign on its
// two bodies (linear_contact.h: "j receives its negative"), whichever periodic image the
// contact is made through, so with no gravity, no walls and no applied forces the total linear
// momentum sum(m_i·v_i) of a fully periodic box is a constant of the motion — whatever the
// friction or damping (they dissipate energy, not momentum). Velocity Verlet preserves it
// exactly in exact arithmetic (Allen & Tildesley, "Computer Simulation of Liquids", §3.2.1);
// only round-off remains, so it must hold to a relative 1e-10 of sum(m_i·|v_i|).
//
// (Angular momentum is not conserved in a periodic system, the minimum-image forces having no
// common origin; it is deliberately not tested.)
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>
#include <vector>

#include "engine/world.h"

namespace interlock {
namespace {

constexpr double kDensity = 2650.0;  // [kg/m³]
constexpr double kBox = 0.05;        // periodic length on x, y and z [m]

ContactProperties Dissipative() {
  // Frictional and damped (no tension): momentum must not care.
  ContactProperties c;
  c.normal_stiffness = 1.0e6;
  c.shear_stiffness = 0.5e6;
  c.friction = 0.5;
  c.damping_input = DampingInput::kCriticalRatio;
  c.normal_damping = 0.2;
  c.shear_damping = 0.2;
  c.dashpot_mode = DashpotMode::kNoTension;
  return c;
}

World PeriodicBox(const ContactProperties& contact, int threads, bool periodic = true) {
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.time_step_safety = 0.2;
  o.threads = threads;
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {kBox, kBox, kBox};
  d.periodic = {periodic, periodic, periodic};
  World world(o, d);
  world.AddMaterial({"grain", kDensity, contact});
  return world;
}

SphereSpec Sphere(const Vec3& p, double r, const Vec3& v) {
  SphereSpec s;
  s.position = p;
  s.radius = r;
  s.velocity = v;
  return s;
}

// Total momentum, and the scale sum(m·|v|) that round-off is measured against.
void Momentum(const World& world, Vec3& total, double& scale) {
  const Bodies& b = world.bodies();
  total = Vec3{};
  scale = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double m = 1.0 / b.inv_mass[i];
    total += m * b.velocity[i];
    scale += m * Norm(b.velocity[i]);
  }
}

// True when some touching pair is made through a periodic image.
bool TouchingAcrossBoundary(const World& world) {
  const PairList& p = world.state().pairs;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.touching[k] && p.image[k] != kNoImage) return true;
  }
  return false;
}

// Pairs straddling the faces x = 0, y = 0, z = 0, an edge and a corner of the box, closing on
// each other through the boundary, plus a random gas of spheres of radii 3..6 mm (masses
// differ by 8x) filling the rest.
void AddScene(World& world, std::uint64_t seed) {
  const double r = 0.005, gap = 0.0005;
  const double h = r + 0.5 * gap;  // centre distance from the face at the start
  const double v = 0.5;            // approach speed of each member [m/s]
  // Through x = 0 / x = L.
  world.AddSphere(Sphere({kBox - h, 0.25 * kBox, 0.25 * kBox}, r, {v, 0.1, 0.0}));
  world.AddSphere(Sphere({h, 0.25 * kBox, 0.25 * kBox}, r, {-v, 0.0, 0.05}));
  // Through y = 0 / y = L, unequal radii.
  world.AddSphere(Sphere({0.5 * kBox, kBox - h, 0.5 * kBox}, r, {0.0, v, 0.0}));
  world.AddSphere(Sphere({0.5 * kBox, 0.004 + 0.5 * gap, 0.5 * kBox}, 0.004, {0.1, -v, 0.0}));
  // Through z = 0 / z = L, off-centre (oblique, so friction acts).
  world.AddSphere(Sphere({0.75 * kBox, 0.75 * kBox, kBox - h}, r, {0.0, 0.0, v}));
  world.AddSphere(Sphere({0.75 * kBox + 0.004, 0.75 * kBox, h}, r, {0.0, 0.0, -v}));
  // Through the edge x = y = 0 and through the corner x = y = z = 0 (diagonal approach).
  const double s2 = h / std::sqrt(2.0), s3 = h / std::sqrt(3.0);
  world.AddSphere(Sphere({kBox - s2, kBox - s2, 0.5 * kBox}, r, {v, v, 0.0}));
  world.AddSphere(Sphere({s2, s2, 0.5 * kBox}, r, {-v, -v, 0.0}));
  world.AddSphere(Sphere({kBox - s3, kBox - s3, kBox - s3}, r, {v, v, v}));
  world.AddSphere(Sphere({s3, s3, s3}, r, {-v, -v, -v}));

  // Background gas by random sequential addition (minimum image, no initial overlap).
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, kBox), ur(0.003, 0.006), uv(-1.0, 1.0);
  const Domain& d = world.domain();
  std::vector<Vec3> at;
  std::vector<double> rad;
  for (std::size_t i = 0; i < world.bodies().size(); ++i) {
    at.push_back(world.bodies().position[i]);
    rad.push_back(world.bodies().radius[i]);
  }
  int added = 0;
  for (int attempt = 0; attempt < 20000 && added < 40; ++attempt) {
    const Vec3 p{ux(rng), ux(rng), ux(rng)};
    const double rp = ur(rng);
    bool fits = true;
    for (std::size_t k = 0; k < at.size() && fits; ++k) {
      fits = Norm(d.MinimumImage(at[k] - p)) > rad[k] + rp + 0.0005;
    }
    if (!fits) continue;
    at.push_back(p);
    rad.push_back(rp);
    SphereSpec s = Sphere(p, rp, {uv(rng), uv(rng), uv(rng)});
    s.angular_velocity = {50.0 * uv(rng), 50.0 * uv(rng), 50.0 * uv(rng)};
    world.AddSphere(s);
    ++added;
  }
}

void CheckMomentum(int threads, int steps) {
  World world = PeriodicBox(Dissipative(), threads);
  AddScene(world, 99);
  world.Prepare();
  ASSERT_EQ(world.ContactCount(), 0u) << "the scene must start without overlaps";
  Vec3 p0;
  double scale = 0.0;
  Momentum(world, p0, scale);
  const double kinetic0 = world.Energy().Kinetic();
  double worst = 0.0;
  int steps_across = 0, first_across = -1;
  for (int k = 0; k < steps; ++k) {
    const RunStatus status = world.Step();
    ASSERT_TRUE(status.ok()) << status.message;
    if (TouchingAcrossBoundary(world)) {
      ++steps_across;
      if (first_across < 0) first_across = k;
    }
    if (k % 10 == 0 || k == steps - 1) {
      Vec3 p;
      double s;
      Momentum(world, p, s);
      worst = std::max(worst, Norm(p - p0) / scale);
    }
  }
  const double kinetic1 = world.Energy().Kinetic();
  std::cout << std::setprecision(4) << "[periodic momentum, " << threads << " thread(s)] "
            << world.bodies().size() << " spheres, " << steps << " steps: max |P - P0| / sum m|v| "
            << worst << "; contacts through a periodic image at " << steps_across
            << " steps (first at step " << first_across << "); sum m|v| = " << scale
            << " kg·m/s; kinetic energy fell from " << kinetic0 << " to " << kinetic1 << " J\n";
  // Collisions through the boundary did happen, from the first steps on (the corner pair
  // closes its 0.5 mm gap at 1.73 m/s in ~90 steps).
  EXPECT_GT(steps_across, steps / 100);
  EXPECT_GE(first_across, 0);
  EXPECT_LT(first_across, 200);
  // The system is dissipative (so the check is not of a trivially frozen state).
  EXPECT_LT(kinetic1, 0.99 * kinetic0);
  // sum(m·v) constant: relative 1e-10 of sum(m·|v|) at the start.
  EXPECT_LT(worst, 1e-10);
}

TEST(PeriodicMomentum, ConservedAcrossBoundariesOneThread) { CheckMomentum(1, 10000); }

// The same with two OpenMP threads (per-thread force buffers summed in the integrate stage);
// fewer steps, as thread synchronisation dominates so small a system (and is slow on a loaded
// machine).
TEST(PeriodicMomentum, ConservedAcrossBoundariesTwoThreads) { CheckMomentum(2, 1000); }

TEST(PeriodicMomentum, HeadOnCollisionThroughBoundaryMatchesOpenSpace) {
  // Two equal spheres meeting head-on through the face x = 0, frictionless and undamped, and
  // the same collision (same gap, same sampling phase) in the middle of a non-periodic box.
  // Through the boundary they must behave exactly as in open space (to round-off: 1e-9 of the
  // speed), and exchange velocities as an elastic collision of equal masses does (1D momentum
  // and energy conservation): tolerance 1% on the restitution, the onset-phase error of
  // velocity Verlet at dt = 0.2 × critical = t_c/12 (measured e - 1 = 0.69%; 0.04% at 0.1 ×
  // critical, 0.001% at 0.02 × critical: O(dt²)).
  ContactProperties c;
  c.normal_stiffness = 1.0e6;
  c.shear_stiffness = 0.5e6;
  c.friction = 0.0;
  c.normal_damping = 0.0;
  c.shear_damping = 0.0;
  c.dashpot_mode = DashpotMode::kFull;
  const double r = 0.005, gap = 0.0002, va0 = 0.3, vb0 = -0.7;
  Vec3 after[2][2];  // [periodic?][body]
  for (int periodic = 0; periodic < 2; ++periodic) {
    World world = PeriodicBox(c, 1, periodic == 1);
    const double xa = periodic ? kBox - r - gap : 0.5 * kBox - r - gap;
    const double xb = periodic ? r + gap : 0.5 * kBox + r + gap;
    const BodyId a = world.AddSphere(Sphere({xa, 0.02, 0.02}, r, {va0, 0.0, 0.0}));
    const BodyId b = world.AddSphere(Sphere({xb, 0.02, 0.02}, r, {vb0, 0.0, 0.0}));
    world.Prepare();
    bool touched = false, touched_across = false;
    for (int k = 0; k < 2000; ++k) {
      ASSERT_TRUE(world.Step().ok());
      touched = touched || world.ContactCount() > 0;
      touched_across = touched_across || TouchingAcrossBoundary(world);
    }
    ASSERT_TRUE(touched);
    ASSERT_EQ(touched_across, periodic == 1);
    ASSERT_EQ(world.ContactCount(), 0u);  // the collision is over
    after[periodic][0] = world.bodies().velocity[world.IndexOf(a)];
    after[periodic][1] = world.bodies().velocity[world.IndexOf(b)];
  }
  const Vec3 va = after[1][0], vb = after[1][1];
  const double e = (vb.x - va.x) / (va0 - vb0);
  std::cout << std::setprecision(10) << "[head-on through x = 0] v_a " << va.x << " (open space "
            << after[0][0].x << ", ideal " << vb0 << "), v_b " << vb.x << " (open space "
            << after[0][1].x << ", ideal " << va0 << "), e " << e << "\n";
  for (int body = 0; body < 2; ++body) {
    EXPECT_NEAR(after[1][body].x, after[0][body].x, 1e-9);
    EXPECT_EQ(after[1][body].y, 0.0);
    EXPECT_EQ(after[1][body].z, 0.0);
  }
  // Momentum of the pair: m·(va + vb) unchanged (relative 1e-12 of m·(|va0| + |vb0|)).
  EXPECT_NEAR(va.x + vb.x, va0 + vb0, 1e-12 * (std::abs(va0) + std::abs(vb0)));
  // Elastic, equal masses: velocities exchanged, e = 1 within 1%.
  EXPECT_NEAR(e, 1.0, 0.01);
  EXPECT_NEAR(va.x, vb0, 0.01 * (va0 - vb0));
  EXPECT_NEAR(vb.x, va0, 0.01 * (va0 - vb0));
}

}  // namespace
}  // namespace interlock
