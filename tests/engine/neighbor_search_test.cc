// The Verlet pair list built by NeighborSearch (through World::Prepare) equals the O(N²)
// minimum-image definition: every pair of bodies whose surface gap is below the skin, each
// stored exactly once, with the periodic image code that gives the minimum-image separation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/world.h"
#include "engine/scenes/pour_periodic.h"
#include "engine/scenes/settle_demo.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

using test::BruteForcePairs;
using test::Describe;
using test::EnginePairs;
using test::IdPair;
using test::Missing;

struct Cloud {
  Domain domain;
  std::vector<Vec3> position;
  std::vector<double> radius;
};

// Uniform random centres in the box (overlaps allowed: only the list is under test).
Cloud RandomCloud(const Domain& domain, std::size_t n, double r_min, double r_max,
                  std::uint64_t seed) {
  Cloud c;
  c.domain = domain;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = domain.lower[a] + unit(rng) * (domain.upper[a] - domain.lower[a]);
    // Log-uniform radii; the first two bodies pin the extremes of the range.
    double r = r_min * std::pow(r_max / r_min, unit(rng));
    if (i == 0) r = r_min;
    if (i == 1) r = r_max;
    c.position.push_back(p);
    c.radius.push_back(r);
  }
  return c;
}

World BuildWorld(const Cloud& c, WorldOptions options) {
  World world(options, c.domain);
  const MaterialId m = world.AddMaterial(test::PlainMaterial());
  for (std::size_t i = 0; i < c.position.size(); ++i) {
    SphereSpec s;
    s.position = c.position[i];
    s.radius = c.radius[i];
    s.material = m;
    world.AddSphere(s);
  }
  world.Prepare();
  return world;
}

WorldOptions Options(bool hierarchical, int threads = 1, bool spatial_sort = true) {
  WorldOptions o;
  o.hierarchical_grid = hierarchical;
  o.threads = threads;
  o.spatial_sort = spatial_sort;
  return o;
}

// The engine's list against the brute-force reference, plus the list's own invariants.
void ExpectListMatchesBruteForce(const World& world, const std::string& label) {
  SCOPED_TRACE(label);
  int duplicates = -1;
  const std::set<IdPair> engine = EnginePairs(world, &duplicates);
  std::set<IdPair> borderline;
  const std::set<IdPair> reference = BruteForcePairs(world, world.skin(), &borderline);
  EXPECT_EQ(duplicates, 0) << "a pair is listed more than once";
  const auto missing = Missing(reference, engine);
  const auto extra = Missing(engine, reference, borderline);
  EXPECT_TRUE(missing.empty()) << missing.size() << " pairs with gap < skin = " << world.skin()
                               << " m are not in the list: " << Describe(missing);
  EXPECT_TRUE(extra.empty()) << extra.size() << " listed pairs have gap >= skin: "
                             << Describe(extra);
  EXPECT_GT(reference.size(), 0u) << "degenerate scene: no pairs at all";

  // Image codes: x[second] - x[first] + shift must be the minimum-image separation.
  const State& s = world.state();
  const auto shifts = ImageShifts(s.domain);
  const Vec3 length = s.domain.Lengths();
  int bad_image = 0, self_pairs = 0;
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const std::uint32_t i = s.pairs.first[k], j = s.pairs.second[k];
    if (i == j) ++self_pairs;
    const Vec3 raw = s.bodies.position[j] - s.bodies.position[i];
    const Vec3 listed = raw + shifts[s.pairs.image[k]];
    const Vec3 minimum = s.domain.MinimumImage(raw);
    for (int a = 0; a < 3; ++a) {
      if (std::abs(listed[a] - minimum[a]) > 1e-12 * std::max(1.0, length[a])) {
        ++bad_image;
        break;
      }
    }
  }
  EXPECT_EQ(self_pairs, 0);
  EXPECT_EQ(bad_image, 0) << "pairs whose image code is not the minimum image";

  // Grouping by first slot: start[] brackets each body's pairs.
  ASSERT_EQ(s.pairs.start.size(), s.bodies.size() + 1);
  EXPECT_EQ(s.pairs.start.back(), s.pairs.size());
  int misgrouped = 0;
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    for (std::uint32_t k = s.pairs.start[i]; k < s.pairs.start[i + 1]; ++k) {
      misgrouped += s.pairs.first[k] != i;
    }
  }
  EXPECT_EQ(misgrouped, 0);
}

Domain Box(Vec3 upper, bool px, bool py, bool pz, Vec3 lower = {0.0, 0.0, 0.0}) {
  Domain d;
  d.lower = lower;
  d.upper = upper;
  d.periodic = {px, py, pz};
  return d;
}

TEST(NeighborSearch, MonodisperseRandomPeriodicBox) {
  const Cloud c = RandomCloud(Box({0.15, 0.15, 0.15}, true, true, true), 1500, 0.005, 0.005, 11);
  const World one = BuildWorld(c, Options(true, 1));
  ExpectListMatchesBruteForce(one, "fully periodic, 1 thread");
  EXPECT_EQ(one.neighbor_search().level_count(), 1);  // one size, one level

  // Two threads build the same list, pair for pair and in the same order.
  const World two = BuildWorld(c, Options(true, 2));
  ExpectListMatchesBruteForce(two, "fully periodic, 2 threads");
  EXPECT_EQ(one.state().pairs.first, two.state().pairs.first);
  EXPECT_EQ(one.state().pairs.second, two.state().pairs.second);
  EXPECT_EQ(one.state().pairs.image, two.state().pairs.image);

  // Without spatial sorting (slots = ids), the same set.
  const World unsorted = BuildWorld(c, Options(true, 1, false));
  ExpectListMatchesBruteForce(unsorted, "no spatial sort");
  EXPECT_EQ(EnginePairs(one), EnginePairs(unsorted));
}

TEST(NeighborSearch, MonodisperseBoxNotAtOrigin) {
  // A box centred on the origin: wrapping and cells must not assume lower = 0.
  const Cloud c = RandomCloud(Box({0.06, 0.07, 0.08}, true, true, false, {-0.06, -0.05, -0.08}),
                              900, 0.005, 0.005, 12);
  ExpectListMatchesBruteForce(BuildWorld(c, Options(true)), "offset box");
}

TEST(NeighborSearch, PolydisperseHierarchicalMatchesFlatGrid) {
  // Radii 2 mm .. 30 mm (factor 15), x and y periodic, z open.
  const Cloud c = RandomCloud(Box({0.4, 0.4, 0.3}, true, true, false), 1500, 0.002, 0.030, 13);
  const World hierarchical = BuildWorld(c, Options(true));
  const World flat = BuildWorld(c, Options(false));
  ASSERT_DOUBLE_EQ(hierarchical.skin(), flat.skin());
  EXPECT_GE(hierarchical.neighbor_search().level_count(), 3)
      << "a factor 15 in size should spread over several levels";
  EXPECT_EQ(flat.neighbor_search().level_count(), 1);
  ExpectListMatchesBruteForce(hierarchical, "hierarchical grid");
  ExpectListMatchesBruteForce(flat, "single grid");
  EXPECT_EQ(EnginePairs(hierarchical), EnginePairs(flat));

  const World hierarchical_two = BuildWorld(c, Options(true, 2));
  EXPECT_EQ(EnginePairs(hierarchical), EnginePairs(hierarchical_two));
}

TEST(NeighborSearch, PolydisperseExplicitSkin) {
  // A skin larger than the small spheres (5 mm > 2·2 mm): the small ones then share a level.
  const Cloud c = RandomCloud(Box({0.3, 0.3, 0.3}, true, true, false), 1200, 0.002, 0.030, 14);
  WorldOptions o = Options(true);
  o.skin = 0.005;
  const World hierarchical = BuildWorld(c, o);
  EXPECT_DOUBLE_EQ(hierarchical.skin(), 0.005);
  o.hierarchical_grid = false;
  const World flat = BuildWorld(c, o);
  ExpectListMatchesBruteForce(hierarchical, "hierarchical, skin 5 mm");
  ExpectListMatchesBruteForce(flat, "single grid, skin 5 mm");
  EXPECT_EQ(EnginePairs(hierarchical), EnginePairs(flat));
}

TEST(NeighborSearch, TwoCellsPerPeriodicAxis) {
  // L = 4.5 r: just over two diameters. Cells of 2r + skin = 11 mm give two per axis, so the
  // -1 and +1 neighbours of a cell are the same cell and must not be visited twice.
  const double r = 0.005, length = 4.5 * r;
  const Cloud c = RandomCloud(Box({length, length, length}, true, true, true), 60, r, r, 21);
  const World world = BuildWorld(c, Options(true));
  EXPECT_NEAR(world.skin(), 0.2 * r, 1e-15);  // the default: 0.2 × the mean radius
  EXPECT_EQ(world.neighbor_search().total_cells(), 8u) << "expected 2 x 2 x 2 cells";
  ExpectListMatchesBruteForce(world, "2 cells per axis");
}

TEST(NeighborSearch, ThreeCellsPerPeriodicAxis) {
  const double r = 0.005, length = 0.034;  // 34 mm / 11 mm cells: three per axis
  const Cloud c = RandomCloud(Box({length, length, length}, true, true, true), 150, r, r, 22);
  const World world = BuildWorld(c, Options(true));
  EXPECT_EQ(world.neighbor_search().total_cells(), 27u) << "expected 3 x 3 x 3 cells";
  ExpectListMatchesBruteForce(world, "3 cells per axis");
}

TEST(NeighborSearch, OneCellPerPeriodicAxis) {
  // x and y periodic, 4.5 r long: two cells each at first. A dense cluster near z = 0 and one
  // body 2 m above it make the open z axis ~180 cells long, which exceeds the cell budget
  // (8 per body + 64); the grid coarsens and x and y keep a single cell each.
  const double r = 0.005, length = 4.5 * r;
  Cloud c = RandomCloud(Box({length, length, 0.05}, true, true, false), 60, r, r, 23);
  c.domain.upper.z = 2.1;
  c.position.push_back({0.5 * length, 0.5 * length, 2.0});
  c.radius.push_back(r);
  const World world = BuildWorld(c, Options(true));
  const std::size_t n = c.position.size();
  const std::size_t cells = world.neighbor_search().total_cells();
  // Two cells across x would mean cells of at most L/2 = 11.25 mm, hence at least 2 m / 11.25
  // mm = 177 along z and 2·2·177 = 708 cells in all, beyond the budget of 8·61 + 64 = 552.
  // Within the budget, x and y therefore have one cell each.
  EXPECT_LE(cells, 8 * n + 64) << "cell budget exceeded";
  EXPECT_GT(cells, 100u) << "z should still have many cells";
  ExpectListMatchesBruteForce(world, "1 cell per periodic axis");
}

TEST(NeighborSearch, PolydisperseTinyPeriodicBox) {
  // Box length 4.05 × the largest radius: two cells across the coarsest level, many across the
  // finest. The automatic skin is cut to the room left, (L/2 - 2 r_max).
  const double r_max = 0.030, length = 4.05 * r_max;
  const Cloud c = RandomCloud(Box({length, length, 0.4}, true, true, false), 400, 0.002, r_max, 24);
  const World hierarchical = BuildWorld(c, Options(true));
  const World flat = BuildWorld(c, Options(false));
  EXPECT_NEAR(hierarchical.skin(), 0.5 * length - 2.0 * r_max, 1e-15);
  ExpectListMatchesBruteForce(hierarchical, "tiny box, hierarchical");
  ExpectListMatchesBruteForce(flat, "tiny box, single grid");
  EXPECT_EQ(EnginePairs(hierarchical), EnginePairs(flat));
}

TEST(NeighborSearch, OpenDomainNoPeriodicAxis) {
  // Nothing periodic: the grid spans the bodies' extent, with bodies on the domain faces.
  Cloud c = RandomCloud(Box({0.2, 0.1, 0.15}, false, false, false), 800, 0.002, 0.012, 25);
  c.position.push_back({0.0, 0.0, 0.0});
  c.radius.push_back(0.01);
  c.position.push_back({0.2, 0.1, 0.15});
  c.radius.push_back(0.01);
  const World hierarchical = BuildWorld(c, Options(true));
  const World flat = BuildWorld(c, Options(false));
  ExpectListMatchesBruteForce(hierarchical, "open box, hierarchical");
  ExpectListMatchesBruteForce(flat, "open box, single grid");
}

TEST(NeighborSearch, FlatLayerInOpenAxis) {
  // All centres at one height: the open axis has zero extent.
  Cloud c = RandomCloud(Box({0.1, 0.1, 0.1}, true, true, false), 300, 0.003, 0.006, 26);
  for (Vec3& p : c.position) p.z = 0.05;
  ExpectListMatchesBruteForce(BuildWorld(c, Options(true)), "flat layer");
}

TEST(NeighborSearch, ListCoversEveryContactDuringARun) {
  // The Verlet invariant between rebuilds: every pair that overlaps now is in the list (with
  // its minimum image), however far bodies moved since the last rebuild.
  PourSceneOptions o;
  o.world.threads = 1;
  World world = MakePourScene(JitteredLattice(2, 5), {}, o);
  world.Prepare();
  int checks = 0, missed = 0;
  for (int block = 0; block < 120; ++block) {
    ASSERT_TRUE(world.Run(50).ok());
    const auto listed = EnginePairs(world);
    const auto touching = BruteForcePairs(world, 0.0);
    const auto missing = Missing(touching, listed);
    missed += static_cast<int>(missing.size());
    EXPECT_TRUE(missing.empty()) << "step " << world.step_count() << ": overlapping pairs "
                                 << "missing from the list: " << Describe(missing);
    ++checks;
  }
  EXPECT_EQ(missed, 0);
  EXPECT_GT(world.ContactCount(), 100u) << "the bed should have settled into contact";
  EXPECT_GT(world.stage_times().neighbor_rebuilds, 2);
}

}  // namespace
}  // namespace interlock
