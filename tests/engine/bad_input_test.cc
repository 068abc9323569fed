// Bad input: every value that breaks a rule is refused by World::Prepare() (and so by the first
// Step()) with an InputError whose what() names the field and shows the offending value, before
// any step is taken.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "engine/error.h"
#include "engine/format.h"
#include "engine/world.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

// A valid scene to break: four spheres (ids 0..3) in an open 1 m box above a floor.
struct Scene {
  WorldOptions options;
  Domain domain;
  Material material = test::PlainMaterial();
  std::vector<SphereSpec> spheres;
  std::vector<WallSpec> walls;

  Scene() {
    for (int i = 0; i < 4; ++i) {
      SphereSpec s;
      s.position = {0.1 + 0.2 * i, 0.5, 0.5};
      s.radius = 0.01;
      spheres.push_back(s);
    }
    WallSpec floor;
    floor.name = "floor";
    walls.push_back(floor);
  }

  World Build() const {
    World world(options, domain);
    world.AddMaterial(material);
    for (const WallSpec& w : walls) world.AddWall(w);
    for (const SphereSpec& s : spheres) world.AddSphere(s);
    return world;
  }
};

// Prepare() must throw InputError whose what() contains every fragment; Step() too.
void ExpectInputError(const Scene& scene, const std::vector<std::string>& fragments) {
  World world = scene.Build();
  try {
    world.Prepare();
    ADD_FAILURE() << "Prepare() accepted the scene";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& f : fragments) {
      EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' missing from: " << what;
    }
    EXPECT_FALSE(e.where().empty());
    EXPECT_FALSE(e.value().empty());
    EXPECT_FALSE(e.rule().empty());
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
  }
  EXPECT_EQ(world.step_count(), 0);
  World again = scene.Build();
  EXPECT_THROW(again.Step(), InputError);
  EXPECT_EQ(again.step_count(), 0);
}

TEST(BadInput, ValidSceneIsAccepted) {
  // The base scene itself must pass, or every test below would pass for the wrong reason.
  World world = Scene().Build();
  EXPECT_NO_THROW(world.Prepare());
  EXPECT_TRUE(world.Step().ok());
}

TEST(BadInput, NegativeRadius) {
  Scene s;
  s.spheres[3].radius = -0.003;
  ExpectInputError(s, {"body 3 radius", "-0.003", "positive"});
}

TEST(BadInput, ZeroRadius) {
  Scene s;
  s.spheres[2].radius = 0.0;
  ExpectInputError(s, {"body 2 radius", "= 0", "positive"});
}

TEST(BadInput, NaNRadius) {
  Scene s;
  s.spheres[1].radius = std::numeric_limits<double>::quiet_NaN();
  ExpectInputError(s, {"body 1 radius", "nan"});
}

TEST(BadInput, NegativeMass) {
  Scene s;
  s.spheres[3].mass = -2.5;
  ExpectInputError(s, {"body 3 mass", "-2.5", "positive"});
}

TEST(BadInput, NegativeDensity) {
  Scene s;
  s.material.density = -2650.0;
  ExpectInputError(s, {"material 'grain' density", "-2650"});
}

TEST(BadInput, ZeroNormalStiffness) {
  Scene s;
  s.material.contact.normal_stiffness = 0.0;
  ExpectInputError(s, {"material 'grain' normal_stiffness", "= 0", "positive"});
}

TEST(BadInput, NegativeShearStiffness) {
  Scene s;
  s.material.contact.shear_stiffness = -5e5;
  ExpectInputError(s, {"shear_stiffness", "-500000"});
}

TEST(BadInput, NegativeRollingFriction) {
  Scene s;
  s.material.contact.rolling_friction = -0.1;
  ExpectInputError(s, {"material 'grain' rolling_friction", "-0.1", "zero or positive"});
}

TEST(BadInput, ZeroRollingStiffnessRatio) {
  Scene s;
  s.walls[0].contact.rolling_stiffness_ratio = 0.0;
  ExpectInputError(s, {"wall 0 'floor' rolling_stiffness_ratio", "= 0", "positive"});
}

TEST(BadInput, ZeroWallStiffness) {
  Scene s;
  s.walls[0].contact.normal_stiffness = 0.0;
  ExpectInputError(s, {"wall 0 'floor' normal_stiffness", "= 0"});
}

TEST(BadInput, NegativeTimeStep) {
  Scene s;
  s.options.time_step = -1e-5;
  ExpectInputError(s, {"options.time_step", "-1e-05"});
}

TEST(BadInput, NaNTimeStep) {
  Scene s;
  s.options.time_step = std::numeric_limits<double>::quiet_NaN();
  ExpectInputError(s, {"options.time_step", "nan"});
}

TEST(BadInput, TimeStepAboveCritical) {
  Scene s;
  World automatic = s.Build();
  automatic.Prepare();
  const double critical = automatic.critical_time_step();
  ASSERT_GT(critical, 0.0);
  ASSERT_TRUE(std::isfinite(critical));
  // sqrt(m/k) of the 10 mm sphere against kn = 1e6, or the rotational sqrt(I/(ks r²)).
  const double m = 2650.0 * 4.0 / 3.0 * std::numbers::pi * 1e-6;
  EXPECT_NEAR(critical, std::min(std::sqrt(m / 1e6), std::sqrt(0.4 * m / 5e5)), 1e-12);
  EXPECT_NEAR(automatic.time_step(), 0.2 * critical, 1e-18);

  s.options.time_step = 1.5 * critical;
  ExpectInputError(s, {"options.time_step", FormatNumber(1.5 * critical), "critical",
                       FormatNumber(critical)});

  // At the critical step exactly, accepted.
  s.options.time_step = critical;
  World at_limit = s.Build();
  EXPECT_NO_THROW(at_limit.Prepare());
}

TEST(BadInput, SphereOutsideOpenDomain) {
  Scene s;
  s.spheres[2].position.z = 1.2;
  ExpectInputError(s, {"body 2 position[2]", "1.2", "outside"});
  Scene below;
  below.spheres[0].position.x = -0.25;
  ExpectInputError(below, {"body 0 position[0]", "-0.25"});
}

TEST(BadInput, SphereOutsidePeriodicAxisIsWrappedNotRefused) {
  Scene s;
  s.domain.periodic = {true, false, false};
  s.spheres[2].position.x = 1.3;
  World world = s.Build();
  ASSERT_NO_THROW(world.Prepare());
  EXPECT_NEAR(world.bodies().position[world.IndexOf(2)].x, 0.3, 1e-12);
}

TEST(BadInput, PeriodicLengthBelowTwoLargestDiameters) {
  Scene s;
  s.domain.periodic = {false, true, false};
  s.domain.upper.y = 0.039;  // 4 r = 0.04
  for (SphereSpec& sp : s.spheres) sp.position.y = 0.02;
  ExpectInputError(s, {"domain length[1]", "0.039", "two largest diameters", "0.04"});
  // Exactly two diameters: accepted.
  s.domain.upper.y = 0.04;
  World world = s.Build();
  EXPECT_NO_THROW(world.Prepare());
}

TEST(BadInput, PeriodicLengthCheckUsesTheLargestSphere) {
  Scene s;
  s.domain.periodic = {true, true, false};
  s.domain.upper = {0.2, 0.2, 1.0};
  for (SphereSpec& sp : s.spheres) sp.position = {0.1, 0.1, sp.position.x};
  s.spheres[1].radius = 0.0625;  // 4 r = 0.25 > 0.2
  ExpectInputError(s, {"domain length[0] = 0.2", "(0.25 m)"});
}

TEST(BadInput, UnknownMaterialId) {
  Scene s;
  s.spheres[1].material = 3;
  ExpectInputError(s, {"body 1 material", "3", "unknown material"});
}

TEST(BadInput, CriticalDampingRatioOfOne) {
  Scene s;
  s.material.contact.damping_input = DampingInput::kCriticalRatio;
  s.material.contact.normal_damping = 1.0;
  ExpectInputError(s, {"material 'grain' normal_damping", "= 1", "below 1"});
}

TEST(BadInput, CriticalShearDampingRatioAboveOne) {
  Scene s;
  s.material.contact.shear_damping = 1.5;
  ExpectInputError(s, {"shear_damping", "1.5", "below 1"});
}

TEST(BadInput, AbsoluteDampingAboveOneIsFine) {
  // The ratio rule does not apply to absolute coefficients [N·s/m].
  Scene s;
  s.material.contact.damping_input = DampingInput::kAbsolute;
  s.material.contact.normal_damping = 11.35;
  World world = s.Build();
  EXPECT_NO_THROW(world.Prepare());
}

TEST(BadInput, PairPropertiesAreValidated) {
  Scene s;
  World world = s.Build();
  Material other = test::PlainMaterial("stone");
  const MaterialId stone = world.AddMaterial(other);
  ContactProperties bad;
  bad.normal_damping = 1.2;
  world.SetPairProperties(0, stone, bad);
  try {
    world.Prepare();
    ADD_FAILURE() << "accepted a pair with damping ratio 1.2";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pair ('grain', 'stone')"), std::string::npos) << what;
    EXPECT_NE(what.find("1.2"), std::string::npos) << what;
  }
}

TEST(BadInput, WallNormalNotUnit) {
  Scene s;
  s.walls[0].normal = {0.0, 0.0, 2.0};
  ExpectInputError(s, {"wall 0 'floor' normal", "(0, 0, 2)", "unit"});
}

TEST(BadInput, WallNormalZero) {
  Scene s;
  s.walls[0].normal = {0.0, 0.0, 0.0};
  ExpectInputError(s, {"wall 0 'floor' normal", "(0, 0, 0)"});
}

TEST(BadInput, RectangleAxesNotOrthogonal) {
  Scene s;
  s.walls[0].shape = WallShape::kRectangle;
  s.walls[0].axis_v = {std::sqrt(0.5), std::sqrt(0.5), 0.0};
  ExpectInputError(s, {"wall 0 'floor' axis_v", "orthogonal"});
}

TEST(BadInput, RectangleAxisNotUnit) {
  Scene s;
  s.walls[0].shape = WallShape::kRectangle;
  s.walls[0].axis_u = {0.5, 0.0, 0.0};
  ExpectInputError(s, {"wall 0 'floor' axis_u", "(0.5, 0, 0)", "unit"});
}

TEST(BadInput, RectangleWithoutExtent) {
  Scene s;
  s.walls[0].shape = WallShape::kRectangle;
  s.walls[0].half_v = -0.1;
  ExpectInputError(s, {"half_v", "-0.1"});
}

TEST(BadInput, LocalDampingOfOne) {
  Scene s;
  s.options.local_damping = 1.0;
  ExpectInputError(s, {"options.local_damping", "= 1"});
}

TEST(BadInput, ErrorComesBeforeAnyStepAndStateIsUntouched) {
  Scene s;
  s.spheres[3].radius = -1.0;
  World world = s.Build();
  const Vec3 before = world.bodies().position[3];
  EXPECT_THROW(world.Run(10), InputError);
  EXPECT_EQ(world.step_count(), 0);
  EXPECT_EQ(world.time(), 0.0);
  EXPECT_EQ(world.bodies().position[3], before);
}

// SphereSpec's mass 0 means "from the material density", resolved in Prepare(): a sphere added
// before its material still gets its mass (it once kept mass 0 and Prepare() blamed the user).
TEST(BadInput, SphereAddedBeforeItsMaterialGetsItsMass) {
  World world(WorldOptions{}, Domain{});
  SphereSpec sphere;
  sphere.position = {0.5, 0.5, 0.5};
  sphere.radius = 0.01;
  world.AddSphere(sphere);
  world.AddMaterial(test::PlainMaterial());
  EXPECT_NO_THROW(world.Prepare());
  EXPECT_NEAR(world.bodies().mass[0], 2650.0 * 4.0 / 3.0 * std::numbers::pi * 1e-6, 1e-12);
}

}  // namespace
}  // namespace interlock
