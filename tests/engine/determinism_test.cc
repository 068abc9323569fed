// Determinism: a scene run twice with the same thread count ends in the same state bit for bit
// (the parallel scheme sums per-thread buffers in a fixed order); a different thread count or
// body order changes the summation order, so the runs drift apart at round-off level and then
// chaotically, but must stay physically alike.
//
// The 2-thread runs are kept short: on a machine whose cores are busy with other work, every
// OpenMP region of a step can wait for a time slice.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "engine/world.h"
#include "engine/scenes/pour_periodic.h"
#include "engine/scenes/settle_demo.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

using test::HashState;
using test::MeanHeight;

// The benchmark scene: a jittered lattice falling onto the floor.
World FallingLattice(int threads, bool spatial_sort = true) {
  PourSceneOptions o;
  o.world.threads = threads;
  o.world.spatial_sort = spatial_sort;
  return MakePourScene(JitteredLattice(2, 17), {}, o);  // 512 spheres
}

using test::DenseBed;

// Largest distance between the two worlds' positions of the same body.
double MaxSeparation(const World& a, const World& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.bodies().size(); ++i) {
    const std::size_t j = b.IndexOf(a.bodies().id[i]);
    const Vec3 d = a.domain().MinimumImage(b.bodies().position[j] - a.bodies().position[i]);
    worst = std::max(worst, Norm(d));
  }
  return worst;
}

// Physical agreement of two runs of one scene: mean centre height within 0.1%, kinetic energy
// within 3%, coordination number within 0.3 (about 20% of its value here: contacts flicker in a
// bed that is still moving). Observed spread over seeds: 7e-5, 0.6% and 0.16.
void ExpectPhysicallyAlike(const World& a, const World& b) {
  ASSERT_EQ(a.bodies().size(), b.bodies().size());
  EXPECT_EQ(a.step_count(), b.step_count());
  const double za = MeanHeight(a), zb = MeanHeight(b);
  EXPECT_NEAR(zb / za, 1.0, 1e-3) << "mean heights " << za << " and " << zb << " m";
  const double ka = a.Energy().Kinetic(), kb = b.Energy().Kinetic();
  EXPECT_GT(ka, 0.0);
  EXPECT_NEAR(kb / ka, 1.0, 0.03) << "kinetic energies " << ka << " and " << kb << " J";
  EXPECT_NEAR(a.CoordinationNumber(), b.CoordinationNumber(), 0.3);
  EXPECT_GT(a.CoordinationNumber(), 0.3) << "the bed should be in contact";
}

TEST(Determinism, SameSceneSameThreadCountIsBitwiseIdentical) {
  World a = FallingLattice(1), b = FallingLattice(1);
  for (int block = 0; block < 5; ++block) {
    ASSERT_TRUE(a.Run(1200).ok());
    ASSERT_TRUE(b.Run(1200).ok());
    ASSERT_EQ(HashState(a), HashState(b)) << "diverged by step " << a.step_count();
  }
  EXPECT_GT(a.ContactCount(), 50u);
}

// The state digest (Bodies::Digest: ids, positions, velocities, angular velocities) of the
// falling lattice after 6000 steps on one thread, pinned as a value: two runs agreeing with each
// other (above) cannot show that a change moved the physics, this does. Measured with the CI
// build (Release, -ffp-contract=off, no -march=native: INTERLOCK_NATIVE off) on x86-64 with
// GCC 12; another compiler or instruction set may round differently.
//
// When a change is meant to move the numbers (a new contact law term, another integration
// order, a changed scene), this test fails: check the physics by the validation tests and
// `interlock bench pour` first, then put the new value here and say in the commit why it moved.
// A change that is not meant to move them (a refactor, a speed-up) must leave it as it is.
constexpr std::uint64_t kFallingLattice6000StepDigest = 0x3c8f7118b9b07a45;

TEST(Determinism, FallingLatticeDigestIsPinned) {
  World world = FallingLattice(1);
  ASSERT_TRUE(world.Run(6000).ok());
  EXPECT_GT(world.ContactCount(), 50u) << "the lattice should have reached the floor";
  EXPECT_EQ(HashState(world), kFallingLattice6000StepDigest)
      << std::hex << "state digest 0x" << HashState(world) << " after 6000 steps";
}

TEST(Determinism, DenseBedOneThreadIsBitwiseIdentical) {
  World a = DenseBed(1), b = DenseBed(1);
  ASSERT_TRUE(a.Run(1500).ok());
  ASSERT_TRUE(b.Run(1500).ok());
  EXPECT_EQ(HashState(a), HashState(b));
  EXPECT_EQ(a.state().pairs.shear, b.state().pairs.shear);
}

TEST(Determinism, DenseBedTwoThreadsIsBitwiseIdentical) {
  World a = DenseBed(2), b = DenseBed(2);
  ASSERT_TRUE(a.Run(400).ok());
  ASSERT_TRUE(b.Run(400).ok());
  ASSERT_EQ(a.thread_count(), 2);
  EXPECT_EQ(HashState(a), HashState(b));
  EXPECT_EQ(a.state().pairs.shear, b.state().pairs.shear);
  for (std::size_t w = 0; w < a.state().walls.size(); ++w) {
    EXPECT_EQ(a.wall(static_cast<WallId>(w)).force, b.wall(static_cast<WallId>(w)).force);
  }
}

TEST(Determinism, OneAndTwoThreadsAgreePhysically) {
  World one = DenseBed(1), two = DenseBed(2);
  const RunStatus s1 = one.Run(1500);
  const RunStatus s2 = two.Run(1500);
  ASSERT_TRUE(s1.ok()) << s1.message;
  ASSERT_TRUE(s2.ok()) << s2.message;
  ExpectPhysicallyAlike(one, two);
  // Not required to be bitwise equal; report how far apart they drifted.
  RecordProperty("max_separation_m", std::to_string(MaxSeparation(one, two)));
}

TEST(Determinism, SpatialSortOnAndOffAgreePhysically) {
  World sorted = DenseBed(1, true), unsorted = DenseBed(1, false);
  const RunStatus s1 = sorted.Run(3000);
  const RunStatus s2 = unsorted.Run(3000);
  ASSERT_TRUE(s1.ok()) << s1.message;
  ASSERT_TRUE(s2.ok()) << s2.message;
  // Unsorted, slots stay in id order; sorted, they do not.
  bool identity = true;
  for (std::size_t i = 0; i < unsorted.bodies().size(); ++i) {
    EXPECT_EQ(unsorted.bodies().id[i], i);
    identity = identity && sorted.bodies().id[i] == i;
  }
  EXPECT_FALSE(identity) << "spatial sorting never reordered the bodies";
  ExpectPhysicallyAlike(sorted, unsorted);
  RecordProperty("max_separation_m", std::to_string(MaxSeparation(sorted, unsorted)));
}

TEST(Determinism, FallingLatticeSpatialSortOnAndOffAgree) {
  // The brief's scene: a short fall onto the floor, sorted and unsorted.
  World sorted = FallingLattice(1, true), unsorted = FallingLattice(1, false);
  ASSERT_TRUE(sorted.Run(5000).ok());
  ASSERT_TRUE(unsorted.Run(5000).ok());
  EXPECT_NEAR(MeanHeight(sorted), MeanHeight(unsorted), 1e-5);  // 10 µm on ~10 mm
  EXPECT_NEAR(sorted.CoordinationNumber(), unsorted.CoordinationNumber(), 0.1);
  EXPECT_GT(sorted.ContactCount(), 50u);
}

}  // namespace
}  // namespace interlock
