// Anomalies: a run that goes wrong stops within a step or two with a RunStatus that says what
// happened (kind, step, body) and names the body by its stable id, never its slot.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "engine/world.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

constexpr double kRadius = 0.005;
constexpr int kBodies = 10;

// Ten spheres on a line, 80 mm apart, ids 0..9 placed at decreasing x so that spatial sorting
// reverses them (slot != id). No walls, no gravity. `edit` may change a sphere before it is added.
double LineX(int i) { return 0.9 - 0.08 * i; }

World Line(WorldOptions options = {},
           const std::function<void(int, SphereSpec&)>& edit = nullptr) {
  options.gravity = {0.0, 0.0, 0.0};
  options.threads = 1;
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {1.0, 0.1, 0.1};
  World world(options, d);
  world.AddMaterial(test::PlainMaterial());
  for (int i = 0; i < kBodies; ++i) {
    SphereSpec s;
    s.position = {LineX(i), 0.05, 0.05};
    s.radius = kRadius;
    if (edit) edit(i, s);
    world.AddSphere(s);
  }
  return world;
}

// The message names body `id`: "body 7 ...", or "bodies 7 and 8" / "bodies 8 and 7" (a bare
// number would also match the limits and lengths the messages quote).
bool Mentions(const std::string& message, BodyId id) {
  const std::string n = std::to_string(id);
  for (const std::string prefix : {"body ", "bodies ", " and "}) {
    const std::string word = prefix + n;
    for (std::size_t at = message.find(word); at != std::string::npos;
         at = message.find(word, at + 1)) {
      const std::size_t end = at + word.size();
      if (end == message.size() || !std::isdigit(static_cast<unsigned char>(message[end]))) {
        return prefix != " and " || message.rfind("bodies ", at) != std::string::npos;
      }
    }
  }
  return false;
}

TEST(Anomaly, SlotsDifferFromIdsInTheseScenes) {
  World world = Line();
  world.Prepare();
  EXPECT_NE(world.IndexOf(7), 7u) << "spatial sort should reorder the line";
}

TEST(Anomaly, DeepInitialOverlap) {
  // Body 7 moved onto body 8: centres 0.9 r apart, an overlap of 1.1 r (limit 0.5 r).
  World overlapping = Line({}, [](int i, SphereSpec& s) {
    if (i == 7) s.position.x = LineX(8) + 0.9 * kRadius;
  });
  const RunStatus status = overlapping.Run(100);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.anomaly, Anomaly::kExcessiveOverlap);
  EXPECT_GE(status.step, 1);
  EXPECT_LT(status.step, 10);
  EXPECT_EQ(overlapping.step_count(), status.step) << "Run() must stop at the anomaly";
  EXPECT_TRUE(status.body == 7 || status.body == 8) << "body " << status.body;
  EXPECT_TRUE(Mentions(status.message, 7)) << status.message;
  EXPECT_TRUE(Mentions(status.message, 8)) << status.message;
  EXPECT_NE(status.message.find("overlap"), std::string::npos) << status.message;
}

TEST(Anomaly, OverlapBelowTheLimitRuns) {
  // 0.4 r of overlap (limit 0.5 r): violent, but legal; the two simply fly apart.
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.threads = 1;
  Domain d;
  d.upper = {1.0, 0.1, 0.1};
  World world(o, d);
  world.AddMaterial(test::PlainMaterial());
  SphereSpec a, b;
  a.position = {0.5, 0.05, 0.05};
  b.position = {0.5 + 1.6 * kRadius, 0.05, 0.05};
  a.radius = b.radius = kRadius;
  world.AddSphere(a);
  world.AddSphere(b);
  const RunStatus status = world.Run(200);
  EXPECT_TRUE(status.ok()) << status.message;
  EXPECT_EQ(world.ContactCount(), 0u) << "they should have separated";
}

TEST(Anomaly, HighSpeedImpactOverlaps) {
  // Body 3 fired at body 2 at 150 m/s (1 mm per step, under the 1.25 mm runaway limit): the
  // contact cannot stop it within half a radius of overlap.
  World world = Line();
  world.Prepare();
  const double dt = world.time_step();
  ASSERT_LT(150.0 * dt, 0.25 * kRadius) << "should not count as a runaway";
  World close = Line({}, [](int i, SphereSpec& s) {
    if (i == 3) {
      s.position.x = LineX(2) - 2.0 * kRadius - 0.0005;  // 0.5 mm from body 2
      s.velocity = {150.0, 0.0, 0.0};
    }
  });
  const RunStatus status = close.Run(100);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.anomaly, Anomaly::kExcessiveOverlap) << status.message;
  EXPECT_LT(status.step, 10);
  EXPECT_TRUE(Mentions(status.message, 2) && Mentions(status.message, 3)) << status.message;
}

TEST(Anomaly, HugeVelocityIsARunaway) {
  World world = Line();
  world.Prepare();
  ASSERT_TRUE(world.Run(3).ok());
  // 1000 m/s: 6.7 mm in one 6.7 µs step, beyond 0.25 r = 1.25 mm.
  world.SetBodyVelocity(5, {0.0, 1000.0, 0.0});
  const RunStatus status = world.Run(100);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.anomaly, Anomaly::kRunaway);
  EXPECT_EQ(status.step, 4) << "detected in the very next step";
  EXPECT_EQ(world.step_count(), 4);
  EXPECT_EQ(status.body, 5u);
  EXPECT_TRUE(Mentions(status.message, 5)) << status.message;
  EXPECT_NE(status.message.find("body 5"), std::string::npos) << status.message;
}

TEST(Anomaly, VelocityJustUnderTheTravelLimitRuns) {
  World world = Line();
  world.Prepare();
  const double limit = 0.25 * kRadius / world.time_step();
  world.SetBodyVelocity(5, {0.0, 0.0, 0.9 * limit});
  // 20 steps at 0.9 × 1.25 mm: 22 mm, still inside the 0.1 m box and clear of others.
  EXPECT_TRUE(world.Run(20).ok());
}

TEST(Anomaly, RunawayLimitFollowsTheOption) {
  WorldOptions o;
  o.max_step_travel_ratio = 0.01;  // 50 µm per step
  World world = Line(o);
  world.Prepare();
  world.SetBodyVelocity(9, {0.0, 0.0, 0.02 * kRadius / world.time_step()});
  const RunStatus status = world.Step();
  EXPECT_EQ(status.anomaly, Anomaly::kRunaway);
  EXPECT_EQ(status.body, 9u);
}

TEST(Anomaly, NonFiniteForceIsReported) {
  World world = Line();
  world.Prepare();
  world.SetAppliedForce(6, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
  const RunStatus status = world.Run(100);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.anomaly, Anomaly::kNotFinite);
  EXPECT_EQ(status.step, 1);
  EXPECT_EQ(status.body, 6u);
  EXPECT_TRUE(Mentions(status.message, 6)) << status.message;
}

TEST(Anomaly, InfiniteForceIsReported) {
  World world = Line();
  world.Prepare();
  world.SetAppliedForce(1, {0.0, 0.0, std::numeric_limits<double>::infinity()});
  const RunStatus status = world.Run(100);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.anomaly, Anomaly::kNotFinite);
  EXPECT_LT(status.step, 3);
  EXPECT_EQ(status.body, 1u);
}

TEST(Anomaly, HealthyRunReportsNothing) {
  World world = Line();
  const RunStatus status = world.Run(500);
  EXPECT_TRUE(status.ok());
  EXPECT_EQ(status.anomaly, Anomaly::kNone);
  EXPECT_TRUE(status.message.empty());
  EXPECT_EQ(world.step_count(), 500);
}

}  // namespace
}  // namespace interlock
