// The contact stage runs the linear law two contacts at a time (engine/world_contacts.cc), and
// one at a time where a contact kind has rolling resistance. The two paths must give the same
// dynamics bit for bit: a bed run with an extra, unused material that has rolling resistance
// (which switches the whole stage to the one-at-a-time path, while no contact of the bed has
// any) ends in the same state as the same bed without it.
#include <gtest/gtest.h>

#include "engine/world.h"
#include "engine/scenes/pour_periodic.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

World Bed(int threads, bool with_rolling_material) {
  World world = test::DenseBed(threads);
  if (with_rolling_material) {
    Material unused = world.model().materials.at(0);  // the bed's, so that pairs mix cleanly
    unused.name = "unused, with rolling resistance";
    unused.contact.rolling_friction = 0.2;
    world.AddMaterial(unused);
  }
  return world;
}

void ExpectSameDynamics(int threads, int steps) {
  World lanes = Bed(threads, false);
  World one_at_a_time = Bed(threads, true);
  ASSERT_EQ(lanes.time_step(), one_at_a_time.time_step());
  ASSERT_TRUE(lanes.Run(steps).ok());
  ASSERT_TRUE(one_at_a_time.Run(steps).ok());
  EXPECT_GT(lanes.CoordinationNumber(), 1.0) << "the bed should be in contact";
  EXPECT_EQ(test::HashState(lanes), test::HashState(one_at_a_time));
  // A check that the comparison can fail: one more step changes the state.
  ASSERT_TRUE(one_at_a_time.Run(1).ok());
  EXPECT_NE(test::HashState(lanes), test::HashState(one_at_a_time));
}

TEST(ContactLanes, TwoLaneAndOneAtATimeStagesGiveTheSameBits) { ExpectSameDynamics(1, 3000); }

TEST(ContactLanes, SameBitsOnTwoThreads) { ExpectSameDynamics(2, 3000); }

}  // namespace
}  // namespace interlock
