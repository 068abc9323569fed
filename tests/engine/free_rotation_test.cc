// The free rotation written for the sub-flow's axis (engine/free_rotation.h) against the form it
// replaced — the general quaternion product by (1, tan(θ/2)·e_a) — and two bodies in lanes
// against one at a time: the same bits, over random orientations, momenta and inertias.
#include "engine/free_rotation.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "engine/clumps.h"

namespace interlock {
namespace {

// RotateFree as it was written before the axis-specific product (18 December 2026): the same
// sub-flows, each composed with the general product of quaternion.h.
void RotateFreeGeneralProduct(Quat& orientation, Vec3& pi, const Vec3& inertia, double h) {
  auto sub = [&](int a, double t) {
    const double half_tan = 0.5 * t * pi[a] / inertia[a];
    const double inv = 1.0 / (1.0 + half_tan * half_tan);
    const double c = (1.0 - half_tan * half_tan) * inv, s = 2.0 * half_tan * inv;
    const int b = (a + 1) % 3, d = (a + 2) % 3;
    const double pb = pi[b], pd = pi[d];
    pi[b] = c * pb + s * pd;
    pi[d] = -s * pb + c * pd;
    Quat r{1.0, 0.0, 0.0, 0.0};
    (a == 0 ? r.x : (a == 1 ? r.y : r.z)) = half_tan;
    orientation = orientation * r;
  };
  sub(0, 0.5 * h);
  sub(1, 0.5 * h);
  sub(2, h);
  sub(1, 0.5 * h);
  sub(0, 0.5 * h);
  orientation = Normalized(orientation);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameBits(const Quat& a, const Quat& b, const char* what, int trial) {
  EXPECT_TRUE(SameBits(a.w, b.w) && SameBits(a.x, b.x) && SameBits(a.y, b.y) && SameBits(a.z, b.z))
      << what << ", trial " << trial;
}
void ExpectSameBits(const Vec3& a, const Vec3& b, const char* what, int trial) {
  EXPECT_TRUE(SameBits(a.x, b.x) && SameBits(a.y, b.y) && SameBits(a.z, b.z)) << what << ", trial " << trial;
}

struct Case {
  Quat orientation;
  Vec3 pi, inertia;
  double h;
};

Case RandomCase(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> log_scale(-12.0, 2.0);
  Case c;
  c.orientation = Normalized(Quat{normal(rng), normal(rng), normal(rng), normal(rng)});
  const double momentum = std::pow(10.0, log_scale(rng));
  c.pi = momentum * Vec3{normal(rng), normal(rng), normal(rng)};
  c.inertia = {std::pow(10.0, log_scale(rng) - 4.0), std::pow(10.0, log_scale(rng) - 4.0),
               std::pow(10.0, log_scale(rng) - 4.0)};
  c.h = std::pow(10.0, -7.0 + 3.0 * std::uniform_real_distribution<double>(0.0, 1.0)(rng));
  return c;
}

TEST(FreeRotation, AxisProductGivesTheGeneralProductsBits) {
  std::mt19937_64 rng(2026);
  for (int trial = 0; trial < 20000; ++trial) {
    Case a = RandomCase(rng);
    Case b = a;
    // Some turns are large (|θ| up to ~π), most are small, as in a step.
    RotateFree(a.orientation, a.pi, a.inertia, a.h);
    RotateFreeGeneralProduct(b.orientation, b.pi, b.inertia, b.h);
    ExpectSameBits(a.orientation, b.orientation, "orientation", trial);
    ExpectSameBits(a.pi, b.pi, "momentum", trial);
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(FreeRotation, TwoLanesGiveEachBodysBitsAlone) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20000; ++trial) {
    Case a = RandomCase(rng), b = RandomCase(rng);
    b.h = a.h;  // one step for both, as in the clump pass
    Quat2 q = Quat2::Pack(a.orientation, b.orientation);
    Vec3x2 pi = Vec3x2::Pack(a.pi, b.pi);
    RotateFreeX2(q, pi, Vec3x2::Pack(a.inertia, b.inertia), a.h);
    for (Case* c : {&a, &b}) RotateFree(c->orientation, c->pi, c->inertia, c->h);
    ExpectSameBits(q.Lane(0), a.orientation, "lane 0 orientation", trial);
    ExpectSameBits(q.Lane(1), b.orientation, "lane 1 orientation", trial);
    ExpectSameBits(pi.Lane(0), a.pi, "lane 0 momentum", trial);
    ExpectSameBits(pi.Lane(1), b.pi, "lane 1 momentum", trial);
    if (::testing::Test::HasFailure()) return;
  }
}

}  // namespace
}  // namespace interlock
