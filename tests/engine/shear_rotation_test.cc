// How the linear law carries the stored shear force into the turned contact plane
// (engine/contact_properties.h, ShearRotation; engine/linear_contact.h, ShearIntoNewPlane):
//   - a loaded pair rotating as a rigid body, so that the contact rolls around the first sphere
//     at constant overlap: under kRotate |Fs| stays what it was and Fs turns with the pair;
//     under kProject |Fs| shrinks by cos(Ω·dt) each step, as the old law does;
//   - both bodies spinning together about the normal (the twist): under kRotate Fs turns with
//     them by Ω·t, under kProject it stays fixed in global axes;
//   - a contact sliding at constant velocity ends at the Coulomb limit μ·Fn in both modes, and
//     under kRotate also while its plane turns and twists;
//   - in a World (the contact stage, its scalar and its two-lane path, and a snapshot) the
//     twist reaches the stored spring from the bodies' spins;
//   - kProject gives the bits of the law as it was before the option existed (its formula is
//     copied here), with and without the rotation branch compiled in.
// The laws are driven with prescribed geometry (normal, overlap, velocities, spins), so each
// figure has a closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "engine/linear_contact.h"
#include "engine/world.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

constexpr double kDt = 1.0e-5;       // [s]
constexpr double kRadius = 0.01;     // both spheres [m]
constexpr double kOverlap = 1.0e-4;  // [m]: Fn = kn·overlap = 100 N
constexpr double kFriction = 0.5;    // Coulomb limit 50 N

LinearCoefficients Coefficients(ShearRotation rotation) {
  ContactProperties p;
  p.normal_stiffness = 1.0e6;
  p.shear_stiffness = 0.5e6;
  p.friction = kFriction;
  p.normal_damping = 0.0;
  p.shear_damping = 0.0;
  p.shear_rotation = rotation;
  return LinearCoefficients::From(p);
}

// The relative velocity of j's contact point with respect to i's, as the contact stage forms it
// (engine/world_contacts.cc): v_j - v_i - (lever_i·w_i + lever_j·w_j) × n.
Vec3 RelativeVelocity(const Vec3& v_i, const Vec3& v_j, const Vec3& w_i, const Vec3& w_j,
                      const Vec3& normal) {
  const double lever = kRadius - 0.5 * kOverlap;
  return v_j - v_i - Cross(lever * w_i + lever * w_j, normal);
}

// A pair rotating rigidly at Ω about z through i's centre: j's centre moves on a circle of
// radius d around i, n(θ) = (cos θ, sin θ, 0), and both spin at Ω·ẑ. The contact point has no
// relative velocity, so the law adds no shear increment: only the carrying of Fs is seen.
// Returns Fs after `steps` steps of Ω·dt = `turn`, from Fs = F0 along the tangent (0, 1, 0).
Vec3 RollAround(ShearRotation rotation, double f0, double turn, int steps) {
  const LinearCoefficients c = Coefficients(rotation);
  const double omega = turn / kDt;
  const double d = 2.0 * kRadius - kOverlap;
  const Vec3 spin{0.0, 0.0, omega};
  Vec3 shear{0.0, f0, 0.0};
  for (int s = 1; s <= steps; ++s) {
    const double theta = s * turn;
    const Vec3 n{std::cos(theta), std::sin(theta), 0.0};
    const Vec3 v_j = Cross(spin, d * n);
    LinearContactForce<false, true>(c, n, kOverlap, RelativeVelocity({}, v_j, spin, spin, n),
                                    spin, spin, 2.0, kDt, shear, nullptr);
  }
  return shear;
}

TEST(ShearRotation, RotateKeepsShearMagnitudeOfAContactRollingAroundASphere) {
  const double f0 = 10.0;   // N, a fifth of the Coulomb limit: it never slides
  const double turn = 0.01;  // rad per step
  const int steps = 6283;    // ten revolutions
  const Vec3 rotated = RollAround(ShearRotation::kRotate, f0, turn, steps);
  EXPECT_NEAR(Norm(rotated), f0, 1e-10 * f0);
  // ... and it turned with the pair: along the tangent of the final normal.
  const double theta = steps * turn;
  const Vec3 tangent{-std::sin(theta), std::cos(theta), 0.0};
  EXPECT_NEAR(Dot(rotated, tangent), f0, 1e-10 * f0);

  // The projection keeps only cos(turn) of it each step: 73 % after ten revolutions.
  const Vec3 projected = RollAround(ShearRotation::kProject, f0, turn, steps);
  EXPECT_NEAR(Norm(projected), f0 * std::pow(std::cos(turn), steps), 1e-9 * f0);
  EXPECT_LT(Norm(projected), 0.75 * f0);
  EXPECT_NEAR(Dot(projected, tangent), Norm(projected), 1e-9 * f0);
}

// Both bodies spinning at `spin_i` and `spin_j` about the fixed normal x̂, the line of centres:
// nothing moves at the contact point. Returns Fs after `steps` steps, from F0 along ŷ.
Vec3 Twist(ShearRotation rotation, double f0, const Vec3& spin_i, const Vec3& spin_j,
           int steps) {
  const LinearCoefficients c = Coefficients(rotation);
  const Vec3 n{1.0, 0.0, 0.0};
  Vec3 shear{0.0, f0, 0.0};
  for (int s = 0; s < steps; ++s) {
    LinearContactForce<false, true>(c, n, kOverlap, RelativeVelocity({}, {}, spin_i, spin_j, n),
                                    spin_i, spin_j, 2.0, kDt, shear, nullptr);
  }
  return shear;
}

TEST(ShearRotation, RotateTurnsShearWithAPairSpinningAboutTheNormal) {
  const double f0 = 10.0;
  const double omega = 100.0;  // rad/s: 1e-3 rad per step
  const int steps = 1000;      // one radian
  const Vec3 spin{omega, 0.0, 0.0};
  const Vec3 turned = Twist(ShearRotation::kRotate, f0, spin, spin, steps);
  // Each step turns by atan(Ω·dt) about +x: ŷ towards ẑ.
  const double angle = steps * std::atan(omega * kDt);
  EXPECT_NEAR(angle, 1.0, 1e-6);
  EXPECT_NEAR(Norm(turned), f0, 1e-12 * f0);
  EXPECT_NEAR(turned.x, 0.0, 1e-12 * f0);
  EXPECT_NEAR(turned.y, f0 * std::cos(angle), 1e-9 * f0);
  EXPECT_NEAR(turned.z, f0 * std::sin(angle), 1e-9 * f0);

  // The twist is the mean spin's: one body spinning alone turns Fs by half as much.
  const Vec3 half = Twist(ShearRotation::kRotate, f0, spin, Vec3{}, steps);
  const double half_angle = steps * std::atan(0.5 * omega * kDt);
  EXPECT_NEAR(half.y, f0 * std::cos(half_angle), 1e-9 * f0);
  EXPECT_NEAR(half.z, f0 * std::sin(half_angle), 1e-9 * f0);

  // The projection ignores the twist: Fs stays fixed in global axes while the pair turns.
  const Vec3 fixed = Twist(ShearRotation::kProject, f0, spin, spin, steps);
  EXPECT_EQ(fixed.x, 0.0);
  EXPECT_EQ(fixed.y, f0);
  EXPECT_EQ(fixed.z, 0.0);
}

// A contact sliding at 0.1 m/s along x̂ on a plane that, for `roll` > 0, also turns with a
// rigid rotation of the pair about ẑ and twists with both spins' x components. Returns the
// largest |Fs| / (μ·Fn) seen and the last one.
std::pair<double, double> Slide(ShearRotation rotation, double roll, int steps) {
  const LinearCoefficients c = Coefficients(rotation);
  const double limit = kFriction * c.kn * kOverlap;
  const double d = 2.0 * kRadius - kOverlap;
  Vec3 shear{};
  double largest = 0.0, last = 0.0;
  for (int s = 1; s <= steps; ++s) {
    const double theta = s * roll;
    const Vec3 n{std::cos(theta), std::sin(theta), 0.0};
    const Vec3 spin{0.0, 0.0, roll / kDt};
    const Vec3 twist_spin = spin + Vec3{50.0 * n.x, 50.0 * n.y, 0.0};
    // j also slides at 0.1 m/s along z, across the plane's turning.
    const Vec3 v_j = Cross(spin, d * n) + Vec3{0.0, 0.0, 0.1};
    LinearContactForce<false, true>(c, n, kOverlap,
                                    RelativeVelocity({}, v_j, twist_spin, twist_spin, n),
                                    twist_spin, twist_spin, 2.0, kDt, shear, nullptr);
    last = Norm(shear) / limit;
    largest = std::max(largest, last);
  }
  return {largest, last};
}

TEST(ShearRotation, BothModesSlideAtTheCoulombLimit) {
  // Stuck, the spring grows by ks·v·dt = 0.5 N per step: 100 steps reach the 50 N limit.
  for (ShearRotation rotation : {ShearRotation::kProject, ShearRotation::kRotate}) {
    const auto [largest, last] = Slide(rotation, 0.0, 400);
    EXPECT_NEAR(last, 1.0, 1e-14);
    EXPECT_LE(largest, 1.0 + 1e-14);
  }
  // Turning and twisting as it slides: kRotate still ends each step on the limit, never above.
  {
    const auto [largest, last] = Slide(ShearRotation::kRotate, 0.01, 1000);
    EXPECT_NEAR(last, 1.0, 1e-14);
    EXPECT_LE(largest, 1.0 + 1e-14);
  }
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(const Vec3& a, const Vec3& b) {
  return SameBits(a.x, b.x) && SameBits(a.y, b.y) && SameBits(a.z, b.z);
}

// The law as it was before ShearRotation existed (engine/linear_contact.h at that time), kept
// here verbatim in its arithmetic so that kProject is pinned to it.
template <bool kTrackEnergy>
Vec3 OldLinearContactForce(const LinearCoefficients& c, const Vec3& normal, double overlap,
                           const Vec3& relative_velocity, double inv_mass_sum, double dt,
                           Vec3& shear_force, ContactDissipation* dissipation) {
  const double vn = Dot(relative_velocity, normal);
  const Vec3 vt = relative_velocity - vn * normal;
  const double fn_linear = c.kn * overlap;
  Vec3 fs = shear_force - Dot(shear_force, normal) * normal;
  fs += (c.ks * dt) * vt;
  const double limit = c.friction * fn_linear;
  const double fs_sq = SquaredNorm(fs);
  bool sliding = false;
  if (fs_sq > limit * limit) {
    sliding = true;
    const double fs_norm = std::sqrt(fs_sq);
    const double scale = fs_norm > 0.0 ? limit / fs_norm : 0.0;
    if constexpr (kTrackEnergy) dissipation->slip += limit * (fs_norm - limit) / c.ks;
    fs *= scale;
  }
  shear_force = fs;
  double cn = c.cn_absolute;
  double cs = c.cs_absolute;
  if (c.cn_per_sqrt_mass != 0.0 || c.cs_per_sqrt_mass != 0.0) {
    const double root_mass = 1.0 / std::sqrt(inv_mass_sum);
    cn += c.cn_per_sqrt_mass * root_mass;
    cs += c.cs_per_sqrt_mass * root_mass;
  }
  if (sliding && c.shear_dashpot_off_when_sliding) cs = 0.0;
  double fn_total = fn_linear - cn * vn;
  if (c.no_tension && fn_total < 0.0) fn_total = 0.0;
  const Vec3 fs_dashpot = cs * vt;
  if constexpr (kTrackEnergy) {
    const double fn_dashpot = fn_total - fn_linear;
    dissipation->dashpot += (-fn_dashpot * vn + Dot(fs_dashpot, vt)) * dt;
  }
  return (-fn_total) * normal + fs + fs_dashpot;
}

TEST(ShearRotation, ProjectHasTheBitsOfTheLawBeforeTheOption) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ContactProperties p;
  p.normal_stiffness = 1.0e6;
  p.shear_stiffness = 0.5e6;
  p.normal_damping = 0.3;
  p.shear_damping = 0.2;
  p.dashpot_mode = DashpotMode::kNoTensionShearOff;
  const LinearCoefficients c = LinearCoefficients::From(p);
  ASSERT_FALSE(c.rotate_shear);
  int sliding = 0;
  for (int k = 0; k < 5000; ++k) {
    Vec3 n{unit(rng), unit(rng), unit(rng)};
    n = (1.0 / Norm(n)) * n;
    const Vec3 v{unit(rng), unit(rng), unit(rng)};
    const Vec3 shear{20.0 * unit(rng), 20.0 * unit(rng), 20.0 * unit(rng)};
    const Vec3 w_i{100.0 * unit(rng), 100.0 * unit(rng), 100.0 * unit(rng)};
    const Vec3 w_j{100.0 * unit(rng), 100.0 * unit(rng), 100.0 * unit(rng)};
    const double overlap = 5.0e-5 * (1.0 + unit(rng));
    const double inv_mass_sum = 1.0 / (0.01 + 0.005 * (1.0 + unit(rng)));
    Vec3 s_old = shear, s_branch = shear, s_plain = shear;
    ContactDissipation d_old, d_branch, d_plain;
    const Vec3 f_old =
        OldLinearContactForce<true>(c, n, overlap, v, inv_mass_sum, kDt, s_old, &d_old);
    const Vec3 f_branch = LinearContactForce<true, true>(c, n, overlap, v, w_i, w_j,
                                                         inv_mass_sum, kDt, s_branch, &d_branch);
    const Vec3 f_plain = LinearContactForce<true, false>(c, n, overlap, v, w_i, w_j,
                                                         inv_mass_sum, kDt, s_plain, &d_plain);
    ASSERT_TRUE(SameBits(f_branch, f_old)) << "case " << k;
    ASSERT_TRUE(SameBits(s_branch, s_old)) << "case " << k;
    ASSERT_TRUE(SameBits(f_plain, f_old)) << "case " << k;
    ASSERT_TRUE(SameBits(s_plain, s_old)) << "case " << k;
    ASSERT_TRUE(SameBits(d_branch.slip, d_old.slip) && SameBits(d_plain.slip, d_old.slip));
    ASSERT_TRUE(SameBits(d_branch.dashpot, d_old.dashpot) &&
                SameBits(d_plain.dashpot, d_old.dashpot));
    sliding += d_old.slip > 0.0;
  }
  EXPECT_GT(sliding, 1000);  // both branches of the Coulomb test were compared
}

TEST(ShearRotation, ANewContactGetsTheSameForceInBothModes) {
  // A zero spring has nothing to rotate: the first step of a contact is the same in both.
  const Vec3 n{0.0, 0.6, 0.8};
  const Vec3 v{0.3, -0.2, 0.1};
  const Vec3 w{10.0, 20.0, 30.0};
  Vec3 s_project{}, s_rotate{};
  const Vec3 f_project = LinearContactForce<false, true>(
      Coefficients(ShearRotation::kProject), n, kOverlap, v, w, w, 2.0, kDt, s_project, nullptr);
  const Vec3 f_rotate = LinearContactForce<false, true>(
      Coefficients(ShearRotation::kRotate), n, kOverlap, v, w, w, 2.0, kDt, s_rotate, nullptr);
  EXPECT_TRUE(SameBits(f_project, f_rotate));
  EXPECT_TRUE(SameBits(s_project, s_rotate));
}

TEST(ShearRotation, MixedMaterialsRotateWhenEitherAsks) {
  ContactProperties a, b;
  b.shear_rotation = ShearRotation::kRotate;
  EXPECT_EQ(MixContactProperties(a, a).shear_rotation, ShearRotation::kProject);
  EXPECT_EQ(MixContactProperties(a, b).shear_rotation, ShearRotation::kRotate);
  EXPECT_EQ(MixContactProperties(b, a).shear_rotation, ShearRotation::kRotate);
}

// `copies` pairs, 1 m apart: a fixed (kinematic) sphere at the origin and one touching it along
// x̂, so heavy (1e6 kg) that the contact does not move it. Both spin at 20 rad/s about x̂, the
// normal; the fixed one also spins about ẑ, so that its surface slides past the heavy one at
// 0.02 m/s along ŷ while neither centre moves (the normal stays x̂). A light sphere far from them
// sets the time step. No gravity, no damping, a force holding the heavy one at the overlap,
// friction high enough that nothing slides. One copy goes through the contact stage's scalar
// law, two through its two-lane law.
struct WorldRun {
  std::vector<Vec3> springs;  // each pair's stored shear force after the run [N]
  double time = 0.0;          // simulated [s]
};

constexpr double kWorldSpin = 20.0;  // [rad/s]

WorldRun WorldSprings(ShearRotation rotation, int copies, int steps,
                      const std::string& snapshot = "") {
  WorldOptions o;
  o.gravity = {};
  o.threads = 1;
  Domain d;
  d.lower = {-1.0, -1.0, -1.0};
  d.upper = {1.0, 1.0 + copies, 1.0};
  World world(o, d);
  Material m = test::PlainMaterial();
  m.contact = ContactProperties{};
  m.contact.friction = 10.0;
  m.contact.normal_damping = 0.0;
  m.contact.shear_rotation = rotation;
  world.AddMaterial(m);
  const Vec3 spin{kWorldSpin, 0.0, 0.0};
  std::vector<BodyId> heavy;
  for (int c = 0; c < copies; ++c) {
    SphereSpec fixed;
    fixed.position = {0.0, 1.0 * c, 0.0};
    fixed.radius = kRadius;
    fixed.kinematic = true;
    fixed.angular_velocity = spin + Vec3{0.0, 0.0, 0.02 / (kRadius - 0.5 * kOverlap)};
    world.AddSphere(fixed);
    SphereSpec slider = fixed;
    slider.kinematic = false;
    slider.mass = 1.0e6;
    slider.position = {2.0 * kRadius - kOverlap, 1.0 * c, 0.0};
    slider.angular_velocity = spin;
    heavy.push_back(world.AddSphere(slider));
  }
  SphereSpec light;
  light.position = {0.5, 0.5, 0.5};
  light.radius = kRadius;
  world.AddSphere(light);
  world.Prepare();
  // Held against the fixed sphere at the overlap's force, so that the contact stays loaded.
  const Vec3 hold{-m.contact.normal_stiffness * kOverlap, 0.0, 0.0};
  for (BodyId id : heavy) world.SetAppliedForce(id, hold);
  EXPECT_TRUE(world.Run(steps).ok());
  if (!snapshot.empty()) {
    world.SaveSnapshot(snapshot);
    World loaded = World::LoadSnapshot(snapshot);
    EXPECT_EQ(loaded.model().materials.at(0).contact.shear_rotation, rotation);
    EXPECT_TRUE(loaded.Run(steps).ok());
    return {loaded.state().pairs.shear, loaded.time()};
  }
  return {world.state().pairs.shear, world.time()};
}

TEST(ShearRotation, WorldTwistsTheSpringWithTheBodiesSpin) {
  const int steps = 2000;
  for (int copies : {1, 2}) {
    const WorldRun project = WorldSprings(ShearRotation::kProject, copies, steps);
    const WorldRun rotate = WorldSprings(ShearRotation::kRotate, copies, steps);
    ASSERT_EQ(project.springs.size(), static_cast<std::size_t>(copies));
    ASSERT_EQ(rotate.springs.size(), static_cast<std::size_t>(copies));
    // dFs/dt = ks·v·ŷ' + Ω·x̂ × Fs from Fs = 0: Fs_z / Fs_y = tan(Ω·t / 2) (about 0.4 here).
    const double expected = std::tan(0.5 * kWorldSpin * rotate.time);
    ASSERT_GT(expected, 0.3);
    for (int c = 0; c < copies; ++c) {
      const Vec3& fp = project.springs[c];
      const Vec3& fr = rotate.springs[c];
      // Projected, the spring stays along ŷ, the sliding direction: the spins are ignored.
      ASSERT_GT(std::abs(fp.y), 100.0) << copies << " copies";
      EXPECT_LT(std::abs(fp.z), 1e-3 * std::abs(fp.y)) << copies << " copies";
      // Rotated, it turned with the spins about x̂ (the sign: with the pair's rotation, which
      // carries the first body's force from ŷ towards ẑ or from -ŷ towards -ẑ).
      EXPECT_NEAR(fr.z / fr.y, expected, 0.02 * expected) << copies << " copies";
    }
  }
  // The option survives a snapshot: the loaded World goes on twisting, as the first did.
  const std::string path = ::testing::TempDir() + "/shear_rotation_snapshot.ilsnap";
  const WorldRun continued = WorldSprings(ShearRotation::kRotate, 1, steps / 2, path);
  const WorldRun straight = WorldSprings(ShearRotation::kRotate, 1, steps);
  EXPECT_EQ(continued.springs.at(0).x, straight.springs.at(0).x);
  EXPECT_EQ(continued.springs.at(0).y, straight.springs.at(0).y);
  EXPECT_EQ(continued.springs.at(0).z, straight.springs.at(0).z);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace interlock
