// Validation of the linear parallel-bond model (engine/parallel_bond.h) against closed forms for
// chains of rigid spheres:
//
//  * axial: n bonds in series, each k̄n·Ā, in parallel with the linear contact kn while the
//    spheres are pressed together (thesis §4.4.2; the thesis writes the contact term kn/(2n)
//    because PFC 4 gave each ball its own kn, two in series per contact);
//  * cantilever: a chain of n bonds of centre spacing L clamped at one end. Each bond is a
//    rotational spring k_b = k̄n·Ī and a shear spring k_s = k̄s·Ā at the mid-gap point. With
//    joint m at distance (m + 1/2)·L from the clamp, the moment there is P·L·(n − m − 1/2) and
//    summing the rotations' lever arms gives
//        δ = P·L²/k_b · Σ_{m=0}^{n−1} (n − m − 1/2)² + n·P/k_s
//          = P·(nL)³/(3·E·I)·(1 − 1/(4n²)) + n·P/(k̄s·Ā),       E·I = k̄n·Ī·L,
//    since Σ (m + 1/2)² = n(4n² − 1)/12 (our derivation; it reduces to Euler–Bernoulli as n → ∞);
//  * the first natural frequency of the same cantilever, against the exact eigenvalue of the
//    discrete chain (masses and rotary inertias on springs, solved with Eigen) and against
//    Euler–Bernoulli, ω1 = 1.8751²·sqrt(E·I/(μ·ℓ⁴)), μ = m/L, ℓ = nL (Timoshenko & Young);
//  * torsion: n twist springs k̄s·J̄ in series, torque = G·J̄·θ/ℓ with G = k̄s·L;
//  * strength: a bond breaks when σ̄ = F̄n/Ā reaches the tensile strength, or when
//    τ̄ = β̄·|M̄t|·R̄/J̄ reaches the shear strength (Potyondy & Cundall 2004, eqs. 12-13);
//  * plastic bending: with a bending yield stress σ̄y the moment stops at M̄p = σ̄y·4R̄³/3, the
//    rotation beyond is dissipated as M̄p·θp, and unloading is elastic again.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "engine/error.h"
#include "engine/world.h"

namespace interlock {
namespace {

constexpr double kRadius = 1.0e-3;      // m
constexpr double kDensity = 1000.0;     // kg/m³
constexpr double kBondKn = 1.0e12;      // k̄n [Pa/m]
constexpr double kBondKs = 1.0e12 / 2.8;  // k̄s = k̄n·G/E for ν = 0.4

struct Chain {
  World world;
  std::vector<BodyId> ids;
  BondTypeId bond_type = 0;
  double spacing = 0.0;  // centre distance L
};

struct ChainOptions {
  int bonds = 10;
  double gap = 0.0;               // surface gap between neighbours [m]
  double contact_kn = 1.0e6;      // linear contact [N/m]
  double radius_multiplier = 1.0;
  double tensile_strength = std::numeric_limits<double>::infinity();
  double shear_strength = std::numeric_limits<double>::infinity();
  double moment_contribution = 1.0;
  double bending_yield_stress = std::numeric_limits<double>::infinity();
  double local_damping = 0.7;
  bool clamp_first = true;        // sphere 0 kinematic at rest
  bool kinematic_last = false;
  double time_step = 0.0;         // 0: automatic (needs a body that is not kinematic)
  Vec3 origin{0.05, 0.05, 0.05};
  Domain domain{{0, 0, 0}, {0.1, 0.1, 0.1}, {false, false, false}};
  int threads = 1;
};

Chain MakeChain(const ChainOptions& o) {
  WorldOptions wo;
  wo.gravity = {0, 0, 0};
  wo.local_damping = o.local_damping;
  wo.threads = o.threads;
  wo.time_step = o.time_step;
  wo.track_energy = true;
  Chain c{World(wo, o.domain), {}, 0, 2.0 * kRadius + o.gap};
  Material m;
  m.name = "bonded";
  m.density = kDensity;
  m.contact.normal_stiffness = o.contact_kn;
  m.contact.shear_stiffness = 0.5 * o.contact_kn;
  m.contact.friction = 0.0;
  const MaterialId mat = c.world.AddMaterial(m);
  for (int k = 0; k <= o.bonds; ++k) {
    SphereSpec s;
    s.position = o.domain.Wrap(o.origin + Vec3{k * c.spacing, 0, 0});
    s.radius = kRadius;
    s.material = mat;
    s.kinematic = (k == 0 && o.clamp_first) || (k == o.bonds && o.kinematic_last);
    c.ids.push_back(c.world.AddSphere(s));
  }
  BondProperties p;
  p.name = "chain";
  p.radius_multiplier = o.radius_multiplier;
  p.normal_stiffness = kBondKn;
  p.shear_stiffness = kBondKs;
  p.tensile_strength = o.tensile_strength;
  p.shear_strength = o.shear_strength;
  p.moment_contribution = o.moment_contribution;
  p.bending_yield_stress = o.bending_yield_stress;
  c.bond_type = c.world.AddBondType(p);
  for (int k = 0; k < o.bonds; ++k) c.world.AddBond(c.ids[k], c.ids[k + 1], c.bond_type);
  return c;
}

Vec3 PositionOf(const World& w, BodyId id) { return w.bodies().position[w.IndexOf(id)]; }

double BondArea(double multiplier = 1.0) {
  const double r = multiplier * kRadius;
  return std::numbers::pi * r * r;
}
double BondInertia(double multiplier = 1.0) {
  const double r = multiplier * kRadius;
  return 0.25 * std::numbers::pi * r * r * r * r;
}
double SphereMass() { return kDensity * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3); }

// Runs until the tip has stopped moving (static equilibrium under local damping).
void Settle(Chain& c, std::int64_t steps) { ASSERT_TRUE(c.world.Run(steps).ok()); }

// Pulls the chain's tip with 1 N until it rests: the stiffness is that of the bonds in series
// (the contacts open: bonds alone), and every bond carries the load, in tension.
void ExpectTensionStiffnessIsBondsInSeries(int threads) {
  ChainOptions o;
  o.threads = threads;
  Chain c = MakeChain(o);
  const double force = 1.0;
  const Vec3 tip0 = PositionOf(c.world, c.ids.back());
  c.world.SetAppliedForce(c.ids.back(), {force, 0, 0});
  Settle(c, 20000);
  const double u = PositionOf(c.world, c.ids.back()).x - tip0.x;
  const double expected = kBondKn * BondArea() / o.bonds;
  EXPECT_NEAR(force / u, expected, 2e-3 * expected);
  std::printf("axial tension, %d thread(s): K %.6e N/m, k̄n·Ā/n %.6e (%+.4f%%)\n", threads,
              force / u, expected, 100.0 * (force / u / expected - 1.0));
  for (std::size_t k = 0; k < c.world.bonds().size(); ++k) {
    EXPECT_NEAR(c.world.BondStateAt(k).normal_force, force, 1e-3 * force) << "bond " << k;
  }
}

TEST(ParallelBondAxial, TensionStiffnessIsBondsInSeries) {
  ExpectTensionStiffnessIsBondsInSeries(1);
}

TEST(ParallelBondAxial, EveryBondCountsOnceOnTwoAndThreeThreads) {
  // Each thread takes the bonds whose first body lies in its range of slots: a bond dropped or
  // taken twice would change the stiffness, or leave that bond without load.
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    ExpectTensionStiffnessIsBondsInSeries(threads);
  }
}

TEST(ParallelBondAxial, CompressionAddsTheLinearContactInParallel) {
  ChainOptions o;
  Chain c = MakeChain(o);
  const double force = -1.0;
  const Vec3 tip0 = PositionOf(c.world, c.ids.back());
  c.world.SetAppliedForce(c.ids.back(), {force, 0, 0});
  Settle(c, 20000);
  const double u = PositionOf(c.world, c.ids.back()).x - tip0.x;
  // Per joint: bond k̄n·Ā parallel with the contact kn; n joints in series. (Thesis §4.4.2:
  // K = Ā·k̄n/n + kn_ball/(2n) with PFC 4's per-ball kn_ball = 2·kn.)
  const double expected = (kBondKn * BondArea() + o.contact_kn) / o.bonds;
  EXPECT_NEAR(force / u, expected, 2e-3 * expected);
  const double bonds_only = kBondKn * BondArea() / o.bonds;
  EXPECT_GT(force / u, 1.2 * bonds_only);  // the contact term is visible
}

TEST(ParallelBondAxial, ChainAcrossAPeriodicBoundaryHasTheSameStiffness) {
  ChainOptions o;
  o.domain = {{0, 0, 0}, {0.015, 0.1, 0.1}, {true, true, false}};  // shorter than the chain
  o.origin = {0.008, 0.05, 0.05};
  o.bonds = 6;  // 12 mm of chain in a 15 mm box: it wraps through the x boundary
  Chain c = MakeChain(o);
  const double force = 1.0;
  const Vec3 tip0 = PositionOf(c.world, c.ids.back());
  c.world.SetAppliedForce(c.ids.back(), {force, 0, 0});
  Settle(c, 20000);
  const double u = c.world.domain().MinimumImage(PositionOf(c.world, c.ids.back()) - tip0).x;
  const double expected = kBondKn * BondArea() / o.bonds;
  EXPECT_NEAR(force / u, expected, 2e-3 * expected);
}

// Static tip deflection of the discrete cantilever (see the file comment).
double CantileverDeflection(int n, double spacing, double force, double multiplier) {
  const double ei = kBondKn * BondInertia(multiplier) * spacing;
  const double length = n * spacing;
  return force * std::pow(length, 3) / (3.0 * ei) * (1.0 - 1.0 / (4.0 * n * n)) +
         n * force / (kBondKs * BondArea(multiplier));
}

TEST(ParallelBondCantilever, TipDeflectionMatchesTheDiscreteBeamFormula) {
  for (int n : {4, 10}) {
    ChainOptions o;
    o.bonds = n;
    o.gap = 1e-6;  // the linear contacts stay open
    Chain c = MakeChain(o);
    const double force = 1e-3;
    c.world.SetAppliedForce(c.ids.back(), {0, 0, force});
    Settle(c, 150000);
    const double z1 = PositionOf(c.world, c.ids.back()).z - o.origin.z;
    Settle(c, 50000);
    const double z2 = PositionOf(c.world, c.ids.back()).z - o.origin.z;
    ASSERT_NEAR(z1, z2, 1e-4 * std::abs(z2)) << "not yet static";
    const double expected = CantileverDeflection(n, c.spacing, force, 1.0);
    EXPECT_NEAR(z2, expected, 2e-3 * expected) << "n = " << n;
    std::printf("cantilever n=%d: deflection %.6e m, discrete beam formula %.6e m (%+.3f%%)\n", n,
                z2, expected, 100.0 * (z2 / expected - 1.0));
    // Euler–Bernoulli alone (no 1/(4n²) correction, no shear) is off by more than the
    // tolerance for short chains: the correction is what makes the match.
    if (n == 4) {
      const double ei = kBondKn * BondInertia() * c.spacing;
      const double euler = force * std::pow(n * c.spacing, 3) / (3.0 * ei);
      EXPECT_GT(std::abs(z2 - euler), 0.01 * euler);
    }
  }
}

TEST(ParallelBondCantilever, RadiusMultiplierScalesBendingStiffnessAsItsFourthPower) {
  ChainOptions o;
  o.bonds = 6;
  o.gap = 1e-6;
  o.radius_multiplier = 2.0;
  Chain c = MakeChain(o);
  const double force = 1e-3;
  c.world.SetAppliedForce(c.ids.back(), {0, 0, force});
  Settle(c, 150000);
  const double z = PositionOf(c.world, c.ids.back()).z - o.origin.z;
  const double expected = CantileverDeflection(o.bonds, c.spacing, force, 2.0);
  EXPECT_NEAR(z, expected, 2e-3 * expected);
}

// First bending frequency of the discrete chain: spheres 1..n, each with transverse
// displacement w and rotation θ (a point at +x lever moves by +θ·lever in z), mass m and
// rotary inertia 0.4·m·r²; joint k (between spheres k and k+1) stores
// ½·k_b·(θ_{k+1} − θ_k)² + ½·k_s·(w_{k+1} − w_k − (L/2)(θ_k + θ_{k+1}))².
double DiscreteFirstFrequency(int n, double spacing) {
  const int dofs = 2 * n;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(dofs, dofs), M = Eigen::MatrixXd::Zero(dofs, dofs);
  const double kb = kBondKn * BondInertia(), ks = kBondKs * BondArea();
  auto w = [](int sphere) { return 2 * (sphere - 1); };      // sphere 0 is clamped
  auto th = [](int sphere) { return 2 * (sphere - 1) + 1; };
  for (int k = 0; k < n; ++k) {
    // Strain vectors: bending b = θ_{k+1} − θ_k; shear s = w_{k+1} − w_k − L/2 (θ_k + θ_{k+1}).
    std::vector<std::pair<int, double>> bend, shear;
    if (k + 1 <= n) bend.push_back({th(k + 1), 1.0});
    if (k >= 1) bend.push_back({th(k), -1.0});
    shear.push_back({w(k + 1), 1.0});
    shear.push_back({th(k + 1), -0.5 * spacing});
    if (k >= 1) {
      shear.push_back({w(k), -1.0});
      shear.push_back({th(k), -0.5 * spacing});
    }
    for (auto [a, ca] : bend)
      for (auto [b, cb] : bend) K(a, b) += kb * ca * cb;
    for (auto [a, ca] : shear)
      for (auto [b, cb] : shear) K(a, b) += ks * ca * cb;
  }
  for (int s = 1; s <= n; ++s) {
    M(w(s), w(s)) = SphereMass();
    M(th(s), th(s)) = 0.4 * SphereMass() * kRadius * kRadius;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K, M);
  return std::sqrt(solver.eigenvalues()(0));
}

TEST(ParallelBondCantilever, FirstNaturalFrequencyMatchesTheChainAndBeamTheory) {
  const int n = 20;
  ChainOptions o;
  o.bonds = n;
  o.gap = 1e-6;
  o.local_damping = 0.0;
  Chain f = MakeChain(o);
  // Free vibration from velocities in the shape of the static deflection,
  // w(x) ∝ (x/ℓ)²·(3 − x/ℓ)/2, which is almost all first mode.
  const double length = n * f.spacing;
  for (int k = 1; k <= n; ++k) {
    const double xi = k * f.spacing / length;
    f.world.SetBodyVelocity(f.ids[k], {0, 0, 1e-4 * xi * xi * (3.0 - xi) / 2.0});
    // Slope of that shape: a point at +x lever moves up, a rotation of -y.
    const double slope = 1e-4 * 3.0 * xi * (2.0 - xi) / (2.0 * length);
    f.world.SetBodyAngularVelocity(f.ids[k], {0, -slope, 0});
  }
  f.world.Prepare();
  const double dt = f.world.time_step();
  std::vector<double> crossings;
  double previous = 0.0;
  const double z0 = o.origin.z;
  for (int step = 0; step < 3000000 && crossings.size() < 12; ++step) {
    ASSERT_TRUE(f.world.Step().ok());
    const double z = PositionOf(f.world, f.ids.back()).z - z0;
    if (step > 0 && previous > 0.0 && z <= 0.0) {
      crossings.push_back(f.world.time() - dt * z / (z - previous));
    }
    previous = z;
  }
  ASSERT_GE(crossings.size(), 6u);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double omega = 2.0 * std::numbers::pi / period;
  const double discrete = DiscreteFirstFrequency(n, f.spacing);
  const double ei = kBondKn * BondInertia() * f.spacing;
  const double mu = SphereMass() / f.spacing;
  const double beam = 1.8751 * 1.8751 * std::sqrt(ei / (mu * std::pow(n * f.spacing, 4)));
  std::printf("cantilever n=%d: omega %.2f rad/s, discrete chain %.2f (%+.3f%%), "
              "Euler-Bernoulli %.2f (%+.2f%%)\n", n, omega, discrete,
              100.0 * (omega / discrete - 1.0), beam, 100.0 * (omega / beam - 1.0));
  EXPECT_NEAR(omega, discrete, 0.01 * discrete) << "beam " << beam;
  // The discrete chain converges to the beam as it is refined (its masses sit at the sphere
  // centres L, 2L, .., nL, a whole sphere at the tip): within 6% at n = 20, 1.5% at n = 80.
  EXPECT_NEAR(omega, beam, 0.06 * beam) << "discrete " << discrete;
  const int fine = 80;
  const double beam_fine = 1.8751 * 1.8751 * std::sqrt(ei / (mu * std::pow(fine * f.spacing, 4)));
  EXPECT_NEAR(DiscreteFirstFrequency(fine, f.spacing), beam_fine, 0.015 * beam_fine);
}

TEST(ParallelBondTorsion, TwistStiffnessIsGJOverLength) {
  ChainOptions o;
  o.bonds = 8;
  o.gap = 1e-6;
  o.kinematic_last = true;
  Chain c = MakeChain(o);
  const double rate = 0.5;  // rad/s about the chain axis
  c.world.SetBodyAngularVelocity(c.ids.back(), {rate, 0, 0});
  c.world.Prepare();
  const std::int64_t twist_steps = 20000;
  ASSERT_TRUE(c.world.Run(twist_steps).ok());
  const double theta = rate * twist_steps * c.world.time_step();
  c.world.SetBodyAngularVelocity(c.ids.back(), {0, 0, 0});
  Settle(c, 40000);
  const double gj = kBondKs * c.spacing * 2.0 * BondInertia();  // G·J̄ with G = k̄s·L
  const double expected = gj * theta / (o.bonds * c.spacing);
  for (std::size_t k = 0; k < c.world.bonds().size(); ++k) {
    EXPECT_NEAR(c.world.BondStateAt(k).twist_moment, expected, 2e-3 * expected) << "bond " << k;
  }
}

// Steps until the first bond breaks; returns what `read` gave at the last step it was intact.
template <typename Read>
double LastIntactBeforeBreaking(Chain& c, int max_steps, Read read) {
  double last_intact = 0.0;
  for (int step = 0; step < max_steps && c.world.BrokenBondCount() == 0; ++step) {
    last_intact = read(c.world.BondStateAt(0));
    EXPECT_TRUE(c.world.Step().ok());
  }
  return last_intact;
}

TEST(ParallelBondStrength, BreaksInTensionAtStrengthTimesArea) {
  ChainOptions o;
  o.bonds = 1;
  o.gap = 1e-6;
  o.kinematic_last = true;
  o.tensile_strength = 2.0e6;
  o.time_step = 1e-7;
  Chain c = MakeChain(o);
  const double v = 1e-3;
  c.world.SetBodyVelocity(c.ids.back(), {v, 0, 0});
  c.world.Prepare();
  const double increment = kBondKn * BondArea() * v * c.world.time_step();
  const double last_intact =
      LastIntactBeforeBreaking(c, 200000, [](const BondReport& b) { return b.normal_force; });
  ASSERT_EQ(c.world.BrokenBondCount(), 1u);
  const double strength_force = o.tensile_strength * BondArea();
  EXPECT_LE(last_intact, strength_force);
  EXPECT_GE(last_intact, strength_force - 1.01 * increment);
  EXPECT_TRUE(c.world.BondStateAt(0).broken);
  EXPECT_EQ(c.world.BondStateAt(0).normal_force, 0.0);
  // The energy it held is booked as released; the spheres now exchange no force.
  ASSERT_TRUE(c.world.Run(10).ok());
  EXPECT_GT(c.world.Energy().flows.bond_break_released, 0.0);
  EXPECT_EQ(Norm(c.world.bodies().force[c.world.IndexOf(c.ids[0])]), 0.0);
}

TEST(ParallelBondStrength, BreaksInTwistWhenTheMomentTermReachesShearStrength) {
  ChainOptions o;
  o.bonds = 1;
  o.gap = 1e-6;
  o.kinematic_last = true;
  o.shear_strength = 1.0e6;
  o.moment_contribution = 0.5;
  o.time_step = 1e-7;
  Chain c = MakeChain(o);
  c.world.SetBodyAngularVelocity(c.ids.back(), {2.0, 0, 0});
  c.world.Prepare();
  const double last_intact =
      LastIntactBeforeBreaking(c, 400000, [](const BondReport& b) { return b.twist_moment; });
  ASSERT_EQ(c.world.BrokenBondCount(), 1u);
  // τ̄ = β̄·|M̄t|·R̄/J̄ = τc  →  M̄t = τc·J̄/(β̄·R̄).
  const double moment = o.shear_strength * 2.0 * BondInertia() / (0.5 * kRadius);
  EXPECT_NEAR(last_intact, moment, 2e-3 * moment);
}

// One bond bent at a constant rate: sphere 0 clamped, sphere 1 turned about y (kinematic).
Chain BentBond(double yield_stress, double moment_contribution, double tensile_strength) {
  ChainOptions o;
  o.bonds = 1;
  o.gap = 1e-6;
  o.kinematic_last = true;
  o.bending_yield_stress = yield_stress;
  o.moment_contribution = moment_contribution;
  o.tensile_strength = tensile_strength;
  o.time_step = 1e-7;
  return MakeChain(o);
}

TEST(ParallelBondPlastic, MomentStopsAtThePlasticMomentAndTheRestIsDissipated) {
  const double yield = 2.0e6;  // Pa
  Chain c = BentBond(yield, 0.0, 1.0e6);  // β̄ = 0: bending cannot break it
  const double rate = 2.0;                // rad/s
  c.world.SetBodyAngularVelocity(c.ids.back(), {0, rate, 0});
  c.world.Prepare();
  const double kb = kBondKn * BondInertia();  // k̄n·Ī
  const double plastic_moment = yield * 4.0 / 3.0 * std::pow(kRadius, 3);
  const double yield_rotation = plastic_moment / kb;
  const auto steps = static_cast<std::int64_t>(3.0 * yield_rotation / (rate * 1e-7));
  ASSERT_TRUE(c.world.Run(steps).ok());
  const double theta = rate * steps * 1e-7;
  const BondReport b = c.world.BondStateAt(0);
  EXPECT_FALSE(b.broken);
  EXPECT_NEAR(b.bending_moment, plastic_moment, 1e-9 * plastic_moment);
  const double plastic = plastic_moment * (theta - yield_rotation);
  EXPECT_NEAR(c.world.Energy().flows.bond_plastic_dissipated, plastic, 0.01 * plastic);
  // Unloading is elastic: turning back by a quarter of the yield rotation sheds k̄n·Ī·Δθ.
  c.world.SetBodyAngularVelocity(c.ids.back(), {0, -rate, 0});
  const auto back = static_cast<std::int64_t>(0.25 * yield_rotation / (rate * 1e-7));
  const double dissipated = c.world.Energy().flows.bond_plastic_dissipated;
  ASSERT_TRUE(c.world.Run(back).ok());
  const double expected = plastic_moment - kb * rate * back * 1e-7;
  EXPECT_NEAR(c.world.BondStateAt(0).bending_moment, expected, 1e-6 * plastic_moment);
  EXPECT_EQ(c.world.Energy().flows.bond_plastic_dissipated, dissipated);
}

TEST(ParallelBondPlastic, WithFullMomentContributionTheBondBreaksAtFirstYieldInstead) {
  // σ̄y = σ̄c and β̄ = 1: σ̄ = |M̄b|·R̄/Ī reaches σ̄c at M̄b = σ̄c·Ī/R̄ = (3π/16)·M̄p, before the
  // plastic moment — the brittle P&C criterion, whatever the yield.
  const double strength = 2.0e6;
  Chain c = BentBond(strength, 1.0, strength);
  c.world.SetBodyAngularVelocity(c.ids.back(), {0, 2.0, 0});
  c.world.Prepare();
  const double last_intact =
      LastIntactBeforeBreaking(c, 400000, [](const BondReport& b) { return b.bending_moment; });
  ASSERT_EQ(c.world.BrokenBondCount(), 1u);
  const double first_yield = strength * BondInertia() / kRadius;
  EXPECT_NEAR(last_intact, first_yield, 2e-3 * first_yield);
  EXPECT_EQ(c.world.Energy().flows.bond_plastic_dissipated, 0.0);
}

// An undamped free chain stretched, bent and twisted at once, run for 2e5 steps; returns the
// ledger's total before (first) and the report after (second).
std::pair<double, EnergyReport> VibratingChain(double bending_yield_stress) {
  ChainOptions o;
  o.bonds = 10;
  o.gap = 1e-6;
  o.local_damping = 0.0;
  o.clamp_first = false;
  o.bending_yield_stress = bending_yield_stress;
  Chain c = MakeChain(o);
  c.world.SetBodyVelocity(c.ids.back(), {1e-3, 2e-3, -1e-3});
  c.world.SetBodyAngularVelocity(c.ids[3], {1.0, 0.5, -0.3});
  c.world.Prepare();
  const double e0 = c.world.Energy().Total();
  EXPECT_TRUE(c.world.Run(200000).ok());
  return {e0, c.world.Energy()};
}

TEST(ParallelBondPlastic, UndampedYieldingChainKeepsTheEnergyBalance) {
  const auto [e0, e] = VibratingChain(100.0);  // Pa: low enough that the bent chain yields
  EXPECT_GT(e.flows.bond_plastic_dissipated, 0.05 * e0);
  EXPECT_NEAR(e.Total(), e0, 2e-3 * e0);
}

TEST(ParallelBondEnergy, UndampedVibratingChainConservesEnergy) {
  const auto [e0, e] = VibratingChain(std::numeric_limits<double>::infinity());
  EXPECT_GT(e.bond_strain, 0.05 * e0);  // energy moves between kinetic and bond strain
  EXPECT_EQ(e.flows.bond_plastic_dissipated, 0.0);
  EXPECT_NEAR(e.Total(), e0, 2e-3 * e0);
}

TEST(ParallelBondTimeStep, CriticalStepAccountsForBondStiffness) {
  ChainOptions o;
  o.contact_kn = 1.0;  // bonds dominate
  Chain c = MakeChain(o);
  c.world.Prepare();
  // An interior sphere holds two bonds: sqrt(m / (2·k̄n·Ā)) at most.
  const double translational = std::sqrt(SphereMass() / (2.0 * kBondKn * BondArea()));
  EXPECT_LE(c.world.critical_time_step(), translational * (1.0 + 1e-12));
  // A run at the automatic step, undamped, stays bounded.
  ChainOptions free = o;
  free.local_damping = 0.0;
  Chain f = MakeChain(free);
  f.world.SetBodyVelocity(f.ids[5], {1e-3, 1e-3, 1e-3});
  ASSERT_TRUE(f.world.Run(100000).ok());
  EXPECT_LT(Norm(f.world.bodies().velocity[f.world.IndexOf(f.ids[5])]), 1e-2);
}

TEST(ParallelBondSnapshot, RestoredRunContinuesBitForBit) {
  ChainOptions o;
  o.gap = 1e-6;
  o.local_damping = 0.0;
  o.threads = 2;
  o.domain.periodic = {true, true, false};
  o.origin = {0.09, 0.05, 0.05};  // crosses the x boundary
  Chain c = MakeChain(o);
  c.world.SetBodyVelocity(c.ids.back(), {1e-3, 2e-3, -1e-3});
  ASSERT_TRUE(c.world.Run(5000).ok());
  const std::string path = testing::TempDir() + "/bonded.snap";
  c.world.SaveSnapshot(path);
  World restored = World::LoadSnapshot(path);
  ASSERT_TRUE(c.world.Run(5000).ok());
  ASSERT_TRUE(restored.Run(5000).ok());
  ASSERT_EQ(restored.bonds().size(), c.world.bonds().size());
  for (std::size_t k = 0; k < c.world.bonds().size(); ++k) {
    EXPECT_EQ(restored.bonds().normal_force[k], c.world.bonds().normal_force[k]);
    EXPECT_EQ(restored.bonds().bending_moment[k].z, c.world.bonds().bending_moment[k].z);
  }
  for (std::size_t i = 0; i < c.world.bodies().size(); ++i) {
    EXPECT_EQ(restored.bodies().position[i].x, c.world.bodies().position[i].x);
  }
}

TEST(ParallelBondInput, BadPropertiesAndPairsAreRejected) {
  ChainOptions o;
  Chain c = MakeChain(o);
  BondProperties p;
  p.name = "bad";
  p.normal_stiffness = 1e12;
  p.radius_multiplier = 0.0;
  EXPECT_THROW(c.world.AddBondType(p), InputError);
  p.radius_multiplier = 1.0;
  p.tensile_strength = -1.0;
  EXPECT_THROW(c.world.AddBondType(p), InputError);
  p.tensile_strength = 1e6;
  p.normal_stiffness = 0.0;
  EXPECT_THROW(c.world.AddBondType(p), InputError);
  p.normal_stiffness = 1e12;
  p.moment_contribution = 1.5;
  EXPECT_THROW(c.world.AddBondType(p), InputError);
  p.moment_contribution = 1.0;
  p.bending_yield_stress = 0.0;
  EXPECT_THROW(c.world.AddBondType(p), InputError);
  p.bending_yield_stress = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.world.AddBond(c.ids[0], c.ids[0], c.bond_type), InputError);
  EXPECT_THROW(c.world.AddBond(c.ids[0], c.ids[1], c.bond_type), InputError);  // duplicate
  EXPECT_THROW(c.world.AddBond(c.ids[0], 9999, c.bond_type), InputError);
  EXPECT_THROW(c.world.AddBond(c.ids[0], c.ids[2], 7), InputError);
  try {
    p.radius_multiplier = -2.0;
    c.world.AddBondType(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("radius_multiplier"), std::string::npos) << e.what();
  }
}

TEST(ParallelBondGroup, BondsTouchingMembersOfAGroupOnly) {
  WorldOptions wo;
  wo.gravity = {0, 0, 0};
  World w(wo, Domain{{0, 0, 0}, {0.01, 0.01, 0.01}, {true, true, false}});
  Material m;
  m.name = "m";
  const MaterialId mat = w.AddMaterial(m);
  // Four spheres in a row along x, the last two across the periodic seam; one not in the group.
  const double r = 1e-3;
  std::vector<BodyId> ids;
  for (double x : {0.004, 0.006, 0.0095, 0.0015}) {
    SphereSpec s;
    s.position = {x, 0.005, 0.005};
    s.radius = r;
    s.material = mat;
    s.groups = 1;
    ids.push_back(w.AddSphere(s));
  }
  SphereSpec outsider;
  outsider.position = {0.004, 0.007, 0.005};
  outsider.radius = r;
  outsider.material = mat;
  outsider.groups = 2;
  w.AddSphere(outsider);
  BondProperties p;
  p.name = "b";
  p.normal_stiffness = 1e10;
  const BondTypeId type = w.AddBondType(p);
  // Gaps: 0 (0.004-0.006), 1.5 mm (0.006-0.0095), 0 across the seam (0.0095 → 0.0115 ≡ 0.0015).
  EXPECT_EQ(w.BondGroup(1, 1e-9, type), 2u);
  ASSERT_EQ(w.bonds().size(), 2u);
  EXPECT_EQ(w.bonds().image[1] != kNoImage, true);  // the seam bond uses a periodic image
}

}  // namespace
}  // namespace interlock
