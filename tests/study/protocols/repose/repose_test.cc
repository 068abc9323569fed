// The angle-of-repose virtual test (study/protocols/repose/repose.h), its heap-surface fit
// (study/lab/metrics/heap_surface.h) and the clump scene helpers (study/lab/clumps/clump_scene.h).
// The DEM heaps here are small (a few hundred particles from a low hopper) so that the file runs
// in well under a minute; the thesis comparison is configs/repose-peralta-2000*.json and
// configs/repose-round-unit.json (docs/repose-test-log.md).
#include "study/protocols/registry.h"
#include "study/protocols/repose/repose.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "engine/error.h"
#include "study/lab/clumps/builtin_templates.h"
#include "study/config/study_parser.h"
#include "study/lab/metrics/heap_surface.h"
#include "study/lab/clumps/clump_scene.h"

namespace interlock {
namespace {

constexpr double kPi = std::numbers::pi;

// Spheres of radius r tangent from below to the surface of a cone (apex height R·tanθ over the
// axis at (cx, cy), base radius R), plus interior spheres beneath: an exact surface envelope.
std::vector<SurfaceSphere> Cone(double angle_deg, double base_radius, double r, double cx,
                                double cy, std::uint64_t seed, int surface = 6000,
                                int interior = 6000) {
  const double t = std::tan(angle_deg * kPi / 180.0);
  const double c = std::cos(angle_deg * kPi / 180.0);
  SceneRandom random(seed);
  std::vector<SurfaceSphere> out;
  for (int k = 0; k < surface + interior; ++k) {
    // Uniform over the base disc.
    const double rho = base_radius * std::sqrt(random.Uniform());
    const double phi = 2.0 * kPi * random.Uniform();
    const double h = (base_radius - rho) * t;
    // Centre one radius inside the surface along its normal: top = h − r/cosθ + r.
    double z = h - r / c;
    if (k >= surface) z = random.Uniform(r, std::max(r, z));
    if (z < r) z = r;
    out.push_back({{cx + rho * std::cos(phi), cy + rho * std::sin(phi), z}, r});
  }
  return out;
}

TEST(HeapSurface, RecoversTheAngleOfASyntheticCone) {
  for (double angle : {20.0, 28.0, 36.0}) {
    HeapFitOptions o;
    o.bin_width = 0.01;
    const std::vector<SurfaceSphere> cone = Cone(angle, 0.3, 0.005, 0.03, -0.02, 7);
    const HeapFit fit = FitHeapSurface(cone, o);
    EXPECT_NEAR(fit.angle_deg, angle, 1.0) << angle;
    EXPECT_NEAR(fit.pooled_angle_deg, angle, 1.0) << angle;
    EXPECT_EQ(fit.sectors_fitted, 8);
    EXPECT_LT(fit.angle_std_deg, 1.5);
    EXPECT_NEAR(fit.centre_x, 0.03, 0.01);
    EXPECT_NEAR(fit.centre_y, -0.02, 0.01);
    // Apex: R·tanθ less what the spheres' tangency lowers it (r/cosθ − r), to a bin.
    const double apex = 0.3 * std::tan(angle * kPi / 180.0);
    EXPECT_NEAR(fit.height, apex, 0.03 * apex + 0.01);
    EXPECT_NEAR(fit.base_radius, 0.3, 0.02);
    EXPECT_FALSE(fit.profile_radius.empty());
    EXPECT_EQ(fit.profile_radius.size(), fit.profile_height.size());
  }
}

TEST(HeapSurface, IgnoresAFlatTopAStrayLayerAndLoneParticles) {
  const double angle = 30.0;
  std::vector<SurfaceSphere> heap = Cone(angle, 0.3, 0.005, 0.0, 0.0, 11);
  // Cut the top flat at 85% of the apex (the stream's impact zone).
  const double cap = 0.85 * 0.3 * std::tan(angle * kPi / 180.0);
  for (SurfaceSphere& s : heap) s.centre.z = std::min(s.centre.z, cap);
  // A single layer of particles that rolled out over the floor, and a few far away.
  SceneRandom random(3);
  for (int k = 0; k < 400; ++k) {
    const double rho = random.Uniform(0.3, 0.45), phi = 2.0 * kPi * random.Uniform();
    heap.push_back({{rho * std::cos(phi), rho * std::sin(phi), 0.005}, 0.005});
  }
  heap.push_back({{0.8, 0.0, 0.02}, 0.005});
  heap.push_back({{0.0, -0.7, 0.03}, 0.005});
  HeapFitOptions o;
  o.bin_width = 0.01;
  o.min_height = 0.01;  // the stray layer's tops are at 0.01
  const HeapFit fit = FitHeapSurface(heap, o);
  EXPECT_NEAR(fit.angle_deg, angle, 1.0);
  EXPECT_NEAR(fit.pooled_angle_deg, angle, 1.0);
}

TEST(HeapSurface, RejectsBadOptions) {
  const std::vector<SurfaceSphere> one = {{{0, 0, 0.01}, 0.01}};
  HeapFitOptions o;
  EXPECT_THROW(FitHeapSurface({}, o), std::invalid_argument);
  o.sectors = 0;
  EXPECT_THROW(FitHeapSurface(one, o), std::invalid_argument);
  o = HeapFitOptions{};
  o.fit_lower = 0.9;
  EXPECT_THROW(FitHeapSurface(one, o), std::invalid_argument);
  // A single sphere is no heap: no sector has a flank.
  const HeapFit fit = FitHeapSurface(one, HeapFitOptions{});
  EXPECT_EQ(fit.sectors_fitted, 0);
  EXPECT_TRUE(std::isnan(fit.angle_deg));
}

TEST(ClumpScene, ShapeSpecKeepsThePebbles) {
  const clumps::ClumpTemplate t = clumps::BuiltinTemplate("peralta-6");
  const ClumpShapeSpec spec = ToClumpShapeSpec(t, ClumpMassRule::kSumOfPebbles);
  EXPECT_EQ(spec.name, "peralta-6");
  EXPECT_EQ(spec.mass_rule, ClumpMassRule::kSumOfPebbles);
  ASSERT_EQ(spec.pebbles.size(), t.pebbles.size());
  for (std::size_t k = 0; k < t.pebbles.size(); ++k) {
    EXPECT_EQ(spec.pebbles[k].center, t.pebbles[k].position);
    EXPECT_EQ(spec.pebbles[k].radius, t.pebbles[k].radius);
  }
  World world(WorldOptions{}, Domain{});
  EXPECT_EQ(AddClumpTemplate(world, t), 0u);
  EXPECT_EQ(world.clump_shape(0).pebbles.size(), 6u);
}

TEST(ClumpScene, RandomNumbersAreFixedBySeed) {
  SceneRandom a(42), b(42), c(43);
  for (int k = 0; k < 100; ++k) {
    const double x = a.Uniform();
    EXPECT_EQ(x, b.Uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    const Quat q = a.Orientation();
    EXPECT_EQ(q.w, b.Orientation().w);
    EXPECT_NEAR(Norm(q), 1.0, 1e-12);
    const std::size_t i = a.Index(7);
    EXPECT_EQ(i, b.Index(7));
    EXPECT_LT(i, 7u);
  }
  EXPECT_NE(SceneRandom(42).Uniform(), c.Uniform());
  // The mapping is ours, not the library's: the first draw of seed 42 is fixed.
  EXPECT_EQ(SceneRandom(42).Uniform(),
            static_cast<double>(std::mt19937_64(42)() >> 11) * 0x1.0p-53);
}

TEST(ClumpScene, PlacementsDoNotOverlapAndRiseLayerByLayer) {
  const clumps::ClumpTemplate t = clumps::BuiltinTemplate("peralta-9").Scaled(0.02);
  const BoundingSphere bound = TemplateBoundingSphere(t);
  for (const clumps::Pebble& p : t.pebbles) {
    EXPECT_LE(Norm(p.position - bound.centre) + p.radius, bound.radius + 1e-15);
  }
  const double cell = 2.1 * bound.radius;
  const PlacementRegion column{{-0.05, -0.05, 1.0}, {0.05, 0.05, HUGE_VAL}, 0.05};
  const std::size_t per_layer = CellsPerLayer(column, cell);
  EXPECT_GE(per_layer, 5u);
  SceneRandom random(5);
  const std::vector<ClumpPlacement> places = PlaceClumps(t, 60, column, cell, random);
  ASSERT_EQ(places.size(), 60u);
  // Every pebble of every clump, where it went: no two clumps overlap; all inside the column.
  std::vector<std::vector<Vec3>> pebbles;
  for (const ClumpPlacement& p : places) {
    EXPECT_LE(std::hypot(p.centre.x, p.centre.y) + bound.radius, 0.05 + 1e-12);
    EXPECT_GE(p.centre.z - bound.radius, 1.0 - 1e-12);
    std::vector<Vec3> centres;
    for (const clumps::Pebble& q : t.pebbles) {
      centres.push_back(p.position + Rotate(p.orientation, q.position));
    }
    pebbles.push_back(centres);
  }
  for (std::size_t a = 0; a < places.size(); ++a) {
    if (a > 0) {  // ordered by layer
      EXPECT_GE(places[a].centre.z, places[a - 1].centre.z - cell);
    }
    for (std::size_t b = a + 1; b < places.size(); ++b) {
      for (std::size_t i = 0; i < t.pebbles.size(); ++i) {
        for (std::size_t j = 0; j < t.pebbles.size(); ++j) {
          EXPECT_GT(Norm(pebbles[a][i] - pebbles[b][j]), t.pebbles[i].radius + t.pebbles[j].radius);
        }
      }
    }
  }
  // A finite box too small for the count.
  const PlacementRegion box{{0, 0, 0}, {0.1, 0.1, 0.05}, 0.0};
  SceneRandom again(5);
  EXPECT_THROW(PlaceClumps(t, 1000, box, cell, again), InputError);
  EXPECT_THROW(PlaceClumps(t, 1, box, bound.radius, again), InputError);
}

// --- the virtual test: parameters ---

std::vector<ConfigIssue> Issues(const nlohmann::json& parameters) {
  return ReposeTest().Check(parameters, "/test/parameters");
}

const ConfigIssue* Find(const std::vector<ConfigIssue>& issues, const std::string& pointer) {
  for (const ConfigIssue& i : issues) {
    if (i.pointer == pointer) return &i;
  }
  return nullptr;
}

TEST(ReposeParameters, DefaultsAreValidAndTheTestIsRegistered) {
  EXPECT_TRUE(Issues(nlohmann::json::object()).empty());
  EXPECT_TRUE(Issues({{"template", "sphere"}, {"count", 10}}).empty());
  const auto test = MakeVirtualTest("angle_of_repose");
  ASSERT_NE(test, nullptr);
  EXPECT_EQ(test->name(), "angle_of_repose");
  const std::vector<std::string> known = KnownVirtualTests();
  EXPECT_NE(std::find(known.begin(), known.end(), "angle_of_repose"), known.end());
  const std::vector<std::string> metrics = test->Metrics();
  EXPECT_EQ(metrics.front(), "angle_of_repose_deg");
}

TEST(ReposeParameters, BadValuesNameTheirPointer) {
  const std::vector<ConfigIssue> issues = Issues({{"template", "peralta-55"},
                                                  {"count", 0},
                                                  {"friction", -0.1},
                                                  {"particle_size", 0.0},
                                                  {"size_measure", "largest_dimensoin"},
                                                  {"frction", 0.7}});
  const ConfigIssue* t = Find(issues, "/test/parameters/template");
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->rule.find("did you mean 'peralta-5'"), std::string::npos) << t->rule;
  EXPECT_EQ(t->value, "\"peralta-55\"");
  ASSERT_NE(Find(issues, "/test/parameters/count"), nullptr);
  ASSERT_NE(Find(issues, "/test/parameters/friction"), nullptr);
  EXPECT_NE(Find(issues, "/test/parameters/friction")->rule.find("must be in [0"),
            std::string::npos)
      << Find(issues, "/test/parameters/friction")->rule;
  ASSERT_NE(Find(issues, "/test/parameters/particle_size"), nullptr);
  const ConfigIssue* m = Find(issues, "/test/parameters/size_measure");
  ASSERT_NE(m, nullptr);
  EXPECT_NE(m->rule.find("did you mean 'largest_dimension'"), std::string::npos) << m->rule;
  const ConfigIssue* u = Find(issues, "/test/parameters/frction");
  ASSERT_NE(u, nullptr);
  EXPECT_NE(u->rule.find("unknown key"), std::string::npos);
  EXPECT_NE(u->rule.find("template"), std::string::npos) << u->rule;  // listed as allowed
  EXPECT_NE(Find(Issues({{"particle_size", -0.02}}), "/test/parameters/particle_size"), nullptr);
  EXPECT_NE(Find(Issues({{"count", -3}}), "/test/parameters/count"), nullptr);
  EXPECT_NE(Find(Issues({{"count", 2.5}}), "/test/parameters/count"), nullptr);
}

TEST(ReposeParameters, InlineTemplatesAreCheckedWhereTheyStand) {
  const nlohmann::json good = {{"name", "pair"},
                               {"pebbles",
                                {{{"position", {0, 0, 0}}, {"radius", 0.01}},
                                 {{"position", {0.012, 0, 0}}, {"radius", 0.008}}}}};
  EXPECT_TRUE(Issues({{"template", good}}).empty());
  nlohmann::json bad = good;
  bad["pebbles"][1]["radius"] = -0.008;
  const std::vector<ConfigIssue> issues = Issues({{"template", bad}});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/test/parameters/template/pebbles/1/radius");
  nlohmann::json apart = good;
  apart["pebbles"][1]["position"] = {0.5, 0, 0};
  EXPECT_NE(Find(Issues({{"template", apart}}), "/test/parameters/template/pebbles/1"), nullptr);
  EXPECT_NE(Find(Issues({{"template", 3}}), "/test/parameters/template"), nullptr);
}

TEST(ReposeParameters, GeometryThatCannotWork) {
  // An outlet narrower than one clump, and fit bounds the wrong way round.
  EXPECT_NE(Find(Issues({{"outlet_diameter", 0.005}}), "/test/parameters/outlet_diameter"),
            nullptr);
  EXPECT_NE(Find(Issues({{"fit_lower", 0.7}, {"fit_upper", 0.5}}), "/test/parameters/fit_upper"),
            nullptr);
  EXPECT_NE(Find(Issues({{"floor_half_width", 0.01}}), "/test/parameters/floor_half_width"),
            nullptr);
}

TEST(ReposeConfig, ThePeraltaSweepParses) {
  const StudySpec spec =
      LoadStudyFile(std::string(INTERLOCK_SOURCE_DIR) + "/configs/repose-peralta.json");
  EXPECT_EQ(spec.test.name, "angle_of_repose");
  ASSERT_EQ(spec.design.variables.size(), 1u);
  const std::vector<nlohmann::json> expected = {"sphere",    "peralta-3", "peralta-5",
                                                "peralta-6", "peralta-9", "peralta-11"};
  EXPECT_EQ(spec.design.variables[0].choices, expected);
  EXPECT_TRUE(Issues(spec.test.parameters).empty());
  for (const nlohmann::json& name : expected) {
    nlohmann::json p = spec.test.parameters;
    p["template"] = name;
    EXPECT_TRUE(Issues(p).empty()) << name;
  }
}

// --- the virtual test: small heaps ---

// A small, quick heap: 40 mm particles from an outlet 0.15 m up, soft contacts and a long time
// step (safe for a heap this small), a few seconds of pour. Its angles are lower than a large
// heap's (the flank is two or three particles high), but the order holds.
nlohmann::json SmallHeap(const std::string& name, int count) {
  return {{"template", name},       {"count", count},          {"particle_size", 0.04},
          {"hopper_height", 0.15},  {"normal_stiffness", 1e5}, {"pour_rate", 250},
          {"time_step_safety", 0.5}};
}

// Metrics equal bit for bit (NaN equal to NaN).
bool SameMetrics(const std::map<std::string, double>& a, const std::map<std::string, double>& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    if (it == b.end()) return false;
    if (!(value == it->second || (std::isnan(value) && std::isnan(it->second)))) return false;
  }
  return true;
}

// The order of the two angles is not asserted: at this size it is within the seed-to-seed
// scatter (17 December 2026, seeds 1-3 through `interlock run`: spheres 15.1, 16.2 and 19.9
// degrees, or 16.0, 19.5 and 14.9 after a change of the threads' work split only; the 9-pebble
// clumps 17.3, 19.7 and 17.1), and a change of summation order alone flipped it for seed 1.
// Whether clumps stand steeper is issue #3's open question, for large heaps and many seeds.
TEST(ReposeRun, SmallHeapsOfClumpsAndSpheresSettleAndRunsRepeat) {
  const ReposeTest test;
  const TestOutcome spheres = test.Run(SmallHeap("sphere", 600), 1);
  ASSERT_EQ(spheres.status, EvaluationStatus::kOk) << spheres.message;
  const TestOutcome clumps = test.Run(SmallHeap("peralta-9", 400), 1);
  ASSERT_EQ(clumps.status, EvaluationStatus::kOk) << clumps.message;
  const double sphere_angle = spheres.metrics.at("angle_of_repose_deg");
  const double clump_angle = clumps.metrics.at("angle_of_repose_deg");
  std::printf("small heaps: spheres %.2f deg, 9-pebble clumps %.2f deg\n", sphere_angle,
              clump_angle);
  for (const double angle : {sphere_angle, clump_angle}) {
    EXPECT_GT(angle, 10.0);
    EXPECT_LT(angle, 45.0);
  }
  for (const TestOutcome* o : {&spheres, &clumps}) {
    EXPECT_EQ(o->metrics.at("settled"), 1.0) << o->message;
    EXPECT_GT(o->metrics.at("heap_height"), 0.08);
    EXPECT_EQ(o->metrics.at("sectors_fitted"), 8.0);
    ASSERT_EQ(o->series.size(), 2u);
    EXPECT_EQ(o->series[0].name, "surface_profile");
    EXPECT_FALSE(o->series[0].x.empty());
    EXPECT_EQ(o->series[1].name, "kinetic_energy");
  }
  EXPECT_EQ(spheres.metrics.at("clump_count"), 600.0);
  EXPECT_EQ(clumps.metrics.at("clump_count"), 400.0);
  EXPECT_EQ(clumps.metrics.at("pebbles_per_clump"), 9.0);
  // The same seed gives the same heap, bit for bit.
  const TestOutcome again = test.Run(SmallHeap("sphere", 600), 1);
  EXPECT_TRUE(SameMetrics(again.metrics, spheres.metrics));
  EXPECT_EQ(again.series[0].y, spheres.series[0].y);
}

TEST(ReposeRun, RollingResistanceSteepensASphereHeap) {
  // Spheres roll off a heap that angular clumps would hold; with rolling resistance they stand
  // steeper (the calibration of the cyclic test's aggregate.rolling_friction rests on this).
  const ReposeTest test;
  const TestOutcome free_rolling = test.Run(SmallHeap("sphere", 600), 1);
  nlohmann::json p = SmallHeap("sphere", 600);
  p["rolling_friction"] = 0.3;
  const TestOutcome resisted = test.Run(p, 1);
  ASSERT_EQ(free_rolling.status, EvaluationStatus::kOk) << free_rolling.message;
  ASSERT_EQ(resisted.status, EvaluationStatus::kOk) << resisted.message;
  EXPECT_EQ(resisted.metrics.at("settled"), 1.0) << resisted.message;
  EXPECT_GT(resisted.metrics.at("angle_of_repose_deg"),
            free_rolling.metrics.at("angle_of_repose_deg") + 3.0)
      << free_rolling.metrics.at("angle_of_repose_deg") << " vs "
      << resisted.metrics.at("angle_of_repose_deg");
  EXPECT_NE(Find(Issues({{"rolling_friction", -0.1}}), "/test/parameters/rolling_friction"),
            nullptr);
}

TEST(ReposeRun, AFailedRunIsReportedNotThrown) {
  // Contacts so soft that the time step lets a falling sphere jump through its own radius: the
  // engine's runaway check ends the run, and the outcome says where.
  nlohmann::json p = SmallHeap("sphere", 20);
  p["normal_stiffness"] = 5.0;
  const TestOutcome out = ReposeTest().Run(p, 1);
  EXPECT_EQ(out.status, EvaluationStatus::kFailed);
  EXPECT_NE(out.message.find("the pour failed at t = "), std::string::npos) << out.message;
}

}  // namespace
}  // namespace interlock

namespace interlock {
namespace {

TEST(ReposeOptions, AnInvalidValueFailsTheRunBeforeAnyPour) {
  const TestOutcome out = ReposeTest().Run({{"count", -3}, {"friction", 200}}, 1);
  EXPECT_EQ(out.status, EvaluationStatus::kFailed);
  EXPECT_EQ(out.message.rfind(kBadInputPrefix, 0), 0u) << out.message;
  EXPECT_NE(out.message.find("/test/parameters/count = -3"), std::string::npos) << out.message;
  EXPECT_NE(out.message.find("/test/parameters/friction = 200"), std::string::npos)
      << out.message;
}

TEST(ReposeOptions, ResolvedParametersFillTheComputedDefaults) {
  const ReposeTest test;
  const nlohmann::json r = test.ResolvedParameters({{"normal_stiffness", 4e5}, {"friction", 0.5}});
  EXPECT_EQ(r.at("template"), "peralta-5");
  EXPECT_EQ(r.at("shear_stiffness"), 2e5);
  EXPECT_EQ(r.at("floor_friction"), 0.5);
  EXPECT_EQ(r.at("floor_sphere_diameter"), 0.04);
  EXPECT_EQ(r.at("bin_width"), 0.01);
  EXPECT_TRUE(r.at("outlet_diameter").is_number());
  EXPECT_TRUE(r.at("floor_half_width").is_number());
  // Read back, the resolved options give the same estimate (the same run).
  EXPECT_EQ(test.Estimate(r), test.Estimate({{"normal_stiffness", 4e5}, {"friction", 0.5}}));
  EXPECT_EQ(test.option_set()->Find("/normal_stiffness")->unit, "N/m");
  EXPECT_EQ(test.MetricInfos().size(), test.Metrics().size());
}

}  // namespace
}  // namespace interlock
