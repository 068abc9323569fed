// Walls: a plane floor carries a resting sphere's weight; a finite rectangle supports what is
// above it and nothing beside it, pushing along the edge-to-centre direction at its edges; a
// wall moved at a prescribed velocity pushes spheres, and World::wall(w).force is the force the
// bodies exert on the wall (the opposite of the force on the bodies).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/world.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

constexpr double kRadius = 0.005;  // [m]
constexpr double kDensity = 2650.0;
constexpr double kKn = 1.0e6;  // [N/m]
constexpr double kG = 9.81;

double SphereMass(double r = kRadius) {
  return kDensity * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

ContactProperties Contact(double damping_ratio) {
  ContactProperties c;
  c.normal_stiffness = kKn;
  c.shear_stiffness = 0.5 * kKn;
  c.friction = 0.5;
  c.damping_input = DampingInput::kCriticalRatio;
  c.normal_damping = damping_ratio;
  c.shear_damping = damping_ratio;
  return c;
}

Domain OpenBox() {
  Domain d;
  d.lower = {-0.1, -0.1, -0.2};
  d.upper = {0.1, 0.1, 0.1};
  return d;
}

WorldOptions Options(double local_damping, double gravity = kG) {
  WorldOptions o;
  o.local_damping = local_damping;
  o.gravity = {0.0, 0.0, -gravity};
  o.threads = 1;
  return o;
}

BodyId AddBall(World& world, const Vec3& position, const Vec3& velocity = {}) {
  SphereSpec s;
  s.position = position;
  s.velocity = velocity;
  s.radius = kRadius;
  return world.AddSphere(s);
}

WallSpec Plane(const Vec3& point, const Vec3& normal, double damping_ratio) {
  WallSpec w;
  w.name = "plane";
  w.shape = WallShape::kPlane;
  w.point = point;
  w.normal = normal;
  w.contact = Contact(damping_ratio);
  return w;
}

// Rectangle in the plane z = 0, centred on the origin, 40 mm × 40 mm.
constexpr double kHalf = 0.02;
WallSpec Rectangle(double damping_ratio) {
  WallSpec w;
  w.name = "plate";
  w.shape = WallShape::kRectangle;
  w.point = {0.0, 0.0, 0.0};
  w.axis_u = {1.0, 0.0, 0.0};
  w.axis_v = {0.0, 1.0, 0.0};
  w.half_u = kHalf;
  w.half_v = kHalf;
  w.contact = Contact(damping_ratio);
  return w;
}

struct Damping {
  const char* name;
  double local;        // WorldOptions::local_damping
  double contact;      // critical-damping ratio of the wall contact
};

class RestingOnFloor : public ::testing::TestWithParam<Damping> {};

TEST_P(RestingOnFloor, FloorCarriesTheWeight) {
  const Damping d = GetParam();
  World world(Options(d.local), OpenBox());
  Material m = test::PlainMaterial();
  m.contact = Contact(d.contact);
  world.AddMaterial(m);
  const WallId floor = world.AddWall(Plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, d.contact));
  const BodyId ball = AddBall(world, {0.01, -0.02, kRadius + 0.0002});  // dropped from 0.2 mm
  ASSERT_TRUE(world.Run(4000).ok());  // 27 ms, some 200 damping times of the contact

  const double weight = SphereMass() * kG;
  const Vec3 f = world.wall(floor).force;
  // The ball pushes the floor down with its weight.
  EXPECT_NEAR(f.z / -weight, 1.0, 1e-3) << "floor force " << f.z << " N, weight " << weight;
  EXPECT_NEAR(f.x, 0.0, 1e-9 * weight);
  EXPECT_NEAR(f.y, 0.0, 1e-9 * weight);
  const std::size_t i = world.IndexOf(ball);
  EXPECT_LT(Norm(world.bodies().velocity[i]), 1e-6) << "not at rest";
  // Static overlap m·g/kn = 1.36e-8 m.
  const double overlap = kRadius - world.bodies().position[i].z;
  EXPECT_NEAR(overlap / (weight / kKn), 1.0, 1e-3);
  EXPECT_NEAR(world.bodies().position[i].x, 0.01, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Damping, RestingOnFloor,
    ::testing::Values(Damping{"LocalDamping", 0.7, 0.0}, Damping{"ContactDashpot", 0.0, 0.3},
                      Damping{"Both", 0.7, 0.3}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Walls, RectangleSupportsAboveNotBeside) {
  World world(Options(0.0), OpenBox());
  world.AddMaterial(test::PlainMaterial());
  const WallId plate = world.AddWall(Rectangle(0.3));
  // Above the interior, and beside the +x edge: 1.2 r out, so it never reaches the edge.
  const BodyId above = AddBall(world, {0.005, -0.003, kRadius + 0.0002});
  const BodyId beside = AddBall(world, {kHalf + 1.2 * kRadius, 0.0, kRadius + 0.0002});
  world.Prepare();
  const int steps = 9000;
  ASSERT_TRUE(world.Run(steps).ok());
  const double t = steps * world.time_step();
  const Bodies& b = world.bodies();

  const std::size_t a = world.IndexOf(above);
  EXPECT_NEAR(b.position[a].z, kRadius - SphereMass() * kG / kKn, 1e-9) << "not resting on it";
  EXPECT_LT(Norm(b.velocity[a]), 1e-6);

  const std::size_t s = world.IndexOf(beside);
  EXPECT_LT(b.position[s].z, -kRadius) << "should have fallen past the plate";
  // In free fall the whole time: no contact, not even a graze.
  EXPECT_NEAR(b.velocity[s].z / (-kG * t), 1.0, 1e-9);
  EXPECT_EQ(b.velocity[s].x, 0.0);
  // The plate carries one weight, the resting ball's.
  EXPECT_NEAR(world.wall(plate).force.z / (-SphereMass() * kG), 1.0, 1e-3);
}

// One sphere, no gravity, overlapping the plate: the force after Prepare() is the contact force.
struct Placement {
  const char* name;
  Vec3 centre;
  Vec3 closest;  // the plate's closest point to the centre
};

class RectangleContact : public ::testing::TestWithParam<Placement> {};

TEST_P(RectangleContact, ForceAlongClosestPointToCentre) {
  const Placement p = GetParam();
  World world(Options(0.0, 0.0), OpenBox());
  world.AddMaterial(test::PlainMaterial());
  const WallId plate = world.AddWall(Rectangle(0.0));
  AddBall(world, p.centre);
  world.Prepare();

  const Vec3 to_centre = p.centre - p.closest;
  const double distance = Norm(to_centre);
  ASSERT_LT(distance, kRadius);
  const Vec3 expected = (kKn * (kRadius - distance) / distance) * to_centre;
  const Vec3 f = world.bodies().force[0];
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(f[a], expected[a], 1e-9 * Norm(expected)) << "axis " << a;
  }
  // Along the closest-point direction, hence through the centre: no torque.
  EXPECT_LT(Norm(Cross(f, to_centre)), 1e-12 * Norm(f) * distance);
  EXPECT_LT(Norm(world.bodies().torque[0]), 1e-12 * Norm(f) * kRadius);
  // The plate feels the opposite force.
  EXPECT_EQ(world.wall(plate).force, -f);
}

INSTANTIATE_TEST_SUITE_P(
    Places, RectangleContact,
    ::testing::Values(
        // Above the interior: straight up.
        Placement{"AboveInterior", {0.004, 0.007, 0.003}, {0.004, 0.007, 0.0}},
        // Below the interior (the rectangle is two-sided): straight down.
        Placement{"BelowInterior", {-0.01, 0.0, -0.004}, {-0.01, 0.0, 0.0}},
        // Beyond the +x edge, above the plane: along (a, 0, b) from the edge.
        Placement{"PastEdgeAbove", {kHalf + 0.003, 0.005, 0.002}, {kHalf, 0.005, 0.0}},
        // Beyond the -y edge, in the plane: sideways.
        Placement{"PastEdgeInPlane", {0.001, -kHalf - 0.003, 0.0}, {0.001, -kHalf, 0.0}},
        // Beyond the (+x, +y) corner.
        Placement{"PastCorner", {kHalf + 0.002, kHalf + 0.0015, 0.002}, {kHalf, kHalf, 0.0}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Walls, MovingWallPushesSphereAndFeelsTheReaction) {
  // A floor moving up at 0.05 m/s hits a ball at rest 0.2 mm above it. Elastic contact, no
  // gravity: the ball leaves at twice the wall's speed.
  World world(Options(0.0, 0.0), OpenBox());
  world.AddMaterial(test::PlainMaterial());
  const WallId piston = world.AddWall(Plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.0));
  const BodyId ball = AddBall(world, {0.0, 0.0, kRadius + 0.0002});
  const double v_wall = 0.05;
  world.SetWallVelocity(piston, {0.0, 0.0, v_wall});
  world.Prepare();
  EXPECT_EQ(world.wall(piston).force, Vec3{});

  int contact_steps = 0;
  double peak = 0.0;
  for (int k = 0; k < 900; ++k) {
    ASSERT_TRUE(world.Step().ok());
    const Vec3 on_wall = world.wall(piston).force;
    const Vec3 on_ball = world.bodies().force[world.IndexOf(ball)];
    // No gravity, no other body: the wall's force is exactly the reaction to the ball's.
    ASSERT_EQ(on_wall, -on_ball) << "step " << world.step_count();
    if (on_wall.z != 0.0) {
      ++contact_steps;
      EXPECT_LT(on_wall.z, 0.0) << "the ball pushes the piston back (down)";
      peak = std::max(peak, -on_wall.z);
    }
  }
  // Contact lasts about pi·sqrt(m/kn) = 0.117 ms.
  const double duration = std::numbers::pi * std::sqrt(SphereMass() / kKn);
  EXPECT_NEAR(contact_steps * world.time_step() / duration, 1.0, 0.1);
  // Peak force kn·(v_rel·sqrt(m/kn)) = v_rel·sqrt(m·kn).
  EXPECT_NEAR(peak / (v_wall * std::sqrt(SphereMass() * kKn)), 1.0, 0.02);
  const Vec3 v = world.bodies().velocity[world.IndexOf(ball)];
  EXPECT_NEAR(v.z / (2.0 * v_wall), 1.0, 0.01);
  EXPECT_NEAR(world.wall(piston).displacement.z, v_wall * 900 * world.time_step(), 1e-12);
  EXPECT_EQ(world.wall(piston).force, Vec3{}) << "contact should have ended";
}

TEST(Walls, PistonCompressesSphereQuasiStatically) {
  // A ball between a fixed floor and a lid moving down at 1 cm/s; local damping keeps it
  // quasi-static. The lid's reported force is its spring force kn·overlap, upwards (the ball
  // pushes the lid up), the floor's the same downwards, and with two springs in series each
  // overlap is half the lid's travel.
  World world(Options(0.7, 0.0), OpenBox());
  world.AddMaterial(test::PlainMaterial());
  const WallId floor = world.AddWall(Plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.0));
  const WallId lid = world.AddWall(Plane({0.0, 0.0, 2.0 * kRadius}, {0.0, 0.0, -1.0}, 0.0));
  AddBall(world, {0.0, 0.0, kRadius});
  world.SetWallVelocity(lid, {0.0, 0.0, -0.01});
  ASSERT_TRUE(world.Run(3000).ok());

  const double travel = -world.wall(lid).displacement.z;
  EXPECT_NEAR(travel, 0.01 * 3000 * world.time_step(), 1e-12);
  const double z = world.bodies().position[0].z;
  const double top_overlap = kRadius - (2.0 * kRadius - travel - z);
  const Vec3 on_lid = world.wall(lid).force;
  const Vec3 on_floor = world.wall(floor).force;
  EXPECT_NEAR(on_lid.z, kKn * top_overlap, 1e-9 * kKn * top_overlap);
  EXPECT_GT(on_lid.z, 0.0);
  EXPECT_LT(on_floor.z, 0.0);
  EXPECT_NEAR(-on_floor.z / on_lid.z, 1.0, 0.02);
  EXPECT_NEAR(on_lid.z / (0.5 * kKn * travel), 1.0, 0.02);
  EXPECT_NEAR(z, kRadius - 0.5 * travel, 0.02 * travel);
}

}  // namespace
}  // namespace interlock
