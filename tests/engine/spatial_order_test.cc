// The spatial order the World gives its body arrays at each rebuild (NeighborSearch::
// SpatialOrder): slices along y, then size level, then cell. Every thread takes a contiguous
// range of slots (ThreadBodyRange), so each range must hold its share of every size; with the
// size level first, a layer of small spheres (a geogrid in a bed of stone) sat wholly in the
// last thread's range, and the bond stage and the contacts were split unevenly.
#include <gtest/gtest.h>

#include <cstdio>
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

}  // namespace
}  // namespace interlock
