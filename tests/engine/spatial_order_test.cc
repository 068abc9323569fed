// The spatial order the World gives its body arrays at each rebuild (NeighborSearch::
// SpatialOrder): slices along y, then size level, then cell. Every thread takes a contiguous
// range of slots (ThreadBodyRange), so each range must hold its share of every size; with the
// size level first, a layer of small spheres (a geogrid in a bed of stone) sat wholly in the
// last thread's range, and the bond stage and the contacts were split unevenly.
//
// A rigid clump's pebbles are kept together in that order (SpatialOrder's `group`), so that the
// clump pass, which gathers and moves them as one, reads a few cache lines rather than one per
// pebble.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "engine/world.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

constexpr double kLarge = 0.015;  // m: stones
constexpr double kSmall = 0.001;  // m: a geogrid's spheres

// A periodic box of large spheres on a lattice, with a horizontal layer of small spheres in a
// lattice of its own at mid-height (between two rows of stones).
World LayeredScene(int threads) {
  WorldOptions o;
  o.threads = threads;
  const Domain domain{{0, 0, 0}, {0.36, 0.36, 0.3}, {true, true, false}};
  World world(o, domain);
  const MaterialId m = world.AddMaterial(test::PlainMaterial());
  auto add = [&](const Vec3& p, double r) {
    SphereSpec s;
    s.position = p;
    s.radius = r;
    s.material = m;
    world.AddSphere(s);
  };
  for (int ix = 0; ix < 10; ++ix) {
    for (int iy = 0; iy < 10; ++iy) {
      for (int iz = 0; iz < 8; ++iz) {
        const double z = 0.02 + 0.035 * iz + (iz >= 4 ? 0.01 : 0.0);  // a gap for the layer
        add({0.018 + 0.036 * ix, 0.018 + 0.036 * iy, z}, kLarge);
      }
    }
  }
  for (int ix = 0; ix < 20; ++ix) {
    for (int iy = 0; iy < 20; ++iy) add({0.009 + 0.018 * ix, 0.009 + 0.018 * iy, 0.1475}, kSmall);
  }
  world.Prepare();
  return world;
}

// Fraction of the small spheres that lie in each thread's range of slots.
std::vector<double> SmallShareByThread(const World& world) {
  const std::vector<double>& radius = world.bodies().radius;
  const std::size_t n = radius.size();
  const int threads = world.thread_count();
  std::size_t total = 0;
  std::vector<double> share(threads, 0.0);
  for (int t = 0; t < threads; ++t) {
    const auto [begin, end] = world.ThreadBodyRange(t);
    for (std::size_t i = begin; i < end; ++i) share[t] += radius[i] == kSmall;
  }
  for (std::size_t i = 0; i < n; ++i) total += radius[i] == kSmall;
  for (double& s : share) s /= static_cast<double>(total);
  return share;
}

TEST(SpatialOrder, EveryThreadsRangeHoldsItsShareOfEachSize) {
  for (int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    const World world = LayeredScene(threads);
    ASSERT_EQ(world.bodies().size(), 800u + 400u);
    // 400 small spheres after 800 stones: ordered by size level first, the first two thirds of
    // the slots would hold none of them. With slices, each range is a y-slab of the box; the
    // slabs' edges fall within a slice (the box is 11 stone cells wide), so the shares agree
    // to within about one slice.
    const std::vector<double> share = SmallShareByThread(world);
    for (int t = 0; t < threads; ++t) {
      std::printf("%d threads: range %d holds %.1f%% of the small spheres\n", threads, t,
                  100.0 * share[t]);
      EXPECT_NEAR(share[t], 1.0 / threads, 0.12) << "thread " << t;
    }
  }
}

// Random centres and radii over three size levels; every third body of the first 600 in a group
// of its own neighbours by index (groups of 1 to 4 members), the rest alone.
struct GroupedCloud {
  Domain domain{{0, 0, 0}, {0.3, 0.3, 0.3}, {true, true, false}};
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<std::uint32_t> group;
  std::size_t group_count = 0;
};

GroupedCloud MakeGroupedCloud() {
  GroupedCloud c;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double radii[3] = {0.012, 0.005, 0.002};
  for (int i = 0; i < 1500; ++i) {
    c.position.push_back({0.3 * unit(rng), 0.3 * unit(rng), 0.3 * unit(rng)});
    c.radius.push_back(radii[i % 3]);
    c.group.push_back(kNotInClump);
  }
  // Groups whose members lie far apart in space (and so in the plain order): members of group
  // g are bodies g, g + 150, g + 300, ... up to g's count.
  c.group_count = 150;
  for (std::uint32_t g = 0; g < c.group_count; ++g) {
    const std::uint32_t members = 1 + g % 4;
    for (std::uint32_t m = 0; m < members; ++m) c.group[g + 150 * m] = g;
  }
  return c;
}

TEST(SpatialOrder, AGroupsMembersComeTogetherAndTheRestKeepTheirOrder) {
  const GroupedCloud cloud = MakeGroupedCloud();
  NeighborSearchOptions options;
  options.skin = 0.001;
  NeighborSearch plain_search, grouped_search;
  plain_search.Configure(cloud.radius, options);
  grouped_search.Configure(cloud.radius, options);
  const std::vector<std::uint32_t> plain = plain_search.SpatialOrder(cloud.position, cloud.domain);
  const std::vector<std::uint32_t> grouped =
      grouped_search.SpatialOrder(cloud.position, cloud.domain, &cloud.group, cloud.group_count);

  // A permutation of the bodies.
  std::vector<std::uint32_t> sorted = grouped;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);

  // Each group is one run of consecutive slots, starting where its first member stood in the
  // plain order relative to the bodies outside groups.
  std::vector<std::size_t> first_slot(cloud.group_count, grouped.size());
  std::vector<std::size_t> last_slot(cloud.group_count, 0), count(cloud.group_count, 0);
  for (std::size_t k = 0; k < grouped.size(); ++k) {
    const std::uint32_t g = cloud.group[grouped[k]];
    if (g == kNotInClump) continue;
    first_slot[g] = std::min(first_slot[g], k);
    last_slot[g] = std::max(last_slot[g], k);
    count[g]++;
  }
  for (std::uint32_t g = 0; g < cloud.group_count; ++g) {
    EXPECT_EQ(count[g], 1 + g % 4) << "group " << g;
    EXPECT_EQ(last_slot[g] - first_slot[g] + 1, count[g]) << "group " << g << " is split";
  }

  // Leaving out every member but each group's first, the two orders are the same sequence:
  // nothing else moved relative to anything else.
  auto leaders = [&](const std::vector<std::uint32_t>& order) {
    std::vector<std::uint32_t> out;
    std::vector<bool> seen(cloud.group_count, false);
    for (const std::uint32_t i : order) {
      const std::uint32_t g = cloud.group[i];
      if (g != kNotInClump) {
        if (seen[g]) continue;
        seen[g] = true;
        out.push_back(kNotInClump - g);  // the group, whichever member leads it
        continue;
      }
      out.push_back(i);
    }
    return out;
  };
  EXPECT_EQ(leaders(grouped), leaders(plain));
  // And the grouping did something: some group's members were apart in the plain order.
  EXPECT_NE(grouped, plain);
}

// In the World, each clump's pebbles hold consecutive slots after every rebuild, whatever the
// order the clumps were placed in and however they moved.
TEST(SpatialOrder, AClumpsPebblesHoldConsecutiveSlotsAfterEachRebuild) {
  WorldOptions o;
  o.gravity = {0.0, 0.0, -9.81};
  const Domain domain{{0, 0, 0}, {0.2, 0.2, 0.4}, {true, true, false}};
  World world(o, domain);
  Material grain = test::PlainMaterial();
  grain.contact.normal_stiffness = 1e5;
  grain.contact.shear_stiffness = 1e5;
  const MaterialId m = world.AddMaterial(grain);
  WallSpec floor;  // a plane at z = 0, normal up
  floor.contact = grain.contact;
  world.AddWall(floor);
  ClumpShapeSpec shape;
  shape.name = "rod";
  shape.pebbles = {{{-0.012, 0, 0}, 0.008}, {{0, 0, 0}, 0.01}, {{0.012, 0, 0}, 0.008}};
  const ClumpShapeId rod = world.AddClumpShape(shape);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Lattice sites 0.05 m apart (a rod is 0.04 m long), filled in a shuffled order so that
  // placement order and space have nothing to do with each other; clumps and spheres alternate.
  std::vector<Vec3> sites;
  for (int iz = 0; iz < 7; ++iz) {
    for (int iy = 0; iy < 4; ++iy) {
      for (int ix = 0; ix < 4; ++ix)
        sites.push_back({0.025 + 0.05 * ix, 0.025 + 0.05 * iy, 0.03 + 0.05 * iz});
    }
  }
  std::shuffle(sites.begin(), sites.end(), rng);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    if (i % 2 == 0) {
      ClumpSpec c;
      c.shape = rod;
      c.material = m;
      c.position = sites[i];
      c.orientation = Normalized(Quat{unit(rng), unit(rng), unit(rng), unit(rng)});
      world.AddClump(c);
    } else {
      SphereSpec s;
      s.position = sites[i];
      s.radius = 0.006;
      s.material = m;
      world.AddSphere(s);
    }
  }
  auto check = [&] {
    const Clumps& c = world.clumps();
    for (std::size_t k = 0; k < c.size(); ++k) {
      std::vector<std::uint32_t> slots(c.pebble_slot.begin() + c.first_pebble[k],
                                       c.pebble_slot.begin() + c.first_pebble[k + 1]);
      std::sort(slots.begin(), slots.end());
      EXPECT_EQ(slots.back() - slots.front() + 1, slots.size()) << "clump " << k;
    }
  };
  world.Prepare();
  check();
  const std::size_t before = world.stage_times().neighbor_rebuilds;
  const RunStatus status = world.Run(1500);
  ASSERT_TRUE(status.ok()) << status.message;
  EXPECT_GT(world.stage_times().neighbor_rebuilds, before + 2);  // the lists were rebuilt
  check();
}

}  // namespace
}  // namespace interlock
