// Domain: wrapping into the periodic box and minimum-image separations; World::ResizeDomain
// with and without remapping keeps bodies inside the box, the pair list correct and the
// contact history, and the run goes on.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "engine/error.h"
#include "engine/world.h"
#include "engine/scenes/pour_periodic.h"
#include "engine/scenes/settle_demo.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

Domain Box(const Vec3& lower, const Vec3& upper, bool px, bool py, bool pz) {
  Domain d;
  d.lower = lower;
  d.upper = upper;
  d.periodic = {px, py, pz};
  return d;
}

// --- Domain::Wrap ---

TEST(DomainWrap, Examples) {
  const Domain d = Box({0.0, 0.0, 0.0}, {1.0, 2.0, 3.0}, true, true, false);
  const Vec3 w = d.Wrap({-0.25, 4.5, 7.0});
  EXPECT_DOUBLE_EQ(w.x, 0.75);
  EXPECT_DOUBLE_EQ(w.y, 0.5);
  EXPECT_EQ(w.z, 7.0) << "an open axis is left alone";
  EXPECT_EQ(d.Wrap({0.3, 1.2, -4.0}), (Vec3{0.3, 1.2, -4.0})) << "inside: unchanged";
  EXPECT_DOUBLE_EQ(d.Wrap({1000.25, -999.5, 0.0}).x, 0.25);
  EXPECT_DOUBLE_EQ(d.Wrap({1000.25, -999.5, 0.0}).y, 0.5);
}

TEST(DomainWrap, UpperFaceMapsToLowerFace) {
  const Domain d = Box({-0.1, 0.0, 0.0}, {0.1, 1.0, 1.0}, true, false, false);
  EXPECT_DOUBLE_EQ(d.Wrap({0.1, 0.5, 0.5}).x, -0.1);
  EXPECT_DOUBLE_EQ(d.Wrap({-0.1, 0.5, 0.5}).x, -0.1);
  EXPECT_DOUBLE_EQ(d.Wrap({0.3, 0.5, 0.5}).x, -0.1);
}

TEST(DomainWrap, TinyNegativeOffsetStaysBelowUpper) {
  // p just below lower = 0: t/L rounds to -1 + tiny, t + L rounds to L; the guard maps it to 0.
  const Domain d = Box({0.0, 0.0, 0.0}, {0.2, 1.0, 1.0}, true, false, false);
  const Vec3 w = d.Wrap({-1e-20, 0.5, 0.5});
  EXPECT_GE(w.x, 0.0);
  EXPECT_LT(w.x, 0.2);
}

TEST(DomainWrap, RandomPointsLandInTheHalfOpenBox) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int outside = 0, not_a_shift = 0;
  for (int k = 0; k < 100000; ++k) {
    Domain d;
    for (int a = 0; a < 3; ++a) {
      d.lower[a] = u(rng);
      d.upper[a] = d.lower[a] + 0.05 + std::abs(u(rng));
    }
    d.periodic = {true, true, k % 2 == 0};
    Vec3 p;
    for (int a = 0; a < 3; ++a) {
      const double length = d.upper[a] - d.lower[a];
      p[a] = d.lower[a] + length * 6.0 * u(rng);
    }
    const Vec3 w = d.Wrap(p);
    for (int a = 0; a < 3; ++a) {
      if (!d.periodic[a]) {
        not_a_shift += w[a] != p[a];
        continue;
      }
      const double length = d.upper[a] - d.lower[a];
      outside += !(w[a] >= d.lower[a] && w[a] < d.upper[a]);
      const double images = (w[a] - p[a]) / length;
      not_a_shift += std::abs(images - std::round(images)) > 1e-9;
    }
  }
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(not_a_shift, 0);
}

// Domain::Wrap must return a value in [lower, upper): lower + t can round up to `upper` when
// lower != 0. Here p is one ulp below lower = 0.1: t + L = 0.1 and 0.1 + 0.1 = 0.2 = upper.
TEST(DomainWrap, JustBelowNonZeroLowerStaysBelowUpper) {
  const Domain d = Box({0.1, 0.0, 0.0}, {0.2, 1.0, 1.0}, true, false, false);
  const double p = std::nextafter(0.1, 0.0);
  const double w = d.Wrap({p, 0.5, 0.5}).x;
  EXPECT_GE(w, 0.1);
  EXPECT_LT(w, 0.2) << "Wrap(" << p << ") returned the upper face " << w;
}

// --- Domain::MinimumImage ---

TEST(DomainMinimumImage, Examples) {
  const Domain d = Box({0.0, 0.0, 0.0}, {1.0, 2.0, 4.0}, true, true, false);
  const Vec3 m = d.MinimumImage({0.7, -1.7, 3.0});
  EXPECT_DOUBLE_EQ(m.x, -0.3);
  EXPECT_DOUBLE_EQ(m.y, 0.3);
  EXPECT_EQ(m.z, 3.0) << "an open axis is left alone";
  EXPECT_DOUBLE_EQ(d.MinimumImage({2.3, 0.0, 0.0}).x, 0.3);
  EXPECT_DOUBLE_EQ(d.MinimumImage({-0.2, 0.0, 0.0}).x, -0.2);
  EXPECT_DOUBLE_EQ(std::abs(d.MinimumImage({0.5, 0.0, 0.0}).x), 0.5) << "half a box: either";
}

TEST(DomainMinimumImage, RandomSeparationsAreShortestImages) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int too_long = 0, not_a_shift = 0, wrap_mismatch = 0;
  for (int k = 0; k < 100000; ++k) {
    Domain d;
    for (int a = 0; a < 3; ++a) {
      d.lower[a] = u(rng);
      d.upper[a] = d.lower[a] + 0.05 + std::abs(u(rng));
    }
    d.periodic = {true, k % 3 != 0, true};
    Vec3 p, q;
    for (int a = 0; a < 3; ++a) {
      const double length = d.upper[a] - d.lower[a];
      p[a] = d.lower[a] + length * 3.0 * u(rng);
      q[a] = d.lower[a] + length * 3.0 * u(rng);
    }
    const Vec3 m = d.MinimumImage(q - p);
    const Vec3 via_wrap = d.MinimumImage(d.Wrap(q) - d.Wrap(p));
    for (int a = 0; a < 3; ++a) {
      const double length = d.upper[a] - d.lower[a];
      if (!d.periodic[a]) {
        not_a_shift += m[a] != q[a] - p[a];
        continue;
      }
      too_long += std::abs(m[a]) > 0.5 * length * (1.0 + 1e-12);
      const double images = (m[a] - (q[a] - p[a])) / length;
      not_a_shift += std::abs(images - std::round(images)) > 1e-9;
      // Wrapping both ends first gives the same separation (up to the ±L/2 tie).
      const double diff = std::abs(via_wrap[a] - m[a]);
      wrap_mismatch += diff > 1e-9 && std::abs(diff - length) > 1e-9;
    }
  }
  EXPECT_EQ(too_long, 0);
  EXPECT_EQ(not_a_shift, 0);
  EXPECT_EQ(wrap_mismatch, 0);
}

// --- World::ResizeDomain ---

// Contact history by id pair: the shear force on the smaller id.
std::map<test::IdPair, Vec3> ShearById(const World& world) {
  std::map<test::IdPair, Vec3> out;
  const State& s = world.state();
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    if (!s.pairs.touching[k]) continue;
    const BodyId a = s.bodies.id[s.pairs.first[k]], b = s.bodies.id[s.pairs.second[k]];
    out[test::MakeIdPair(a, b)] = a < b ? s.pairs.shear[k] : -s.pairs.shear[k];
  }
  return out;
}

World SettledBed() {
  PourSceneOptions o;
  o.world.threads = 1;
  World world = MakePourScene(JitteredLattice(2, 9), {}, o);  // 512 spheres, 0.2 m box
  EXPECT_TRUE(world.Run(5000).ok());
  EXPECT_GT(world.ContactCount(), 50u);
  return world;
}

void ExpectListMatchesBruteForce(const World& world) {
  std::set<test::IdPair> borderline;
  const auto reference = test::BruteForcePairs(world, world.skin(), &borderline);
  const auto listed = test::EnginePairs(world);
  const auto missing = test::Missing(reference, listed);
  const auto extra = test::Missing(listed, reference, borderline);
  EXPECT_TRUE(missing.empty()) << "missing: " << test::Describe(missing);
  EXPECT_TRUE(extra.empty()) << "extra: " << test::Describe(extra);
}

void ResizeWithRemap(double scale) {
  World world = SettledBed();
  const Domain old = world.domain();
  std::map<BodyId, Vec3> wrapped_before, velocity_before;
  for (std::size_t i = 0; i < world.bodies().size(); ++i) {
    wrapped_before[world.bodies().id[i]] = old.Wrap(world.bodies().position[i]);
    velocity_before[world.bodies().id[i]] = world.bodies().velocity[i];
  }
  const auto shear_before = ShearById(world);
  const std::size_t contacts_before = world.ContactCount();

  const Vec3 lower = old.lower;
  Vec3 upper = old.upper;
  upper.x = lower.x + scale * (old.upper.x - old.lower.x);
  upper.y = lower.y + scale * (old.upper.y - old.lower.y);
  world.ResizeDomain(lower, upper, true);

  const Domain& d = world.domain();
  EXPECT_EQ(d.upper.x, upper.x);
  EXPECT_EQ(d.upper.y, upper.y);
  EXPECT_EQ(d.upper.z, old.upper.z);
  int outside = 0, misplaced = 0;
  for (std::size_t i = 0; i < world.bodies().size(); ++i) {
    const BodyId id = world.bodies().id[i];
    const Vec3 p = world.bodies().position[i];
    for (int a = 0; a < 2; ++a) outside += !(p[a] >= d.lower[a] && p[a] < d.upper[a]);
    const Vec3 q = wrapped_before[id];
    for (int a = 0; a < 2; ++a) {
      const double expected = lower[a] + (q[a] - old.lower[a]) * scale;
      misplaced += std::abs(p[a] - expected) > 1e-12;
    }
    EXPECT_EQ(p.z, q.z) << "the open axis is not remapped";
    EXPECT_EQ(world.bodies().velocity[i], velocity_before[id]);
  }
  EXPECT_EQ(outside, 0) << "bodies outside the resized box";
  EXPECT_EQ(misplaced, 0) << "positions not scaled affinely with the box";
  ExpectListMatchesBruteForce(world);
  // History kept: the same contacts, with the same shear springs.
  EXPECT_EQ(world.ContactCount(), contacts_before);
  EXPECT_EQ(ShearById(world), shear_before);

  const RunStatus status = world.Run(2000);
  EXPECT_TRUE(status.ok()) << status.message;
  EXPECT_GT(world.ContactCount(), 50u);
  for (std::size_t i = 0; i < world.bodies().size(); ++i) {
    const Vec3 w = d.Wrap(world.bodies().position[i]);
    EXPECT_TRUE(w.z > -0.001 && w.z < 0.05) << "body " << world.bodies().id[i] << " at " << w.z;
  }
}

TEST(ResizeDomain, ExpandWithRemap) { ResizeWithRemap(1.02); }

TEST(ResizeDomain, ShrinkWithRemap) { ResizeWithRemap(0.98); }

TEST(ResizeDomain, ShiftAndWidenWithoutRemap) {
  World world = SettledBed();
  const Domain old = world.domain();
  std::map<BodyId, Vec3> before;
  for (std::size_t i = 0; i < world.bodies().size(); ++i) {
    before[world.bodies().id[i]] = world.bodies().position[i];
  }
  // Move the box by +30 mm in x and widen y by 10 mm: bodies keep their coordinates, wrapped.
  const Vec3 lower{old.lower.x + 0.03, old.lower.y, old.lower.z};
  const Vec3 upper{old.upper.x + 0.03, old.upper.y + 0.01, old.upper.z};
  world.ResizeDomain(lower, upper, false);
  const Domain& d = world.domain();
  int outside = 0, moved = 0;
  for (std::size_t i = 0; i < world.bodies().size(); ++i) {
    const Vec3 p = world.bodies().position[i];
    for (int a = 0; a < 2; ++a) outside += !(p[a] >= d.lower[a] && p[a] < d.upper[a]);
    const Vec3 expected = d.Wrap(before[world.bodies().id[i]]);
    moved += Norm(p - expected) > 1e-12;
  }
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(moved, 0);
  ExpectListMatchesBruteForce(world);
  const RunStatus status = world.Run(1000);
  EXPECT_TRUE(status.ok()) << status.message;
}

// A box too small for the spheres is refused at once, before anything changes.
TEST(ResizeDomain, BeforePrepareIsRefusedAtOnce) {
  PourSceneOptions o;
  o.world.threads = 1;
  World world = MakePourScene(JitteredLattice(1, 9), {}, o);
  const Domain before = world.domain();
  EXPECT_THROW(world.ResizeDomain({0.0, 0.0, 0.0}, {0.015, 0.2, 2.0}, true),  // x below 4 r
               InputError);
  EXPECT_EQ(world.domain().upper, before.upper);
  EXPECT_NO_THROW(world.Prepare());
}

// ResizeDomain on a prepared world validates the new box: a periodic length below two largest
// diameters, refused by Prepare(), is refused here too.
TEST(ResizeDomain, BelowTwoDiametersIsRefused) {
  World world = SettledBed();
  EXPECT_THROW(world.ResizeDomain({0.0, 0.0, 0.0}, {0.015, 0.2, world.domain().upper.z}, true),
               InputError);
}

// Two spheres 10.4 mm apart along a periodic x of 21 mm, moving apart at 0.5 m/s each: their
// other periodic image (10.6 mm) closes and the images collide after about 90 steps. A head-on
// elastic collision at 1 m/s overlaps by at most v·sqrt(m*/kn) = 26 µm, then they part.
struct ImageScene {
  static constexpr double kR = 0.005;
  static World Make(double length_x) {
    WorldOptions o;
    o.gravity = {0.0, 0.0, 0.0};
    o.threads = 1;
    Domain d = Box({0.0, 0.0, 0.0}, {length_x, 0.05, 0.05}, true, false, false);
    World world(o, d);
    world.AddMaterial(test::PlainMaterial());
    SphereSpec a, b;
    a.radius = b.radius = kR;
    a.position = {0.001, 0.025, 0.025};
    b.position = {0.0114, 0.025, 0.025};
    a.velocity = {-0.5, 0.0, 0.0};
    b.velocity = {0.5, 0.0, 0.0};
    world.AddSphere(a);
    world.AddSphere(b);
    return world;
  }
  // Overlap through the minimum image, by the definition.
  static double TrueOverlap(const World& w) {
    const Vec3 d = w.domain().MinimumImage(w.bodies().position[1] - w.bodies().position[0]);
    return 2.0 * kR - Norm(d);
  }
  struct Track {
    double max_overlap = -1.0;
    int contact_steps = 0;
  };
  static Track Run(World& w, int steps) {
    Track t;
    for (int k = 0; k < steps; ++k) {
      EXPECT_TRUE(w.Step().ok());
      t.max_overlap = std::max(t.max_overlap, TrueOverlap(w));
      t.contact_steps += w.ContactCount() > 0;
    }
    return t;
  }
};

TEST(ResizeDomain, ImageSceneControlFindsTheContact) {
  // Built directly with the 21 mm box: Prepare() caps the skin at L/2 - 2r = 0.5 mm.
  World world = ImageScene::Make(0.021);
  world.Prepare();
  EXPECT_NEAR(world.skin(), 0.0005, 1e-12);
  const auto t = ImageScene::Run(world, 200);
  EXPECT_GT(t.contact_steps, 5) << "the collision through the periodic image was not seen";
  EXPECT_LT(t.max_overlap, 4e-5) << "the spheres went through each other";
  EXPECT_GT(t.max_overlap, 1e-5);
  RecordProperty("max_overlap_m", std::to_string(t.max_overlap));
  RecordProperty("contact_steps", std::to_string(t.contact_steps));
}

// After ResizeDomain shrinks a periodic axis, the skin chosen for the old box (here 1 mm) must
// be capped to the new room L/2 - 2 r (0.4 mm); otherwise a pair comes into contact through
// the periodic image the list does not hold, and the contact is missed until the next rebuild.
TEST(ResizeDomain, ShrunkBoxFindsContactsThroughTheOtherImage) {
  World world = ImageScene::Make(0.05);
  world.Prepare();
  ASSERT_NEAR(world.skin(), 0.001, 1e-12);
  world.ResizeDomain({0.0, 0.0, 0.0}, {0.0208, 0.05, 0.05}, false);
  ASSERT_NEAR(world.skin(), 0.0004, 1e-12);
  const auto t = ImageScene::Run(world, 200);
  EXPECT_GT(t.contact_steps, 5) << "the collision through the periodic image was not seen";
  EXPECT_LT(t.max_overlap, 4e-5) << "the spheres went through each other";
  RecordProperty("max_overlap_m", std::to_string(t.max_overlap));
  RecordProperty("contact_steps", std::to_string(t.contact_steps));
}

}  // namespace
}  // namespace interlock
