// Changing a world between runs: per-body inertia scaling, adding bodies without losing the
// contact history, run-wide settings changed mid-run, and material pairs made inert.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/error.h"
#include "engine/world.h"

namespace interlock {
namespace {

World Empty(double gravity = -9.81) {
  WorldOptions o;
  o.threads = 1;
  o.gravity = {0.0, 0.0, gravity};
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {1.0, 1.0, 1.0};
  World w(o, d);
  Material m;
  m.contact.normal_stiffness = 1e5;
  m.contact.shear_stiffness = 5e4;
  m.contact.friction = 0.5;
  w.AddMaterial(m);
  return w;
}

// One 10 mm sphere in the middle of the empty world, prepared.
World OneSphere(double inertia_scale = 1.0) {
  World w = Empty();
  SphereSpec a;
  a.position = {0.5, 0.5, 0.5};
  a.radius = 0.01;
  a.inertia_scale = inertia_scale;
  w.AddSphere(a);
  w.Prepare();
  return w;
}

TEST(WorldEdit, InertiaScaleSlowsAFallButKeepsTheWeight) {
  World w = Empty();
  SphereSpec a;
  a.position = {0.3, 0.5, 0.5};
  a.radius = 0.01;
  w.AddSphere(a);
  SphereSpec b = a;
  b.position = {0.7, 0.5, 0.5};
  b.inertia_scale = 4.0;
  w.AddSphere(b);
  w.Run(1000);
  const double t = w.time();
  const double fall_a = 0.5 - w.bodies().position[w.IndexOf(0)].z;
  const double fall_b = 0.5 - w.bodies().position[w.IndexOf(1)].z;
  EXPECT_NEAR(fall_a, 0.5 * 9.81 * t * t, 1e-9);
  // Weight m·g over inertial mass 4m: a quarter of the acceleration.
  EXPECT_NEAR(fall_b, 0.25 * fall_a, 1e-9);
  EXPECT_EQ(w.bodies().mass[w.IndexOf(1)], w.bodies().mass[w.IndexOf(0)]);
}

TEST(WorldEdit, InertiaScaleRaisesTheCriticalTimeStep) {
  const double plain = OneSphere().critical_time_step();
  EXPECT_NEAR(OneSphere(9.0).critical_time_step() / plain, 3.0, 1e-12);
}

TEST(WorldEdit, TimeStepSafetyChangesTheStepAtTheNextPrepare) {
  World w = OneSphere();
  const double critical = w.critical_time_step();
  EXPECT_NEAR(w.time_step() / critical, WorldOptions{}.time_step_safety, 1e-12);
  w.Run(10);
  w.SetTimeStepSafety(0.6);
  w.Run(10);  // Run() prepares the changed world
  EXPECT_EQ(w.critical_time_step(), critical);
  EXPECT_NEAR(w.time_step() / critical, 0.6, 1e-12);
  EXPECT_THROW(w.SetTimeStepSafety(0.0), InputError);
  EXPECT_THROW(w.SetTimeStepSafety(1.5), InputError);
  EXPECT_NEAR(w.time_step() / critical, 0.6, 1e-12);  // a refused value changes nothing
}

TEST(WorldEdit, BadInertiaScaleIsAnInputError) {
  World w = Empty();
  SphereSpec a;
  a.position = {0.5, 0.5, 0.5};
  a.inertia_scale = 0.0;
  w.AddSphere(a);
  EXPECT_THROW(w.Prepare(), InputError);
}

TEST(WorldEdit, AddingABodyKeepsTheShearHistoryOfExistingContacts) {
  // A sphere resting on a plane wall and pushed sideways builds a shear force; a sphere added
  // far away must not reset it (two identical worlds, one with the addition, stay identical).
  // The sphere is squeezed between a floor and a ceiling (no gravity), so that the two friction
  // forces' torques cancel and it cannot roll.
  auto make = [] {
    World w = Empty(0.0);
    WallSpec floor;
    floor.contact.normal_stiffness = 1e5;
    floor.contact.shear_stiffness = 5e4;
    floor.contact.friction = 0.5;
    floor.contact.normal_damping = 0.5;
    WallSpec ceiling = floor;
    ceiling.point = {0.0, 0.0, 0.02 - 2e-5};
    ceiling.normal = {0.0, 0.0, -1.0};
    w.AddWall(floor);
    w.AddWall(ceiling);
    SphereSpec s;
    s.radius = 0.01;
    s.mass = 0.1;
    s.position = {0.5, 0.5, 0.01 - 1e-5};  // 1e-5 m into each wall: 1 N on each
    w.AddSphere(s);
    // Pushed sideways by 0.1 N, below μ·N = 1 N: both contacts stick and their shear springs
    // stretch by about F / (2 ks) = 1e-6 m.
    w.SetAppliedForce(0, {0.1, 0.0, 0.0});
    return w;
  };
  World plain = make(), edited = make();
  plain.Run(500);
  edited.Run(500);
  SphereSpec far;
  far.position = {0.1, 0.1, 0.01 - 1e-5};  // between the walls too, far from the first
  far.radius = 0.01;
  far.mass = 0.1;  // the same critical time step as before
  edited.AddSphere(far);
  ASSERT_TRUE(plain.Run(500).ok());
  ASSERT_TRUE(edited.Run(500).ok());
  ASSERT_EQ(plain.time_step(), edited.time_step());
  const Vec3 p = plain.bodies().position[plain.IndexOf(0)];
  const Vec3 q = edited.bodies().position[edited.IndexOf(0)];
  EXPECT_GT(p.x - 0.5, 0.5e-6);  // the shear springs are stretched ...
  EXPECT_LT(p.x - 0.5, 4e-6);    // ... and hold (no slip)
  // A lost history would restart the spring at zero and shift the sphere by another F/ks.
  EXPECT_EQ(p.x, q.x);
  EXPECT_EQ(p.z, q.z);
}

TEST(WorldEdit, LocalDampingAndThreadsChangeBetweenRuns) {
  World w = Empty();
  SphereSpec a;
  a.position = {0.5, 0.5, 0.5};
  a.radius = 0.01;
  w.AddSphere(a);
  w.SetLocalDamping(0.5);
  w.Run(100);
  const double damped = w.bodies().velocity[0].z;
  World u = Empty();
  u.AddSphere(a);
  u.Run(100);
  // Local damping halves the unbalanced force of a falling sphere: about half the speed (the
  // first half step, from rest, has no velocity sign to damp against).
  EXPECT_NEAR(damped / u.bodies().velocity[0].z, 0.5, 0.02);
  EXPECT_THROW(w.SetLocalDamping(1.0), InputError);
  w.SetThreads(2);
  EXPECT_NO_THROW(w.Run(10));
  EXPECT_EQ(w.thread_count(), 2);
}

}  // namespace
}  // namespace interlock

namespace interlock {
namespace {

// A dumbbell clump (two overlapping pebbles) at rest in the middle of an empty box.
ClumpId AddDumbbell(World& w) {
  ClumpShapeSpec shape;
  shape.name = "dumbbell";
  shape.pebbles = {{{-0.01, 0.0, 0.0}, 0.012}, {{0.01, 0.0, 0.0}, 0.012}};
  ClumpSpec spec;
  spec.shape = w.AddClumpShape(shape);
  spec.position = {0.5, 0.5, 0.5};
  return w.AddClump(spec);
}

TEST(WorldEdit, AGuidedClumpIsNotPushedOffItsAxisByASideForce) {
  // The guide takes the locked components of the force before either half kick: holding the
  // velocity after the second kick alone let the first one move the clump by dt²·F/(2m) at every
  // step, and the drift added up over the run.
  World w = Empty();
  const ClumpId c = AddDumbbell(w);
  w.SetClumpFreeDofs(c, kClumpMoveZ);
  w.SetClumpAppliedForce(c, {40.0, -25.0, 0.0});
  const Vec3 start = w.clumps().position[c];
  ASSERT_TRUE(w.Run(2000).ok());
  const double t = w.time();
  EXPECT_EQ(w.clumps().position[c].x, start.x);
  EXPECT_EQ(w.clumps().position[c].y, start.y);
  EXPECT_NEAR(w.clumps().position[c].z, start.z - 0.5 * 9.81 * t * t, 1e-9);
}

TEST(WorldEdit, ADrivenClumpMovesAtItsHeldVelocityWhateverTheForcesAndKeepsItInSnapshots) {
  World w = Empty();
  const ClumpId c = AddDumbbell(w);
  const Vec3 drive{0.0, 0.02, 0.05};
  w.SetClumpFreeDofs(c, 0, drive);  // nothing free: driven
  w.SetClumpAppliedForce(c, {40.0, -25.0, 300.0});
  const Vec3 start = w.clumps().position[c];
  const Quat q0 = w.clumps().orientation[c];
  ASSERT_TRUE(w.Run(1500).ok());
  const std::string path = testing::TempDir() + "/driven.snap";
  w.SaveSnapshot(path);
  World restored = World::LoadSnapshot(path);
  ASSERT_TRUE(w.Run(1500).ok());
  ASSERT_TRUE(restored.Run(1500).ok());
  const double t = w.time();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(w.clumps().position[c][a], start[a] + drive[a] * t, 1e-12) << "axis " << a;
    EXPECT_EQ(w.clumps().velocity[c][a], drive[a]) << "axis " << a;
    EXPECT_EQ(restored.clumps().position[c][a], w.clumps().position[c][a]) << "axis " << a;
  }
  EXPECT_EQ(w.clumps().orientation[c].w, q0.w);
  EXPECT_EQ(w.clumps().orientation[c].x, q0.x);
  // The pebbles move with it.
  const std::size_t pebble = w.IndexOf(w.PebblesOf(c)[0]);
  EXPECT_EQ(w.bodies().velocity[pebble].z, drive.z);
  EXPECT_THROW(w.SetClumpFreeDofs(c, 0, {0.0, std::nan(""), 0.0}), InputError);
}

TEST(WorldEdit, AGuidedClumpMovesOnlyAlongItsFreeAxis) {
  World w = Empty();
  const ClumpId c = AddDumbbell(w);
  w.SetClumpVelocity(c, {1.0, 0.5, 0.0});
  w.SetClumpAngularVelocity(c, {0.0, 3.0, 1.0});
  w.SetClumpFreeDofs(c, kClumpMoveZ);
  const Vec3 start = w.clumps().position[c];  // the centre of mass (voxel-integrated)
  ASSERT_TRUE(w.Run(200).ok());
  const double t = w.time();
  EXPECT_NEAR(w.clumps().position[c].x, start.x, 1e-12);
  EXPECT_NEAR(w.clumps().position[c].y, start.y, 1e-12);
  EXPECT_NEAR(w.clumps().position[c].z, start.z - 0.5 * 9.81 * t * t, 1e-9);
  EXPECT_EQ(Norm(w.clumps().angular_velocity[c]), 0.0);
  EXPECT_THROW(w.SetClumpFreeDofs(c, 16), InputError);
}

// Two spheres of different materials sent at each other, head on, without gravity: one world
// with the pair inert, one without.
TEST(WorldEdit, InertMaterialPairsPassThroughEachOtherAndCanBeRestored) {
  auto collide = [](bool inert, const std::string& snapshot) {
    World w = Empty(0.0);
    Material other;
    other.name = "other";
    other.contact.normal_stiffness = 1e5;
    other.contact.shear_stiffness = 5e4;
    const MaterialId b_material = w.AddMaterial(other);
    SphereSpec a;
    a.position = {0.45, 0.5, 0.5};
    a.radius = 0.01;
    a.velocity = {0.1, 0.0, 0.0};
    w.AddSphere(a);
    SphereSpec b = a;
    b.position = {0.55, 0.5, 0.5};
    b.velocity = {-0.1, 0.0, 0.0};
    b.material = b_material;
    w.AddSphere(b);
    if (inert) w.SetPairInteraction(0, b_material, false);
    if (!snapshot.empty()) {
      w.SaveSnapshot(snapshot);
      w = World::LoadSnapshot(snapshot);
    }
    while (w.time() < 1.0) {  // they meet after 0.4 s
      if (!w.Run(100).ok()) ADD_FAILURE() << "run failed";
    }
    return w.bodies().velocity[w.IndexOf(0)].x;
  };
  EXPECT_LT(collide(false, ""), 0.0);  // bounced back
  EXPECT_DOUBLE_EQ(collide(true, ""), 0.1);  // passed through, untouched
  const std::string path = ::testing::TempDir() + "inert_pairs.snap";
  EXPECT_DOUBLE_EQ(collide(true, path), 0.1);  // the setting survives a snapshot
  std::remove(path.c_str());

  // Restored: the pair touches again.
  World w = Empty(0.0);
  const MaterialId second = w.AddMaterial(Material{});
  w.SetPairInteraction(0, second, false);
  w.SetPairInteraction(second, 0, true);
  SphereSpec a;
  a.position = {0.5, 0.5, 0.5};
  a.radius = 0.01;
  w.AddSphere(a);
  SphereSpec b = a;
  b.position = {0.515, 0.5, 0.5};
  b.material = second;
  w.AddSphere(b);
  ASSERT_TRUE(w.Step().ok());
  EXPECT_GT(w.ContactCount(), 0u);
}

}  // namespace
}  // namespace interlock
