// Energy conservation of an elastic granular gas: undamped linear springs, no gravity, a fully
// periodic box, so no energy enters or leaves.
//
// With no dashpot, no slip and no local damping the linear model is conservative: the kinetic
// energy (translational + rotational) plus the elastic energy kn·delta²/2 + |Fs|²/(2·ks) of the
// springs is a constant of the motion (Cundall & Strack 1979; PFC's strain energy E_k). Velocity
// Verlet is symplectic, so for a smooth force its energy error stays bounded (O(dt²), no drift;
// Hairer, Lubich & Wanner 2003, "Geometric numerical integration illustrated by the
// Störmer-Verlet method", Acta Numerica 12, §5). A linear contact's force is continuous but its
// stiffness jumps when a contact opens or closes, which adds a small error per collision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include "engine/world.h"

namespace interlock {
namespace {

constexpr double kRadius = 0.005;    // [m]
constexpr double kDensity = 2650.0;  // [kg/m³]
constexpr int kSpheres = 100;
constexpr double kBox = 0.064;       // periodic length [m]: solid fraction 0.20
constexpr double kSpeed = 0.5;       // velocity components uniform in ±kSpeed [m/s]
constexpr std::int64_t kSteps = 100000;
// dt = 0.05 × the critical time step (about 30 steps per contact): at 0.1 × the largest
// deviation over 1e5 steps is 0.4e-3 to 1.2e-3 depending on the trajectory (chaotic: the skin
// alone changes it), too close to the 1e-3 bound to be a stable test.
constexpr double kSafety = 0.05;

struct GasResult {
  double initial = 0.0;         // kinetic + strain at the start [J]
  double max_deviation = 0.0;   // max |E(t) - E(0)| / E(0) over samples every 100 steps
  double final_deviation = 0.0; // (E(end) - E(0)) / E(0)
  double dissipated = 0.0;      // ledger: friction + dashpot + damping [J]
  double rotational = 0.0;      // rotational kinetic energy at the end [J]
  double time_step = 0.0;
  double critical = 0.0;
  std::size_t contacts_seen = 0;  // sum over samples of the touching pairs
  bool ok = true;
};

GasResult RunGas(double friction, std::uint64_t seed) {
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.time_step = 0.0;
  o.time_step_safety = kSafety;
  o.threads = 1;
  o.track_energy = true;
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {kBox, kBox, kBox};
  d.periodic = {true, true, true};
  World world(o, d);
  ContactProperties c;
  c.normal_stiffness = 1.0e6;
  c.shear_stiffness = 0.5e6;
  c.friction = friction;
  c.normal_damping = 0.0;  // undamped
  c.shear_damping = 0.0;
  c.dashpot_mode = DashpotMode::kFull;
  const MaterialId mat = world.AddMaterial({"grain", kDensity, c});

  // Random sequential addition without overlap (minimum image), then random velocities.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, kBox), uv(-kSpeed, kSpeed);
  std::vector<Vec3> placed;
  while (static_cast<int>(placed.size()) < kSpheres) {
    const Vec3 p{ux(rng), ux(rng), ux(rng)};
    bool fits = true;
    for (const Vec3& q : placed) {
      Vec3 s = d.MinimumImage(q - p);
      if (SquaredNorm(s) < std::pow(2.0 * kRadius * 1.01, 2)) {
        fits = false;
        break;
      }
    }
    if (!fits) continue;
    placed.push_back(p);
    SphereSpec sp;
    sp.position = p;
    sp.radius = kRadius;
    sp.material = mat;
    sp.velocity = {uv(rng), uv(rng), uv(rng)};
    world.AddSphere(sp);
  }
  world.Prepare();
  EXPECT_EQ(world.ContactCount(), 0u) << "the gas must start without overlaps";
  GasResult r;
  r.time_step = world.time_step();
  r.critical = world.critical_time_step();
  auto energy = [&world] {
    const EnergyReport e = world.Energy();
    return e.Kinetic() + e.strain;
  };
  r.initial = energy();
  for (std::int64_t k = 0; k < kSteps / 100; ++k) {
    const RunStatus status = world.Run(100);
    if (!status.ok()) {
      ADD_FAILURE() << status.message;
      r.ok = false;
      return r;
    }
    r.max_deviation = std::max(r.max_deviation, std::abs(energy() - r.initial) / r.initial);
    r.contacts_seen += world.ContactCount();
  }
  r.final_deviation = (energy() - r.initial) / r.initial;
  const EnergyReport e = world.Energy();
  r.dissipated = e.Dissipated();
  r.rotational = e.kinetic_rotational;
  return r;
}

TEST(EnergyConservation, FrictionlessElasticGas) {
  const GasResult r = RunGas(0.0, 20240611);
  ASSERT_TRUE(r.ok);
  std::cout << std::setprecision(4) << "[frictionless gas] " << kSpheres << " spheres, "
            << kSteps << " steps of dt = " << r.time_step << " s (" << kSafety
            << " x critical " << r.critical << " s): max |dE|/E " << r.max_deviation
            << ", final " << r.final_deviation << ", mean touching pairs "
            << static_cast<double>(r.contacts_seen) / (kSteps / 100) << "\n";
  ASSERT_GT(r.contacts_seen, 0u);  // collisions did happen
  // Kinetic + strain energy constant: tolerance 0.1% over 1e5 steps.
  EXPECT_LT(r.max_deviation, 1e-3);
  // Nothing may be dissipated: no dashpot, no friction (exactly zero in the ledger).
  EXPECT_EQ(r.dissipated, 0.0);
  // Frictionless central forces exert no torque: spin only from round-off in n × (c·n).
  EXPECT_LT(r.rotational, 1e-20 * r.initial);
}

// Friction without slip. A colliding gas cannot show it: when a contact opens, the Coulomb
// limit mu·kn·delta goes to zero with the overlap, so a stuck shear spring must give up its
// energy (by slip, or by being discarded when the contact ends), and each oblique collision
// loses a large part of its tangential energy (measured: a 100-sphere gas with mu = 1e3
// loses 90% of its energy in 1e5 steps). Contacts that never open keep the shear spring
// elastic: a simple cubic lattice compressed by delta0 in a periodic box, each sphere in six
// permanent contacts, excited by small random velocities and spins, with mu = 1e3 (the limit
// mu·kn·delta0 = 2e4 N is never approached by shear forces of ~0.3 N).
TEST(EnergyConservation, FrictionalNoSlipCompressedLattice) {
  constexpr int kPerSide = 4;
  constexpr double kDelta0 = 2.0e-5;                   // overlap of each contact at rest [m]
  constexpr double kSpacing = 2.0 * kRadius - kDelta0;  // lattice constant [m]
  constexpr double kKn = 1.0e6, kKs = 0.5e6;
  // dt = 0.05 × critical: the lattice's fastest (rotational) modes have omega·dt ≈ 0.14, and
  // velocity Verlet's bounded energy error ~(omega·dt)²/8 scales with dt² (measured max
  // |dE|/excitation 2.7%, 0.67%, 0.16% at 0.2, 0.1, 0.05 × critical; no drift at any of them).
  constexpr double kLatticeSafety = 0.05;
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.time_step_safety = kLatticeSafety;
  o.threads = 1;
  o.track_energy = true;
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {kPerSide * kSpacing, kPerSide * kSpacing, kPerSide * kSpacing};
  d.periodic = {true, true, true};
  World world(o, d);
  ContactProperties c;
  c.normal_stiffness = kKn;
  c.shear_stiffness = kKs;
  c.friction = 1.0e3;
  c.normal_damping = 0.0;
  c.shear_damping = 0.0;
  c.dashpot_mode = DashpotMode::kFull;
  const MaterialId mat = world.AddMaterial({"grain", kDensity, c});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uv(-0.02, 0.02), uw(-4.0, 4.0);
  for (int i = 0; i < kPerSide; ++i) {
    for (int j = 0; j < kPerSide; ++j) {
      for (int k = 0; k < kPerSide; ++k) {
        SphereSpec s;
        s.position = {(i + 0.5) * kSpacing, (j + 0.5) * kSpacing, (k + 0.5) * kSpacing};
        s.radius = kRadius;
        s.material = mat;
        s.velocity = {uv(rng), uv(rng), uv(rng)};
        s.angular_velocity = {uw(rng), uw(rng), uw(rng)};
        world.AddSphere(s);
      }
    }
  }
  world.Prepare();
  const std::size_t contacts = 3 * kPerSide * kPerSide * kPerSide;
  ASSERT_EQ(world.ContactCount(), contacts);
  // The strain of the lattice at rest is a constant offset; the conservation check is made
  // against the excitation energy above it (kinetic at the start).
  const double rest_strain = contacts * 0.5 * kKn * kDelta0 * kDelta0;
  auto energy = [&world] {
    const EnergyReport e = world.Energy();
    return e.Kinetic() + e.strain;
  };
  const double e0 = energy();
  const double excitation = e0 - rest_strain;
  double max_deviation = 0.0, max_shear_strain = 0.0, min_rotational = 1e300,
         max_rotational = 0.0;
  std::vector<double> deviation;  // (E - E0)/excitation every 100 steps
  for (std::int64_t k = 0; k < kSteps / 100; ++k) {
    const RunStatus status = world.Run(100);
    ASSERT_TRUE(status.ok()) << status.message;
    ASSERT_EQ(world.ContactCount(), contacts) << "a contact opened at step " << world.step_count();
    const EnergyReport e = world.Energy();
    deviation.push_back((energy() - e0) / excitation);
    max_deviation = std::max(max_deviation, std::abs(deviation.back()));
    double shear = 0.0;
    for (const Vec3& fs : world.state().pairs.shear) shear += 0.5 * SquaredNorm(fs) / kKs;
    max_shear_strain = std::max(max_shear_strain, shear);
    min_rotational = std::min(min_rotational, e.kinetic_rotational);
    max_rotational = std::max(max_rotational, e.kinetic_rotational);
  }
  const EnergyReport e = world.Energy();
  // Secular drift: mean of the last tenth of the samples minus mean of the first tenth.
  const std::size_t tenth = deviation.size() / 10;
  double early = 0.0, late = 0.0;
  for (std::size_t k = 0; k < tenth; ++k) {
    early += deviation[k] / tenth;
    late += deviation[deviation.size() - 1 - k] / tenth;
  }
  const double drift = late - early;
  std::cout << std::setprecision(4) << "[no-slip lattice] " << world.bodies().size()
            << " spheres, " << contacts << " permanent contacts, " << kSteps
            << " steps of dt = " << world.time_step() << " s (" << kLatticeSafety
            << " x critical): excitation energy " << excitation << " J, max |dE|/excitation "
            << max_deviation << ", drift " << drift << ", peak shear-spring energy " << max_shear_strain / excitation
            << " of it, rotational KE between " << min_rotational / excitation << " and "
            << max_rotational / excitation << " of it\n";
  // Kinetic + normal and shear strain constant over 1e5 steps: no secular drift beyond 0.1% of
  // the excitation energy, and a bounded fluctuation below 0.5% of it (Verlet's O(dt²) error).
  // Against the total energy (rest strain included) the deviation is below 1e-5.
  EXPECT_LT(std::abs(drift), 1e-3);
  EXPECT_LT(max_deviation, 5e-3);
  EXPECT_LT(max_deviation * excitation / e0, 1e-5);
  // The check is not vacuous: the shear springs store a sizeable part of the energy and
  // rotational and translational energy are exchanged through them.
  EXPECT_GT(max_shear_strain, 0.05 * excitation);
  EXPECT_GT(max_rotational - min_rotational, 0.05 * excitation);
  // Nothing slipped, nothing dissipated (exactly zero in the ledger).
  EXPECT_EQ(e.flows.friction_dissipated, 0.0);
  EXPECT_EQ(e.Dissipated(), 0.0);
}

// When a touching contact opens with a loaded shear spring, the spring's energy |Fs|²/(2·ks)
// leaves the system and the ledger books it with friction. Without that booking Total() dropped
// by 10.8% of E0 here (one oblique sphere-wall impact, mu = 1e3, tan(theta) = 1, no damping),
// the stuck-spring energy at the last touching step, whatever the time step.
TEST(EnergyConservation, LedgerBooksShearEnergyOfOpeningContacts) {
  const double m = kDensity * 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;
  ContactProperties c;
  c.normal_stiffness = 1.0e6;
  c.shear_stiffness = 0.5e6;
  c.friction = 1.0e3;
  c.dashpot_mode = DashpotMode::kFull;
  const double dt = std::numbers::pi * std::sqrt(m / c.normal_stiffness) / 50.0;
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.time_step = dt;
  o.threads = 1;
  o.track_energy = true;
  Domain d;
  d.lower = {-1.0, -1.0, -0.1};
  d.upper = {1.0, 1.0, 1.0};
  World world(o, d);
  const MaterialId mat = world.AddMaterial({"grain", kDensity, c});
  WallSpec floor;
  floor.contact = c;
  world.AddWall(floor);
  SphereSpec s;
  s.position = {0.0, 0.0, kRadius + 20.5 * dt};
  s.material = mat;
  s.velocity = {1.0, 0.0, -1.0};
  world.AddSphere(s);
  world.Prepare();
  const double e0 = world.Energy().Total();
  ASSERT_TRUE(world.Run(400).ok());  // the contact lasts 50 steps and starts at step 21
  ASSERT_EQ(SquaredNorm(world.wall(0).force), 0.0);
  const double e1 = world.Energy().Total();
  // Balance of energy.h: Total() constant up to the integration error (1% here).
  EXPECT_NEAR(e1, e0, 0.01 * e0);
}

}  // namespace
}  // namespace interlock
