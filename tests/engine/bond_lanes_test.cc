// The bond stage runs the parallel-bond law two bonds at a time, in SIMD lanes, and a group's
// odd last bond alone (engine/world_bond_stage.cc). Both must give the same bits: a bonded pair
// pulled apart and bent, with a plastic hinge and a break, follows the same trajectory alone
// (one bond: the one-bond path) as beside another, different pair (two bonds: the lanes), in
// either lane.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "engine/world.h"

namespace interlock {
namespace {

struct PairMotion {
  Vec3 origin;
  Vec3 pull;  // velocity of the second sphere; the first gets its negative
  Vec3 spin;  // angular velocity of the second sphere; the first gets its negative
};

// The pairs in bond order; returns the world and the ids of each pair's two spheres.
World PairsWorld(const std::vector<PairMotion>& pairs, std::vector<BodyId>& ids) {
  WorldOptions options;
  options.gravity = Vec3{};
  options.threads = 1;
  options.track_energy = true;  // the ledger's branches as well
  Domain domain;
  domain.lower = {-1.0, -1.0, -1.0};
  domain.upper = {1.0, 1.0, 1.0};
  World world(options, domain);
  Material m;
  m.name = "grid";
  world.AddMaterial(m);
  BondProperties bond;
  bond.name = "rib";
  bond.normal_stiffness = 1.0e8;
  bond.shear_stiffness = 4.0e7;
  bond.tensile_strength = 1.0e5;
  bond.shear_strength = 2.0e5;
  bond.bending_yield_stress = 1.0e3;  // yields in bending before it breaks
  const BondTypeId type = world.AddBondType(bond);
  for (const PairMotion& p : pairs) {
    SphereSpec a, b;
    a.radius = b.radius = 0.002;
    a.position = p.origin;
    b.position = p.origin + Vec3{0.004, 0.0, 0.0};
    a.velocity = -1.0 * p.pull;
    b.velocity = p.pull;
    a.angular_velocity = -1.0 * p.spin;
    b.angular_velocity = p.spin;
    const BodyId ia = world.AddSphere(a), ib = world.AddSphere(b);
    world.AddBond(ia, ib, type);
    ids.push_back(ia);
    ids.push_back(ib);
  }
  return world;
}

bool SameBits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSamePair(const World& a, BodyId a0, BodyId a1, const World& b, BodyId b0, BodyId b1,
                    int step) {
  const BodyId ia[2] = {a0, a1}, ib[2] = {b0, b1};
  for (int s = 0; s < 2; ++s) {
    const std::size_t i = a.IndexOf(ia[s]), j = b.IndexOf(ib[s]);
    ASSERT_TRUE(SameBits(a.bodies().position[i], b.bodies().position[j])) << "step " << step;
    ASSERT_TRUE(SameBits(a.bodies().velocity[i], b.bodies().velocity[j])) << "step " << step;
    ASSERT_TRUE(SameBits(a.bodies().angular_velocity[i], b.bodies().angular_velocity[j]))
        << "step " << step;
  }
}

TEST(BondLanes, ABondInALaneFollowsTheSameBitsAsABondAlone) {
  // The pair under test: pulled apart and bent, so that its moment yields and then its
  // tension breaks it; the other pair moves differently, so that the lanes differ.
  const PairMotion tested{{0.0, 0.0, 0.0}, {3.0, 0.15, -0.3}, {0.0, 30.0, 10.0}};
  const PairMotion other{{0.0, 0.5, 0.0}, {1.0, 0.6, 0.0}, {20.0, 0.0, -10.0}};
  std::vector<BodyId> alone_ids, first_ids, second_ids;
  World alone = PairsWorld({tested}, alone_ids);
  World first = PairsWorld({tested, other}, first_ids);    // tested pair in lane 0
  World second = PairsWorld({other, tested}, second_ids);  // tested pair in lane 1
  ASSERT_EQ(alone.time_step(), first.time_step());
  ASSERT_EQ(alone.time_step(), second.time_step());
  int broken_at = -1;
  for (int step = 1; step <= 1000; ++step) {  // it yields, then breaks at about step 120
    ASSERT_TRUE(alone.Step().ok());
    ASSERT_TRUE(first.Step().ok());
    ASSERT_TRUE(second.Step().ok());
    ExpectSamePair(alone, alone_ids[0], alone_ids[1], first, first_ids[0], first_ids[1], step);
    ExpectSamePair(alone, alone_ids[0], alone_ids[1], second, second_ids[2], second_ids[3],
                   step);
    if (broken_at < 0 && alone.BrokenBondCount() == 1) broken_at = step;
  }
  // The run covered the plastic hinge and the break (else it would check less than it says).
  EXPECT_GT(alone.Energy().flows.bond_plastic_dissipated, 0.0);
  EXPECT_GT(broken_at, 1) << "the tested bond should break during the run";
}

}  // namespace
}  // namespace interlock
