// The clump passes turn clumps two at a time (engine/free_rotation.h, world_clumps.cc): a clump
// must follow the same bits whether it is alone (the one-at-a-time path), in a pair's first or
// second lane, or beside a partner at rest (whose lane is skipped), through Run's fused steps and
// single Step calls.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "engine/world.h"

namespace interlock {
namespace {

struct Tumbler {
  Vec3 position, velocity, angular_velocity;
};

// An asymmetric L clump (three distinct principal moments) for each tumbler, apart, drifting in
// weak gravity, with local damping on (the integrate pass's damping acts on the clumps).
World MakeWorld(const std::vector<Tumbler>& tumblers, int threads) {
  WorldOptions wo;
  wo.gravity = {0.0, 0.0, -0.5};
  wo.time_step = 1e-4;
  wo.threads = threads;
  wo.local_damping = 0.1;
  World world(wo, Domain{{-0.7, -0.7, -0.7}, {0.7, 0.7, 0.7}, {false, false, false}});
  Material m;
  m.name = "rock";
  m.contact.normal_stiffness = 1.0;  // no contacts happen; keeps the step limit out of the way
  m.contact.shear_stiffness = 1.0;
  const MaterialId mat = world.AddMaterial(m);
  ClumpShapeSpec s;
  s.name = "L";
  s.pebbles = {{{0, 0, 0}, 0.01}, {{0.015, 0, 0}, 0.01}, {{0, 0.025, 0}, 0.015}};
  const ClumpShapeId shape = world.AddClumpShape(s);
  for (const Tumbler& t : tumblers) {
    ClumpSpec c;
    c.shape = shape;
    c.material = mat;
    c.position = t.position;
    c.velocity = t.velocity;
    c.angular_velocity = t.angular_velocity;
    world.AddClump(c);
  }
  world.Prepare();
  return world;
}

bool SameBits(const Quat& a, const Quat& b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Runs the world through fused runs and single steps; returns clump `k`'s orientation,
// angular momentum and position after each stretch.
struct Trace {
  std::vector<Quat> orientation;
  std::vector<Vec3> momentum, position;
};
Trace Follow(World& world, ClumpId k) {
  Trace t;
  for (int stretch = 0; stretch < 12; ++stretch) {
    if (stretch % 3 == 2) {
      for (int s = 0; s < 5; ++s) EXPECT_TRUE(world.Step().ok());
    } else {
      EXPECT_TRUE(world.Run(400).ok());
    }
    t.orientation.push_back(world.clumps().orientation[k]);
    t.momentum.push_back(world.clumps().angular_momentum[k]);
    t.position.push_back(world.clumps().position[k]);
  }
  return t;
}

void ExpectSameTrace(const Trace& a, const Trace& b, const std::string& what) {
  ASSERT_EQ(a.orientation.size(), b.orientation.size());
  for (std::size_t i = 0; i < a.orientation.size(); ++i) {
    EXPECT_TRUE(SameBits(a.orientation[i], b.orientation[i])) << what << ", stretch " << i;
    EXPECT_TRUE(SameBits(a.momentum[i], b.momentum[i])) << what << ", stretch " << i;
    EXPECT_TRUE(SameBits(a.position[i], b.position[i])) << what << ", stretch " << i;
  }
}

TEST(ClumpLanes, AClumpFollowsTheSameBitsAloneInEitherLaneAndBesideARestingPartner) {
  const Tumbler spinning{{0.0, 0.0, 0.0}, {0.1, 0.0, 0.2}, {3.0, 20.0, 1.0}};
  const Tumbler other{{0.3, 0.3, 0.0}, {0.0, -0.1, 0.0}, {-7.0, 2.0, 11.0}};
  const Tumbler resting{{-0.3, 0.3, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  World alone = MakeWorld({spinning}, 1);
  const Trace reference = Follow(alone, 0);
  // The spin really turns the body: its orientation changed.
  EXPECT_FALSE(SameBits(reference.orientation.front(), reference.orientation.back()));
  for (int threads : {1, 2}) {
    World first = MakeWorld({spinning, other}, threads);
    ExpectSameTrace(Follow(first, 0), reference, "lane 0, threads " + std::to_string(threads));
    World second = MakeWorld({other, spinning}, threads);
    ExpectSameTrace(Follow(second, 1), reference, "lane 1, threads " + std::to_string(threads));
    World beside = MakeWorld({resting, spinning, other}, threads);
    ExpectSameTrace(Follow(beside, 1), reference,
                    "beside a partner at rest, threads " + std::to_string(threads));
  }
  // 21 clumps (past the passes' threshold for threads), the spinning one among them.
  std::vector<Tumbler> many;
  for (int i = 0; i < 21; ++i) {
    Tumbler t = i % 2 ? other : resting;
    t.position = {-0.5 + 0.15 * (i % 7), -0.45 + 0.15 * (i / 7), 0.3};
    many.push_back(t);
  }
  many[13] = spinning;
  for (int threads : {1, 2}) {
    World crowd = MakeWorld(many, threads);
    ExpectSameTrace(Follow(crowd, 13), reference, "in a crowd, threads " + std::to_string(threads));
  }
}

}  // namespace
}  // namespace interlock
