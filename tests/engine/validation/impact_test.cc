// Single-impact benchmarks of the linear contact model against closed-form results.
//
// Source: Chung, Y.C. & Ooi, J.Y. (2011), "Benchmark tests for verifying discrete element
// modelling codes at particle impact level", Granular Matter 13:643-656 — tests 1-3 (normal
// impact of two spheres and of a sphere on a rigid plane: duration, peak overlap, restitution)
// and the oblique impacts of a sphere on a rigid plane with friction (tests 4-6; here at a
// constant normal velocity and a varying tangential one), in their linear-spring form (the
// paper uses Hertz-Mindlin; the linear model has the exact harmonic-oscillator solution below).
// Gravity is off throughout.
//
// Linear spring-dashpot with effective mass m* (m for a wall, m1·m2/(m1+m2) for two spheres):
//   omega_n = sqrt(kn/m*), undamped contact duration t_c = pi·sqrt(m*/kn),
//   undamped peak overlap delta_max = v·sqrt(m*/kn)  (energy: m*·v²/2 = kn·delta²/2),
//   with c_n = 2·beta·sqrt(m*·kn), restitution e = exp(-pi·beta/sqrt(1-beta²))
//   (e.g. Schwager & Pöschel 2007, "Coefficient of restitution and linear-dashpot model
//   revisited", Granular Matter 9:465-469), exact when the dashpot may pull
//   (DashpotMode::kFull) and the contact ends at zero overlap.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <vector>

#include "engine/world.h"

namespace interlock {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 0.005;     // [m]
constexpr double kDensity = 2650.0;   // [kg/m³]
constexpr double kKn = 1.0e6;         // [N/m]
constexpr double kKs = 0.5e6;         // [N/m]

double SphereMass() { return kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius; }

double Restitution(double beta) { return std::exp(-kPi * beta / std::sqrt(1.0 - beta * beta)); }

ContactProperties Contact(double friction, double beta, DashpotMode mode, double kn = kKn,
                          double ks = kKs) {
  ContactProperties c;
  c.normal_stiffness = kn;
  c.shear_stiffness = ks;
  c.friction = friction;
  c.damping_input = DampingInput::kCriticalRatio;
  c.normal_damping = beta;
  c.shear_damping = 0.0;  // Coulomb-limited shear spring only: see the oblique tests
  c.dashpot_mode = mode;
  return c;
}

// What one impact produced.
struct Impact {
  int contact_steps = 0;           // steps with a nonzero contact force
  double duration_interpolated = 0.0;  // [s] zero crossings of the overlap, linear interpolation
  double peak_overlap = 0.0;       // [m] largest sampled overlap
  Vec3 velocity;                   // after the contact [m/s] (of body 0 for two spheres)
  Vec3 angular_velocity;           // after the contact [rad/s]
  int sliding_steps = 0;           // contact steps with |Fs| at the Coulomb limit
  bool ok = true;
};

// Steps `world` until the contact observed by `overlap_of` (positive while touching) and
// `touching` has begun and ended, or until max_steps. Returns the measured figures.
template <typename Overlap, typename Touching, typename Sliding>
Impact Observe(World& world, BodyId body, Overlap overlap_of, Touching touching, Sliding sliding,
               int max_steps) {
  Impact out;
  const double dt = world.time_step();
  double previous = overlap_of(world);
  double start_time = -1.0;
  bool started = false, ended = false;
  for (int k = 0; k < max_steps && !ended; ++k) {
    const double t_before = world.time();
    const RunStatus status = world.Run(1);
    if (!status.ok()) {
      ADD_FAILURE() << status.message;
      out.ok = false;
      return out;
    }
    const double now = overlap_of(world);
    const bool in_contact = touching(world);
    if (in_contact) {
      if (!started) {
        started = true;
        // Overlap crosses zero between the previous sample (<= 0) and this one (> 0).
        start_time = t_before + dt * (-previous) / (now - previous);
      }
      ++out.contact_steps;
      out.peak_overlap = std::max(out.peak_overlap, now);
      if (sliding(world)) ++out.sliding_steps;
    } else if (started) {
      ended = true;
      out.duration_interpolated = t_before + dt * previous / (previous - now) - start_time;
    }
    previous = now;
  }
  EXPECT_TRUE(started && ended) << "the contact did not begin and end in " << max_steps
                                << " steps";
  const std::size_t i = world.IndexOf(body);
  out.velocity = world.bodies().velocity[i];
  out.angular_velocity = world.bodies().angular_velocity[i];
  return out;
}

// A sphere (gravity off) hitting the plane z = 0 with normal velocity -vn and tangential
// velocity vt along x. The initial gap puts the first touching sample half a step into the
// contact, so that (steps with force)·dt resolves the duration to ±dt/2.
Impact SphereWall(double vn, double vt, const ContactProperties& contact, double dt_fraction) {
  const double m = SphereMass();
  const double kn = contact.normal_stiffness;
  const double tc = kPi * std::sqrt(m / kn);
  const double dt = tc * dt_fraction;
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.time_step = dt;
  o.threads = 1;
  Domain d;
  d.lower = {-1.0, -1.0, -0.1};
  d.upper = {1.0, 1.0, 1.0};
  World world(o, d);
  const MaterialId mat = world.AddMaterial({"grain", kDensity, contact});
  WallSpec floor;
  floor.name = "floor";
  floor.shape = WallShape::kPlane;
  floor.point = {0.0, 0.0, 0.0};
  floor.normal = {0.0, 0.0, 1.0};
  floor.contact = contact;
  world.AddWall(floor);
  SphereSpec s;
  const double gap = vn * dt * 20.5;
  s.position = {0.0, 0.0, kRadius + gap};
  s.radius = kRadius;
  s.material = mat;
  s.velocity = {vt, 0.0, -vn};
  const BodyId id = world.AddSphere(s);
  world.Prepare();
  auto overlap = [id](const World& w) {
    return kRadius - w.bodies().position[w.IndexOf(id)].z;
  };
  auto touching = [](const World& w) { return SquaredNorm(w.wall(0).force) > 0.0; };
  auto sliding = [id, kn, &contact](const World& w) {
    const WallPairList& wp = w.state().wall_pairs;
    const double delta = kRadius - w.bodies().position[w.IndexOf(id)].z;
    for (std::size_t k = 0; k < wp.size(); ++k) {
      if (!wp.touching[k]) continue;
      const double limit = contact.friction * kn * delta;
      return Norm(wp.shear[k]) >= limit * (1.0 - 1e-9);
    }
    return false;
  };
  return Observe(world, id, overlap, touching, sliding, 200000);
}

// Two equal spheres approaching head-on along x at relative speed v_rel (gravity off).
Impact SphereSphere(double v_rel, const ContactProperties& contact, double dt_fraction) {
  const double m = SphereMass();
  const double m_eff = 0.5 * m;
  const double tc = kPi * std::sqrt(m_eff / kKn);
  const double dt = tc * dt_fraction;
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.time_step = dt;
  o.threads = 1;
  Domain d;
  d.lower = {-1.0, -1.0, -1.0};
  d.upper = {1.0, 1.0, 1.0};
  World world(o, d);
  const MaterialId mat = world.AddMaterial({"grain", kDensity, contact});
  const double gap = v_rel * dt * 20.5;
  SphereSpec a;
  a.position = {-kRadius - 0.5 * gap, 0.0, 0.0};
  a.radius = kRadius;
  a.material = mat;
  a.velocity = {0.5 * v_rel, 0.0, 0.0};
  SphereSpec b = a;
  b.position = {kRadius + 0.5 * gap, 0.0, 0.0};
  b.velocity = {-0.5 * v_rel, 0.0, 0.0};
  const BodyId ia = world.AddSphere(a);
  const BodyId ib = world.AddSphere(b);
  world.Prepare();
  auto overlap = [ia, ib](const World& w) {
    const Vec3 pa = w.bodies().position[w.IndexOf(ia)];
    const Vec3 pb = w.bodies().position[w.IndexOf(ib)];
    return 2.0 * kRadius - Norm(pb - pa);
  };
  auto touching = [](const World& w) { return w.ContactCount() > 0; };
  auto sliding = [](const World&) { return false; };
  return Observe(world, ia, overlap, touching, sliding, 200000);
}

double RelativeError(double measured, double expected) { return measured / expected - 1.0; }

// ---------------------------------------------------------------------------------------------
// (a) Normal impact, undamped (Chung & Ooi tests 2 and 1): duration and peak overlap, with a
// time step of t_c/50.

TEST(ChungOoiNormalImpact, SphereWallDurationAndPeakOverlap) {
  const double m = SphereMass();  // m* = m against a wall
  const double v = 1.0;           // impact speed [m/s]
  const Impact r = SphereWall(v, 0.0, Contact(0.0, 0.0, DashpotMode::kFull), 1.0 / 50.0);
  ASSERT_TRUE(r.ok);
  const double tc = kPi * std::sqrt(m / kKn);        // t_c = pi·sqrt(m*/kn)
  const double delta_max = v * std::sqrt(m / kKn);   // delta_max = v·sqrt(m*/kn)
  const double dt = tc / 50.0;
  std::cout << std::setprecision(8) << "[sphere-wall] t_c theory " << tc << " s; steps*dt "
            << r.contact_steps * dt << " s (" << r.contact_steps << " steps); interpolated "
            << r.duration_interpolated << " s; delta_max theory " << delta_max
            << " m, measured " << r.peak_overlap << " m; e " << r.velocity.z / v << "\n";
  // Chung & Ooi test 2 (linear form), t_c = pi·sqrt(m*/kn). Tolerance 1%: the first touching
  // sample is placed half a step into the contact, so the step count resolves t_c to ±dt/2.
  EXPECT_NEAR(r.contact_steps * dt, tc, 0.01 * tc);
  // Same, from the zero crossings of the overlap (linear interpolation between samples):
  // tolerance 0.2% (velocity Verlet's frequency error is (omega·dt)²/24 ≈ 2e-4 here).
  EXPECT_NEAR(r.duration_interpolated, tc, 0.002 * tc);
  // Chung & Ooi test 2, delta_max = v·sqrt(m*/kn) (energy balance m*v²/2 = kn·delta²/2): 1%.
  EXPECT_NEAR(r.peak_overlap, delta_max, 0.01 * delta_max);
  // Undamped linear spring: e = 1 (exp(-pi·beta/sqrt(1-beta²)) at beta = 0): 1e-5.
  EXPECT_NEAR(r.velocity.z / v, 1.0, 1e-5);
}

TEST(ChungOoiNormalImpact, SphereSphereDurationAndPeakOverlap) {
  const double m_eff = 0.5 * SphereMass();  // m* = m1·m2/(m1+m2) for two equal spheres
  const double v = 1.0;                     // relative approach speed [m/s]
  const Impact r = SphereSphere(v, Contact(0.0, 0.0, DashpotMode::kFull), 1.0 / 50.0);
  ASSERT_TRUE(r.ok);
  const double tc = kPi * std::sqrt(m_eff / kKn);
  const double delta_max = v * std::sqrt(m_eff / kKn);
  const double dt = tc / 50.0;
  // Body 0 moved at +v/2 and rebounds at -e·v/2.
  const double e = -2.0 * r.velocity.x / v;
  std::cout << std::setprecision(8) << "[sphere-sphere] t_c theory " << tc << " s; steps*dt "
            << r.contact_steps * dt << " s (" << r.contact_steps << " steps); interpolated "
            << r.duration_interpolated << " s; delta_max theory " << delta_max
            << " m, measured " << r.peak_overlap << " m; e " << e << "\n";
  // Chung & Ooi test 1 (linear form): t_c = pi·sqrt(m*/kn), 1% (±dt/2 from the step count).
  EXPECT_NEAR(r.contact_steps * dt, tc, 0.01 * tc);
  EXPECT_NEAR(r.duration_interpolated, tc, 0.002 * tc);  // zero crossings: 0.2%
  // delta_max = v·sqrt(m*/kn): 1%.
  EXPECT_NEAR(r.peak_overlap, delta_max, 0.01 * delta_max);
  EXPECT_NEAR(e, 1.0, 1e-5);  // undamped: e = 1
}

// ---------------------------------------------------------------------------------------------
// (b) Restitution from the critical-damping ratio (Chung & Ooi test 3, linear form).

// e(beta) = exp(-pi·beta/sqrt(1-beta²)) and the damped duration t_c/sqrt(1-beta²) are the
// exact solution of m*·x'' + c·x' + kn·x = 0 with c = 2·beta·sqrt(m*·kn) over one half
// period, which is what the full dashpot (kFull: the dashpot may pull) integrates. The engine's
// velocity Verlet evaluates the dashpot with the half-step velocity and the contact starts and
// ends on step samples, so its restitution error is first order in dt (measured: -1.2% at
// beta = 0.2, -7.2% at beta = 0.6 for dt = t_c/50). The exact-formula check therefore uses
// dt = t_c/1000; RestitutionConvergesWithTimeStep checks the first-order convergence.
TEST(ChungOoiNormalImpact, RestitutionFromDampingRatio) {
  const double v = 1.0;
  const double fraction = 1.0 / 1000.0;
  for (double beta : {0.05, 0.1, 0.2, 0.4, 0.6}) {
    const double expected = Restitution(beta);
    const Impact wall = SphereWall(v, 0.0, Contact(0.0, beta, DashpotMode::kFull), fraction);
    const Impact pair = SphereSphere(v, Contact(0.0, beta, DashpotMode::kFull), fraction);
    ASSERT_TRUE(wall.ok && pair.ok);
    const double e_wall = wall.velocity.z / v;
    const double e_pair = -2.0 * pair.velocity.x / v;
    const double tc_wall = kPi * std::sqrt(SphereMass() / kKn) / std::sqrt(1.0 - beta * beta);
    const double tc_pair =
        kPi * std::sqrt(0.5 * SphereMass() / kKn) / std::sqrt(1.0 - beta * beta);
    std::cout << std::setprecision(6) << "[restitution dt=t_c/1000] beta " << beta
              << ": e theory " << expected << ", sphere-wall " << e_wall << " ("
              << 100.0 * RelativeError(e_wall, expected) << "%), sphere-sphere " << e_pair
              << " (" << 100.0 * RelativeError(e_pair, expected) << "%); damped t_c wall "
              << 100.0 * RelativeError(wall.duration_interpolated, tc_wall) << "%, pair "
              << 100.0 * RelativeError(pair.duration_interpolated, tc_pair) << "%\n";
    // e = exp(-pi·beta/sqrt(1-beta²)): tolerance 0.5% (measured at most 0.22%).
    EXPECT_NEAR(e_wall, expected, 0.005 * expected) << "beta " << beta;
    EXPECT_NEAR(e_pair, expected, 0.005 * expected) << "beta " << beta;
    // Damped duration pi/(omega_n·sqrt(1-beta²)): tolerance 0.5%.
    EXPECT_NEAR(wall.duration_interpolated, tc_wall, 0.005 * tc_wall) << "beta " << beta;
    EXPECT_NEAR(pair.duration_interpolated, tc_pair, 0.005 * tc_pair) << "beta " << beta;
  }
}

TEST(ChungOoiNormalImpact, RestitutionConvergesWithTimeStep) {
  const double v = 1.0;
  for (double beta : {0.2, 0.4, 0.6}) {
    const double expected = Restitution(beta);
    double error[3];
    const double fractions[3] = {1.0 / 50.0, 1.0 / 100.0, 1.0 / 1000.0};
    for (int k = 0; k < 3; ++k) {
      const Impact r = SphereWall(v, 0.0, Contact(0.0, beta, DashpotMode::kFull), fractions[k]);
      ASSERT_TRUE(r.ok);
      error[k] = RelativeError(r.velocity.z / v, expected);
    }
    std::cout << std::setprecision(4) << "[restitution error vs dt] beta " << beta
              << ": t_c/50 " << 100.0 * error[0] << "%, t_c/100 " << 100.0 * error[1]
              << "%, t_c/1000 " << 100.0 * error[2] << "%\n";
    // At the benchmark's t_c/50 the error stays below 10% (first order in omega·dt).
    EXPECT_LT(std::abs(error[0]), 0.10) << "beta " << beta;
    // First-order convergence: ten times smaller step, at least four times smaller error.
    EXPECT_LT(std::abs(error[2]), 0.25 * std::abs(error[1])) << "beta " << beta;
  }
}

TEST(ChungOoiNormalImpact, NoTensionDashpotRestitutionIsAtLeastFull) {
  // With kNoTension the total normal force is clipped at zero: the dashpot cannot pull in the
  // unloading phase, so less energy is dissipated than with the full dashpot and e is higher
  // (Schwager & Pöschel 2007, Granular Matter 9:465; PFC dp_mode 1). Checked for both contact
  // kinds.
  const double v = 1.0;
  const double fraction = 1.0 / 1000.0;
  for (double beta : {0.05, 0.1, 0.2, 0.4, 0.6}) {
    const Impact wall = SphereWall(v, 0.0, Contact(0.0, beta, DashpotMode::kFull), fraction);
    const Impact wall_nt =
        SphereWall(v, 0.0, Contact(0.0, beta, DashpotMode::kNoTension), fraction);
    const Impact pair = SphereSphere(v, Contact(0.0, beta, DashpotMode::kFull), fraction);
    const Impact pair_nt =
        SphereSphere(v, Contact(0.0, beta, DashpotMode::kNoTension), fraction);
    ASSERT_TRUE(wall.ok && wall_nt.ok && pair.ok && pair_nt.ok);
    const double e_wall = wall.velocity.z / v, e_wall_nt = wall_nt.velocity.z / v;
    const double e_pair = -2.0 * pair.velocity.x / v, e_pair_nt = -2.0 * pair_nt.velocity.x / v;
    std::cout << std::setprecision(6) << "[no-tension] beta " << beta << ": e full "
              << e_wall << " / " << e_pair << ", no tension " << e_wall_nt << " / " << e_pair_nt
              << " (wall / pair)\n";
    EXPECT_GE(e_wall_nt, e_wall) << "beta " << beta;
    EXPECT_GE(e_pair_nt, e_pair) << "beta " << beta;
    EXPECT_LT(e_wall_nt, 1.0) << "beta " << beta;  // still dissipative
  }
}

// ---------------------------------------------------------------------------------------------
// (c) Oblique impact of a sphere on a frictional wall (Chung & Ooi tests 4-6 style).
//
// Rigid-body impulse theory (e.g. Maw, Barber & Fawcett 1976; Chung & Ooi 2011 §3.6): with a
// normal impulse J = m·(1+e)·vn and a sphere of inertia I = 0.4·m·r², a contact that slides
// throughout gets the tangential impulse mu·J, so
//   vt' = vt - mu·(1+e)·vn,   omega' = (5/2)·mu·(1+e)·vn/r,
// and its contact-point velocity ends at vt - (7/2)·mu·(1+e)·vn: gross sliding needs
// tan(theta) = vt/vn >= (7/2)·mu·(1+e) in rigid-body theory.
//
// In the linear spring-slider (Cundall & Strack 1979) model the Coulomb limit mu·kn·delta
// falls to zero with the overlap, so the contact keeps slipping after its contact-point
// velocity has reversed as long as the limit falls faster than the shear spring unloads:
// ks·v_cp >= mu·kn·delta'. With the sliding-phase v_cp(t) = vt - (7/2)·mu·J(t)/m this binds at
// the start (delta' = vn, J = 0) or at the end (delta' = -e·vn, J = (1+e)·m·vn), giving
// (derived here; checked over five parameter sets to < 1%)
//   tan(theta_slide) = mu·max(kn/ks, (7/2)·(1+e) - e·kn/ks),
// lower than the rigid-body angle when (7/2)·ks/kn > 1. Above it the impulse formulas hold
// exactly; the rigid-body angle survives as the angle where the rebound contact-point velocity
// changes sign. Below it the shear spring is a stuck oscillator of mass m/(1 + m·r²/I) = 2m/7:
// omega_t = sqrt((7/2)·ks/m), and for small angles the contact-point velocity comes back as
// v_cp·cos(omega_t·t_c) — reversed for ks/kn = 0.5 (the tangential "restitution" of elastic
// spheres, Maw et al. 1976), not the rigid-body rolling value 0.

constexpr double kObliqueFraction = 1.0 / 500.0;  // dt = t_c/500 (edge error ~ beta·omega·dt)

struct Oblique {
  double tan_theta;
  Impact r;
  double impulse_ratio;  // (vt - vt')/(mu·(1+e)·vn): 1 when sliding throughout
  double cp_ratio;       // rebound contact-point velocity / vt
};

Oblique ObliqueImpact(double tan_theta, double mu, double beta, double ks) {
  const double vn = 1.0;
  const double vt = tan_theta * vn;
  const ContactProperties c = Contact(mu, beta, DashpotMode::kFull, kKn, ks);
  Oblique o{tan_theta, SphereWall(vn, vt, c, kObliqueFraction), 0.0, 0.0};
  const double e = o.r.velocity.z / vn;  // the measured normal restitution
  o.impulse_ratio = (vt - o.r.velocity.x) / (mu * (1.0 + e) * vn);
  // Contact point (0, 0, -r) of a sphere spinning about +y moves at vx - r·omega_y.
  o.cp_ratio = (o.r.velocity.x - kRadius * o.r.angular_velocity.y) / vt;
  return o;
}

TEST(ChungOoiObliqueImpact, SlidingRegimeFollowsImpulseTheory) {
  const double vn = 1.0, mu = 0.3, beta = 0.1;
  for (double tan_theta : {2.0, 3.0, 5.0}) {  // above the rigid-body angle 3.5·mu·(1+e) = 1.82
    const Oblique o = ObliqueImpact(tan_theta, mu, beta, kKs);
    ASSERT_TRUE(o.r.ok);
    const double vt = tan_theta * vn;
    const double e = o.r.velocity.z / vn;
    const double vt_theory = vt - mu * (1.0 + e) * vn;                   // vt' = vt - mu(1+e)vn
    const double w_theory = 2.5 * mu * (1.0 + e) * vn / kRadius;          // w' = 5/2 mu(1+e)vn/r
    std::cout << std::setprecision(7) << "[oblique sliding] tan " << tan_theta << ": e " << e
              << ", vt' " << o.r.velocity.x << " (theory " << vt_theory << "), w' "
              << o.r.angular_velocity.y << " (theory " << w_theory << "), sliding steps "
              << o.r.sliding_steps << "/" << o.r.contact_steps << "\n";
    // Slides at every contact step.
    EXPECT_EQ(o.r.sliding_steps, o.r.contact_steps);
    // Friction does not change the normal restitution (exp(-pi·beta/sqrt(1-beta²))): 0.5%.
    EXPECT_NEAR(e, Restitution(beta), 0.005 * Restitution(beta));
    // vt' = vt - mu·(1+e)·vn: tangential impulse within 0.2% of mu·(1+e)·m·vn (the dashpot
    // impulse on step samples differs from zero by ~beta·omega·dt = 0.06%).
    EXPECT_NEAR(o.r.velocity.x, vt_theory, 0.002 * mu * (1.0 + e) * vn);
    // omega' = (5/2)·mu·(1+e)·vn/r: 1%. The engine's lever arm is the distance to the wall
    // surface, r - delta, which lowers the spin by the impulse-weighted mean overlap
    // (pi/4)·delta_max/r = 0.58% here; rigid-body theory has r.
    EXPECT_NEAR(o.r.angular_velocity.y, w_theory, 0.01 * w_theory);
    EXPECT_LE(o.r.angular_velocity.y, w_theory);
    // No rotation about the other axes.
    EXPECT_NEAR(o.r.angular_velocity.x, 0.0, 1e-9 * w_theory);
    EXPECT_NEAR(o.r.angular_velocity.z, 0.0, 1e-9 * w_theory);
  }
}

TEST(ChungOoiObliqueImpact, SmallAnglesStickAndReverse) {
  const double mu = 0.3, beta = 0.1;
  // Stuck tangential spring: oscillator of mass 2m/7, omega_t = sqrt(3.5·ks/m), over the
  // damped contact duration t_c = pi/(omega_n·sqrt(1-beta²)).
  const double m = SphereMass();
  const double omega_t = std::sqrt(3.5 * kKs / m);
  const double tc = kPi * std::sqrt(m / kKn) / std::sqrt(1.0 - beta * beta);
  const double cp_stuck = std::cos(omega_t * tc);
  for (double tan_theta : {0.01, 0.05, 0.1}) {
    const Oblique o = ObliqueImpact(tan_theta, mu, beta, kKs);
    ASSERT_TRUE(o.r.ok);
    std::cout << std::setprecision(5) << "[oblique sticking] tan " << tan_theta
              << ": impulse/(mu(1+e)m vn) " << o.impulse_ratio << ", v_cp'/v_cp "
              << o.cp_ratio << " (stuck oscillator " << cp_stuck << ", rigid rolling 0), "
              << "sliding steps " << o.r.sliding_steps << "/" << o.r.contact_steps << "\n";
    // Sticks for most of the contact (slips only where the Coulomb limit is near zero, at the
    // start and the end): fewer than 10% of the steps slide.
    EXPECT_LT(o.r.sliding_steps, o.r.contact_steps / 10);
    // The tangential impulse is far below the Coulomb bound mu·(1+e)·m·vn.
    EXPECT_LT(o.impulse_ratio, 0.1);
    // The contact-point velocity reverses (ks/kn = 0.5: omega_t·t_c = 1.33·pi).
    EXPECT_LT(o.cp_ratio, 0.0);
  }
  // In the small-angle limit it comes back as cos(omega_t·t_c) = -0.51: tolerance 0.05 (the
  // slip at the start and end of the contact; measured -0.53 at tan = 0.01).
  const Oblique o = ObliqueImpact(0.01, mu, beta, kKs);
  EXPECT_NEAR(o.cp_ratio, cp_stuck, 0.05);
}

TEST(ChungOoiObliqueImpact, TrendAndTransitionAngles) {
  const double mu = 0.3, beta = 0.1;
  // Monotone trend: the sliding fraction and the tangential impulse grow with the angle, up to
  // the Coulomb bound.
  double last_fraction = -1.0, last_impulse = -1.0;
  for (double tan_theta : {0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.3, 1.4, 1.6, 2.0, 3.0}) {
    const Oblique o = ObliqueImpact(tan_theta, mu, beta, kKs);
    ASSERT_TRUE(o.r.ok);
    const double fraction = static_cast<double>(o.r.sliding_steps) / o.r.contact_steps;
    std::cout << std::setprecision(5) << "[oblique sweep] tan " << tan_theta
              << ": sliding fraction " << fraction << ", impulse/(mu(1+e)m vn) "
              << o.impulse_ratio << ", v_cp'/vt " << o.cp_ratio << "\n";
    EXPECT_GE(fraction, last_fraction) << "tan " << tan_theta;
    EXPECT_GE(o.impulse_ratio, last_impulse - 1e-6) << "tan " << tan_theta;
    EXPECT_LE(o.impulse_ratio, 1.002) << "tan " << tan_theta;  // Coulomb bound (+0.2%)
    last_fraction = fraction;
    last_impulse = o.impulse_ratio;
  }

  // The angle from which the contact slides at every step, against the linear-model formula
  // tan = mu·max(kn/ks, 3.5·(1+e) - e·kn/ks), for three parameter sets (bisection, 24 steps).
  struct Case {
    double mu, beta, ks;
  };
  for (const Case c : {Case{0.3, 0.1, 0.5e6}, Case{0.5, 0.3, 0.8e6}, Case{0.5, 0.05, 0.2e6}}) {
    const double e = Restitution(c.beta);
    const double formula = c.mu * std::max(kKn / c.ks, 3.5 * (1.0 + e) - e * kKn / c.ks);
    const double rigid = 3.5 * c.mu * (1.0 + e);
    double lo = 0.0, hi = 10.0;
    for (int it = 0; it < 24; ++it) {
      const double mid = 0.5 * (lo + hi);
      const Oblique o = ObliqueImpact(mid, c.mu, c.beta, c.ks);
      (o.r.sliding_steps == o.r.contact_steps ? hi : lo) = mid;
    }
    // Where the rebound contact-point velocity changes sign (monotone in the angle).
    double cp_lo = 0.0, cp_hi = 10.0;
    for (int it = 0; it < 24; ++it) {
      const double mid = 0.5 * (cp_lo + cp_hi);
      (ObliqueImpact(mid, c.mu, c.beta, c.ks).cp_ratio > 0.0 ? cp_hi : cp_lo) = mid;
    }
    std::cout << std::setprecision(5) << "[oblique transition] mu " << c.mu << " beta "
              << c.beta << " ks/kn " << c.ks / kKn << ": slides throughout from tan " << hi
              << " (linear-model formula " << formula << ", rigid-body 3.5mu(1+e) " << rigid
              << "); v_cp' changes sign at tan " << cp_hi << "\n";
    // Linear-model sliding threshold: tolerance 2% (measured within 0.8%, below the formula
    // because of the shorter lever arm r - delta).
    EXPECT_NEAR(hi, formula, 0.02 * formula);
    // Rigid-body transition tan = 3.5·mu·(1+e) as the sign change of v_cp': tolerance 2%.
    EXPECT_NEAR(cp_hi, rigid, 0.02 * rigid);
  }
}

}  // namespace
}  // namespace interlock
