// The two-lane linear law (engine/linear_contact_x2.h) must give, in each lane, the bits of the
// scalar law (engine/linear_contact.h): force, updated shear spring and ledger increments, over
// every branch of the scalar law (sticking and sliding, no-tension clipping, the shear dashpot
// switched off while sliding, absolute and critical-ratio damping, the shear force projected or
// rotated with the twist, two pair kinds in one call).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "engine/linear_contact.h"
#include "engine/linear_contact_x2.h"

namespace interlock {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(const Vec3& a, const Vec3& b) {
  return SameBits(a.x, b.x) && SameBits(a.y, b.y) && SameBits(a.z, b.z);
}

LinearCoefficients Coefficients(DashpotMode mode, DampingInput input, double damping,
                                ShearRotation rotation = ShearRotation::kProject) {
  ContactProperties p;
  p.normal_stiffness = 1.0e6;
  p.shear_stiffness = 0.5e6;
  p.friction = 0.5;
  p.damping_input = input;
  p.normal_damping = damping;
  p.shear_damping = damping;
  p.dashpot_mode = mode;
  p.shear_rotation = rotation;
  return LinearCoefficients::From(p);
}

struct Case {
  Vec3 normal, relative_velocity, shear, spin_i, spin_j;
  double overlap, inv_mass_sum;
};

Case RandomCase(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Case c;
  Vec3 n{unit(rng), unit(rng), unit(rng)};
  n = (1.0 / Norm(n)) * n;
  c.normal = n;
  // Velocities up to 1 m/s and shear springs up to 20 N against normal forces up to 50 N:
  // about half the contacts slide, and fast separations clip the normal force at zero.
  c.relative_velocity = {unit(rng), unit(rng), unit(rng)};
  c.shear = {20.0 * unit(rng), 20.0 * unit(rng), 20.0 * unit(rng)};
  c.overlap = 5.0e-5 * (1.0 + unit(rng));
  c.inv_mass_sum = 1.0 / (0.01 + 0.005 * (1.0 + unit(rng)));
  // Spins up to 100 rad/s: twists up to 1e-3 rad per step. The stored spring is not in the
  // plane of `normal`, as after a step whose normal turned.
  c.spin_i = {100.0 * unit(rng), 100.0 * unit(rng), 100.0 * unit(rng)};
  c.spin_j = {100.0 * unit(rng), 100.0 * unit(rng), 100.0 * unit(rng)};
  return c;
}

template <bool kTrackEnergy>
void ExpectLanesMatchScalar(const LinearCoefficients& a, const LinearCoefficients& b,
                            int* sliding_seen) {
  std::mt19937_64 rng(42);
  const double dt = 1.0e-5;
  for (int n = 0; n < 2000; ++n) {
    const Case c0 = RandomCase(rng), c1 = RandomCase(rng);

    Vec3 shear0 = c0.shear, shear1 = c1.shear;
    ContactDissipation d0, d1;
    const Vec3 f0 = LinearContactForce<kTrackEnergy, true>(a, c0.normal, c0.overlap,
                                                     c0.relative_velocity, c0.spin_i, c0.spin_j,
                                                     c0.inv_mass_sum, dt, shear0, &d0);
    const Vec3 f1 = LinearContactForce<kTrackEnergy, true>(b, c1.normal, c1.overlap,
                                                     c1.relative_velocity, c1.spin_i, c1.spin_j,
                                                     c1.inv_mass_sum, dt, shear1, &d1);

    Vec3x2 shear = Vec3x2::Pack(c0.shear, c1.shear);
    ContactDissipationX2 d;
    const Vec3x2 f = LinearContactForceX2<kTrackEnergy, true>(
        LinearCoefficientsX2::Pack(a, b), Vec3x2::Pack(c0.normal, c1.normal),
        Double2{c0.overlap, c1.overlap},
        Vec3x2::Pack(c0.relative_velocity, c1.relative_velocity),
        Vec3x2::Pack(c0.spin_i, c1.spin_i), Vec3x2::Pack(c0.spin_j, c1.spin_j),
        Double2{c0.inv_mass_sum, c1.inv_mass_sum}, dt, shear, &d);

    ASSERT_TRUE(SameBits(f.Lane(0), f0)) << "case " << n << " lane 0 force";
    ASSERT_TRUE(SameBits(f.Lane(1), f1)) << "case " << n << " lane 1 force";
    ASSERT_TRUE(SameBits(shear.Lane(0), shear0)) << "case " << n << " lane 0 shear spring";
    ASSERT_TRUE(SameBits(shear.Lane(1), shear1)) << "case " << n << " lane 1 shear spring";
    if constexpr (kTrackEnergy) {
      ASSERT_TRUE(SameBits(d.dashpot[0], d0.dashpot)) << "case " << n;
      ASSERT_TRUE(SameBits(d.dashpot[1], d1.dashpot)) << "case " << n;
      // The scalar law adds slip only where the contact slides.
      ASSERT_TRUE(SameBits(d.sliding[0] ? d.slip[0] : 0.0, d0.slip)) << "case " << n;
      ASSERT_TRUE(SameBits(d.sliding[1] ? d.slip[1] : 0.0, d1.slip)) << "case " << n;
    }
    *sliding_seen += (d0.slip > 0.0) + (d1.slip > 0.0);
  }
}

TEST(LinearContactX2, EachLaneHasTheScalarLawsBits) {
  const LinearCoefficients absolute =
      Coefficients(DashpotMode::kNoTension, DampingInput::kAbsolute, 11.35);
  const LinearCoefficients ratio =
      Coefficients(DashpotMode::kNoTensionShearOff, DampingInput::kCriticalRatio, 0.3);
  const LinearCoefficients full = Coefficients(DashpotMode::kFull, DampingInput::kCriticalRatio,
                                               0.7);
  const LinearCoefficients shear_off =
      Coefficients(DashpotMode::kShearOffWhenSliding, DampingInput::kAbsolute, 5.0);
  const LinearCoefficients rotate = Coefficients(
      DashpotMode::kNoTension, DampingInput::kCriticalRatio, 0.3, ShearRotation::kRotate);
  int sliding = 0;
  ExpectLanesMatchScalar<true>(absolute, absolute, &sliding);
  ExpectLanesMatchScalar<true>(rotate, rotate, &sliding);
  ExpectLanesMatchScalar<true>(rotate, full, &sliding);
  ExpectLanesMatchScalar<false>(ratio, rotate, &sliding);
  ExpectLanesMatchScalar<true>(absolute, ratio, &sliding);
  ExpectLanesMatchScalar<true>(full, shear_off, &sliding);
  ExpectLanesMatchScalar<false>(ratio, full, &sliding);
  // The cases must exercise the sliding branch (the ledger shows it only with energy on).
  EXPECT_GT(sliding, 3500);
}

TEST(LinearContactX2, NoTensionClipsEachLaneOnItsOwn) {
  // Lane 0 separates fast (its dashpot would pull), lane 1 approaches: only lane 0 is clipped.
  const LinearCoefficients c = Coefficients(DashpotMode::kNoTension, DampingInput::kAbsolute,
                                            1.0e3);
  const Vec3 n{0.0, 0.0, 1.0};
  Vec3x2 shear = Vec3x2::Pack(Vec3{}, Vec3{});
  ContactDissipationX2 d;
  const Vec3x2 f = LinearContactForceX2<false, true>(
      LinearCoefficientsX2::Pack(c, c), Vec3x2::Pack(n, n), Double2{1.0e-6, 1.0e-6},
      Vec3x2::Pack(Vec3{0.0, 0.0, 1.0}, Vec3{0.0, 0.0, -1.0}), Vec3x2::Pack(Vec3{}, Vec3{}),
      Vec3x2::Pack(Vec3{}, Vec3{}), Double2{100.0, 100.0}, 1.0e-5,
      shear, &d);
  EXPECT_EQ(f.Lane(0).z, 0.0);                        // 1 N spring against a 1000 N pull
  EXPECT_DOUBLE_EQ(f.Lane(1).z, -(1.0 + 1.0e3));      // spring plus dashpot, pushing i away
}

}  // namespace
}  // namespace interlock
