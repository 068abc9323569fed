// Rolling resistance (engine/rolling_resistance.h, PFC's rrlinear) against closed-form rigid-body
// results for a sphere on a plane wall, with sliding friction high enough that it never slips:
//   - rolling on a level floor with the moment at its limit M = μr·R·m·g, the sphere
//     decelerates at a = (5/7)·μr·g: m·a = F, I·α = -R·F - M, a = R·α, I = (2/5)·m·R²;
//   - on a slope of angle θ it stays put when μr ≥ tan θ and otherwise rolls down at
//     a = (5/7)·g·(sin θ - μr·cos θ);
//   - the energy ledger still balances (rolling slip is booked with friction, the rolling
//     spring's energy with the contact strain);
//   - μr = 0 leaves the plain linear model: the sphere rolls on at its speed;
//   - between two spheres R̄ = R1·R2/(R1 + R2): a sphere on top of a fixed equal one, off the
//     apex by φ, needs the moment R·m·g·sin φ and gets at most μr·(R/2)·m·g·cos φ, so it stays
//     when μr ≥ 2·tan φ and rolls off otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/world.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

constexpr double kRadius = 0.005;  // [m]
constexpr double kKn = 1.0e6;      // [N/m]
constexpr double kG = 9.81;        // [m/s²]

double Mass() { return 2650.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3); }

ContactProperties FloorContact(double rolling_friction) {
  ContactProperties c;
  c.normal_stiffness = kKn;
  c.shear_stiffness = 0.5 * kKn;
  c.friction = 1.0;  // no sliding: the tests are about rolling
  c.normal_damping = 0.3;
  c.rolling_friction = rolling_friction;
  return c;
}

struct Scene {
  World world;
  BodyId ball = 0;
  Vec3 downhill;  // unit vector along the floor, downhill (or along the initial motion)
};

// A sphere resting on a plane through the origin tilted by `slope` about y, given speed `speed`
// along the floor and the spin of rolling without slip.
Scene MakeScene(double rolling_friction, double slope, double speed, bool track_energy = false) {
  WorldOptions o;
  o.gravity = {0.0, 0.0, -kG};
  o.threads = 1;
  o.track_energy = track_energy;
  Domain d;
  d.lower = {-1.0, -0.1, -1.0};
  d.upper = {1.0, 0.1, 1.0};
  Scene s{World(o, d), 0, {}};
  Material m = test::PlainMaterial();
  m.contact = FloorContact(rolling_friction);
  s.world.AddMaterial(m);
  const Vec3 normal{std::sin(slope), 0.0, std::cos(slope)};  // floor falls towards +x
  s.downhill = {std::cos(slope), 0.0, -std::sin(slope)};
  WallSpec floor;
  floor.name = "floor";
  floor.shape = WallShape::kPlane;
  floor.point = {0.0, 0.0, 0.0};
  floor.normal = normal;
  floor.contact = FloorContact(rolling_friction);
  s.world.AddWall(floor);
  SphereSpec ball;
  // Resting on the floor at its static overlap.
  const double overlap = Mass() * kG * std::cos(slope) / kKn;
  ball.position = (kRadius - overlap) * normal;
  ball.radius = kRadius;
  ball.velocity = speed * s.downhill;
  // Rolling without slip: w × (-R·n) = -v, so w = (v/R)·(n × downhill).
  ball.angular_velocity = (speed / kRadius) * Cross(normal, s.downhill);
  s.ball = s.world.AddSphere(ball);
  s.world.Prepare();
  return s;
}

double SpeedAlong(const Scene& s) {
  return Dot(s.world.bodies().velocity[s.world.IndexOf(s.ball)], s.downhill);
}

double TravelAlong(const Scene& s) {
  return Dot(s.world.bodies().position[s.world.IndexOf(s.ball)], s.downhill);
}

std::int64_t StepsFor(const World& world, double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds / world.time_step()));
}

TEST(RollingResistance, RollingSphereDeceleratesAtFiveSeventhsMuRG) {
  const double mu_r = 0.05, v0 = 0.3, t = 0.3;
  Scene s = MakeScene(mu_r, 0.0, v0);
  ASSERT_TRUE(s.world.Run(StepsFor(s.world, t)).ok());
  const double expected = v0 - 5.0 / 7.0 * mu_r * kG * t;  // 0.195 m/s
  EXPECT_NEAR(SpeedAlong(s) / expected, 1.0, 0.01) << "speed " << SpeedAlong(s) << " m/s";
  // Still rolling without slip: the contact point is at rest.
  const std::size_t i = s.world.IndexOf(s.ball);
  const Vec3 w = s.world.bodies().angular_velocity[i];
  EXPECT_NEAR(w.y * kRadius / SpeedAlong(s), 1.0, 0.01);
}

TEST(RollingResistance, WithoutItTheSphereRollsOn) {
  const double v0 = 0.3;
  Scene s = MakeScene(0.0, 0.0, v0);
  ASSERT_TRUE(s.world.Run(StepsFor(s.world, 0.3)).ok());
  EXPECT_NEAR(SpeedAlong(s) / v0, 1.0, 1e-3);
}

TEST(RollingResistance, SphereStandsOnASlopeWhenMuRExceedsTanTheta) {
  const double slope = 0.1;  // rad; tan θ = 0.1003
  Scene s = MakeScene(1.5 * std::tan(slope), slope, 0.0);
  const double x0 = TravelAlong(s);
  ASSERT_TRUE(s.world.Run(StepsFor(s.world, 0.2)).ok());
  // Free rolling would cover (5/7)·g·sin θ·t²/2 = 14 mm in 0.2 s; held, only the rolling
  // spring's elastic turn (M/kr ~ 1e-4 rad, under a micrometre at the centre).
  EXPECT_LT(std::abs(TravelAlong(s) - x0), 1e-6);
  EXPECT_LT(std::abs(SpeedAlong(s)), 1e-4);
}

TEST(RollingResistance, SphereRollsDownASlopeSteeperThanItsMuR) {
  const double slope = 0.1, mu_r = 0.5 * std::tan(slope), t = 0.2;
  Scene s = MakeScene(mu_r, slope, 0.0);
  const double x0 = TravelAlong(s);
  ASSERT_TRUE(s.world.Run(StepsFor(s.world, t)).ok());
  const double a = 5.0 / 7.0 * kG * (std::sin(slope) - mu_r * std::cos(slope));
  EXPECT_NEAR((TravelAlong(s) - x0) / (0.5 * a * t * t), 1.0, 0.02);
  EXPECT_NEAR(SpeedAlong(s) / (a * t), 1.0, 0.02);
}

TEST(RollingResistance, EnergyLedgerBalances) {
  Scene s = MakeScene(0.05, 0.0, 0.3, /*track_energy=*/true);
  const double e0 = s.world.Energy().Total();
  const double kinetic0 = s.world.Energy().Kinetic();
  ASSERT_TRUE(s.world.Run(StepsFor(s.world, 0.3)).ok());
  const EnergyReport e = s.world.Energy();
  // Most of the kinetic energy went into rolling slip, booked with friction.
  EXPECT_GT(e.flows.friction_dissipated, 0.3 * kinetic0);
  EXPECT_NEAR((e.Total() - e0) / kinetic0, 0.0, 1e-3)
      << "kinetic " << e.Kinetic() << " J, dissipated " << e.Dissipated() << " J";
}

// Sphere A resting on a fixed equal sphere B, off its apex by `angle`, at the static overlap:
// how far its centre moved in `seconds` (NaN when the run fails, so that no bound passes).
double RollOffDistance(double rolling_friction, double angle, double seconds) {
  WorldOptions o;
  o.gravity = {0.0, 0.0, -kG};
  o.threads = 1;
  Domain d;
  d.lower = {-0.1, -0.1, -0.1};
  d.upper = {0.1, 0.1, 0.1};
  World world(o, d);
  Material m = test::PlainMaterial();
  m.contact = FloorContact(rolling_friction);
  world.AddMaterial(m);
  SphereSpec fixed;
  fixed.radius = kRadius;
  fixed.kinematic = true;
  world.AddSphere(fixed);
  const Vec3 n{std::sin(angle), 0.0, std::cos(angle)};
  SphereSpec top;
  top.radius = kRadius;
  top.position = (2.0 * kRadius - Mass() * kG * std::cos(angle) / kKn) * n;
  const BodyId a = world.AddSphere(top);
  world.Prepare();
  const Vec3 start = world.bodies().position[world.IndexOf(a)];
  if (!world.Run(StepsFor(world, seconds)).ok()) return std::nan("");
  return Norm(world.bodies().position[world.IndexOf(a)] - start);
}

TEST(RollingResistance, SphereStaysOnASphereWhenMuRExceedsTwiceTanPhi) {
  const double phi = 0.05;  // rad
  EXPECT_LT(RollOffDistance(1.5 * 2.0 * std::tan(phi), phi, 0.2), 1e-6);
  EXPECT_GT(RollOffDistance(0.5 * 2.0 * std::tan(phi), phi, 0.2), 1e-3);
  // And R̄ is the pair's, not one radius: μr just above tan φ (enough with R̄ = R) lets it go.
  EXPECT_GT(RollOffDistance(1.2 * std::tan(phi), phi, 0.2), 1e-3);
}

}  // namespace
}  // namespace interlock
