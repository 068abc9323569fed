// The geogrid lab tests of thesis §4.4.4: the ASTM D7748 cantilever (flexural) and the in-plane
// sheet compression. Formulas against hand values; short runs (2-hexagon strips, 2 × 1 and 3 × 2
// patches) for the physics; Check() for every kind of bad parameter. About 30 s on one core.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "study/protocols/compression/compression.h"
#include "study/protocols/flexural/flexural.h"

namespace interlock {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;
constexpr double kLine = kCantileverLineAngleDeg * kPi / 180.0;

// --- formulas ---

TEST(FlexuralFormulas, PeirceGivesHalfTheOverhangAtTheStandardsLine) {
  // ASTM D1388: at 41.5° the bending length is O/2 (Peirce's formula gives 0.509·O there).
  EXPECT_NEAR(PeirceBendingLength(0.3, kLine) / 0.3, 0.5, 0.01);
  // Small angles: tan θ ≈ θ, cos(θ/2) ≈ 1 → c = O/(8θ)^(1/3), the linear cantilever
  // (tip slope of a uniformly loaded cantilever θ = wL³/(6EI) ... chord angle wL³/(8EI)).
  const double theta = 1e-4;
  EXPECT_NEAR(PeirceBendingLength(0.2, theta), 0.2 / std::cbrt(8.0 * theta), 1e-6);
}

TEST(FlexuralFormulas, RigidityIsMassPerAreaTimesBendingLengthCubed) {
  // W = 0.1 kg/m² = 10 mg/cm², c = 5 cm: G = 10·125 = 1250 mg·cm; SI: 0.1·9.81·0.05³ N·m.
  EXPECT_NEAR(FlexuralRigidityMgCm(0.1, 0.05), 1250.0, 1e-9);
  EXPECT_NEAR(FlexuralRigidity(0.1, 0.05), 0.1 * 9.81 * 1.25e-4, 1e-15);
  // G ∝ c³, and 1 mg·cm = 10⁻⁸ kg·m, times g.
  EXPECT_NEAR(FlexuralRigidity(0.2, 0.1) / FlexuralRigidity(0.2, 0.05), 8.0, 1e-12);
  EXPECT_NEAR(FlexuralRigidity(0.3, 0.07, 9.81), FlexuralRigidityMgCm(0.3, 0.07) * 1e-8 * 9.81,
              1e-15);
}

TEST(FlexuralFormulas, LatticeAndTorsion) {
  // Bending only: D = 2/(√3·a)·9/8·EI; torsion adds 3/8·GJ.
  EXPECT_NEAR(LatticeFlexuralRigidity(0.06, 1.0, 0.0), 2.0 / (std::sqrt(3.0) * 0.06) * 1.125,
              1e-12);
  EXPECT_NEAR(LatticeFlexuralRigidity(0.06, 0.0, 1.0), 2.0 / (std::sqrt(3.0) * 0.06) * 0.375,
              1e-12);
  // Roark: a square of side s has J = 0.1406·s⁴ (exact 0.14058); a thin strip l·t³/3.
  EXPECT_NEAR(RectangularTorsionConstant(2.0, 2.0) / 16.0, 0.1406, 5e-4);
  EXPECT_NEAR(RectangularTorsionConstant(1.0, 1e-3) / (1e-9 / 3.0), 1.0, 1e-3);
  EXPECT_EQ(RectangularTorsionConstant(1.4e-3, 2.9e-3), RectangularTorsionConstant(2.9e-3, 1.4e-3));
}

// --- flexural runs ---

TestOutcome RunFlexural(json p) {
  const FlexuralTest test;
  EXPECT_TRUE(test.Check(p, "/p").empty()) << p.dump();
  TestOutcome out = test.Run(p, 1);
  EXPECT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  for (const std::string& metric : test.Metrics()) {
    if (metric.rfind("reference_", 0) == 0) continue;  // only for products with a rib section
    EXPECT_TRUE(out.metrics.count(metric)) << metric;
  }
  return out;
}

TEST(FlexuralTest, RigidityGrowsWithTheRadiusMultiplier) {
  // One hexagon, edge at its centre (overhang a). With the default (tension-only)
  // k̄n = K·(n+1)/Ā the bond's bending stiffness k̄n·Ī ∝ λ²; with k̄n held fixed it is ∝ λ⁴
  // (torsion k̄s·J̄ alike).
  const json base = {{"hexagons", 1}, {"edge_steps", 1}, {"edge_step", 1.0}};
  json p1 = base, p2 = base, p3 = base;
  p2["radius_multiplier"] = 2.28;
  const TestOutcome a = RunFlexural(p1);
  const TestOutcome b = RunFlexural(p2);
  const double kn = a.metrics.at("bond_normal_stiffness");
  p3["radius_multiplier"] = 2.28;
  p3["bond_normal_stiffness"] = kn;
  const TestOutcome c = RunFlexural(p3);
  const double g1 = a.metrics.at("flexural_rigidity_peirce");
  const double g2 = b.metrics.at("flexural_rigidity_peirce");
  const double g3 = c.metrics.at("flexural_rigidity_peirce");
  std::printf(
      "flexural G (Peirce): λ 1.14 %.4g N·m, λ 2.28 %.4g (×%.2f), λ 2.28 fixed k̄n %.4g "
      "(×%.2f); tip angles %.4g°, %.4g°, %.4g°; beam theory of the model %.4g N·m\n",
      g1, g2, g2 / g1, g3, g3 / g1, a.metrics.at("tip_angle_deg"), b.metrics.at("tip_angle_deg"),
      c.metrics.at("tip_angle_deg"), a.metrics.at("model_lattice_flexural_rigidity"));
  EXPECT_EQ(a.metrics.at("converged"), 1.0);
  EXPECT_EQ(a.metrics.at("short_at_max_overhang"), 1.0);  // far stiffer than 41.5° needs
  EXPECT_EQ(a.metrics.at("broken_bonds"), 0.0);
  EXPECT_NEAR(g2 / g1, 4.0, 0.4);
  EXPECT_NEAR(g3 / g1, 16.0, 2.0);
  // The model's lattice beam theory is the right order (it ignores the strip's taper and edges).
  const double ratio = g1 / a.metrics.at("model_lattice_flexural_rigidity");
  EXPECT_GT(ratio, 0.7);
  EXPECT_LT(ratio, 2.5);
  EXPECT_NEAR(a.metrics.at("reference_rib_bending_stiffness"),
              5.7e9 * 1.4e-3 * std::pow(4.06e-6 / 1.4e-3, 3) / 12.0, 1e-9);
}

TEST(FlexuralTest, MassScalingChangesNeitherTheAnswerNorTheStepCount) {
  // Density scaling multiplies every inertia alike: the settling run is the same run in a
  // stretched time (flexural.h, "Settling").
  const json base = {{"hexagons", 1}, {"edge_steps", 1}, {"edge_step", 1.0}};
  json scaled = base;
  scaled["mass_scale"] = 100.0;
  const TestOutcome a = RunFlexural(base), b = RunFlexural(scaled);
  EXPECT_NEAR(b.metrics.at("tip_angle_deg") / a.metrics.at("tip_angle_deg"), 1.0, 1e-6);
  EXPECT_EQ(a.metrics.at("steps"), b.metrics.at("steps"));
}

TEST(FlexuralTest, StrongGravityCrossesTheLineAndAgreesWithPeirce) {
  // The statics depend on g/D only: 700 g bends the 2-hexagon strip through 41.5° between
  // overhangs 2a and 2.5a (bonds made unbreakable: 700 g is not a bending test of strength).
  // The interpolated reading and the Peirce estimate agree with the small-deflection Peirce
  // estimate at 1 g.
  const json heavy_p = {{"hexagons", 2},
                        {"edge_steps", 1},
                        {"gravity", 700 * 9.81},
                        {"bond_tensile_strength", 1e15},
                        {"kinetic_tolerance", 1e-4}};
  const TestOutcome heavy = RunFlexural(heavy_p);
  const TestOutcome light = RunFlexural({{"hexagons", 2}, {"edge_steps", 0}});
  const auto& m = heavy.metrics;
  std::printf(
      "flexural at 700 g: overhang %.4f m at 41.5°, G %.4g N·m (Peirce %.4g, spread %.3f); "
      "at 1 g Peirce %.4g N·m\n",
      m.at("overhang_length"), m.at("flexural_rigidity"), m.at("flexural_rigidity_peirce"),
      m.at("bending_length_spread"), light.metrics.at("flexural_rigidity_peirce"));
  ASSERT_EQ(m.at("exceeds_at_min_overhang"), 0.0);
  ASSERT_EQ(m.at("short_at_max_overhang"), 0.0);
  EXPECT_GT(m.at("overhang_length"), m.at("min_overhang"));
  EXPECT_LT(m.at("overhang_length"), m.at("max_overhang"));
  EXPECT_NEAR(m.at("bending_length"), 0.5 * m.at("overhang_length"), 1e-15);
  EXPECT_NEAR(m.at("flexural_rigidity") / light.metrics.at("flexural_rigidity_peirce"), 1.0, 0.15);
  EXPECT_NEAR(m.at("flexural_rigidity_peirce") / light.metrics.at("flexural_rigidity_peirce"), 1.0,
              0.15);
}

TEST(FlexuralTest, ExceedingTheLineAtTheShortestOverhangGivesAnUpperBound) {
  // 15,000 g on half a hexagon: the first (only) stage already hangs beyond 41.5° (the thesis's
  // finding for its λ = 1.14 model).
  const TestOutcome out = RunFlexural({{"hexagons", 1},
                                       {"edge_steps", 1},
                                       {"edge_step", 1.0},
                                       {"gravity", 15000 * 9.81},
                                       {"bond_tensile_strength", 1e15}});
  const auto& m = out.metrics;
  std::printf("flexural at 15,000 g: tip angle %.2f°\n", m.at("tip_angle_deg"));
  EXPECT_EQ(m.at("exceeds_at_min_overhang"), 1.0);
  EXPECT_GT(m.at("tip_angle_deg"), kCantileverLineAngleDeg);
  EXPECT_EQ(m.at("overhang_length"), m.at("min_overhang"));
  // The standard's bound is above the rigidity the tip angle implies.
  EXPECT_GT(m.at("flexural_rigidity"), m.at("flexural_rigidity_peirce"));
}

// --- compression runs ---

TestOutcome RunCompression(const json& p, std::uint64_t seed = 3) {
  const CompressionTest test;
  EXPECT_TRUE(test.Check(p, "/p").empty()) << p.dump();
  TestOutcome out = test.Run(p, seed);
  EXPECT_EQ(out.status, EvaluationStatus::kOk) << out.message;
  for (const std::string& metric : test.Metrics()) EXPECT_TRUE(out.metrics.count(metric)) << metric;
  return out;
}

TEST(CompressionTest, FastPushBucklesTheThinBondsAndNotTheThickOnes) {
  // What this engine shows at a fast push (20,000 steps for 5% on a 3 × 2 patch): with λ = 1.14
  // the ribs buckle out of plane (ripples, not one arch); with λ = 25 the bonds are ~500 times
  // stiffer in bending and the patch is still flat when the push ends. The thesis (Figure
  // 4.23) saw the opposite trend in PFC; see compression.h.
  const json base = {{"nx", 3}, {"ny", 2}, {"push_steps", 20000}};
  json thick = base;
  thick["radius_multiplier"] = 25;
  const TestOutcome thin_out = RunCompression(base);
  const TestOutcome thick_out = RunCompression(thick);
  std::printf(
      "compression, fast push: λ 1.14 max out of plane %.4g m (coherence %.2f), λ 25 %.4g m; "
      "peak force %.4g N and %.4g N\n",
      thin_out.metrics.at("max_out_of_plane"), thin_out.metrics.at("arch_coherence"),
      thick_out.metrics.at("max_out_of_plane"), thin_out.metrics.at("peak_force"),
      thick_out.metrics.at("peak_force"));
  EXPECT_EQ(thin_out.metrics.at("buckled"), 1.0);
  EXPECT_EQ(thick_out.metrics.at("buckled"), 0.0);
  EXPECT_GT(thin_out.metrics.at("max_out_of_plane"),
            100.0 * thick_out.metrics.at("max_out_of_plane"));
  EXPECT_GT(thick_out.metrics.at("peak_force"), thin_out.metrics.at("peak_force"));
  EXPECT_NEAR(thin_out.metrics.at("in_plane_shortening"), 0.05 * 3 * 0.06, 1e-12);
}

TEST(CompressionTest, SlowPushArchesTheSheet) {
  // Quasi-static (a push long against the arching mode), the λ = 1.14 patch arches as a whole:
  // the junctions follow the clamped-clamped buckling mode, with the inextensible amplitude
  // √(4·L·ΔL)/π.
  const TestOutcome out = RunCompression({{"nx", 2}, {"ny", 2}, {"push_steps", 100000}});
  const auto& m = out.metrics;
  const double length = 2 * 0.06, shortening = 0.05 * length;
  std::printf(
      "compression, slow push 2 × 2: junctions %.4g m out of plane (inextensible arch %.4g "
      "m), coherence %.3f\n",
      m.at("junction_out_of_plane"), std::sqrt(4.0 * length * shortening) / kPi,
      m.at("arch_coherence"));
  EXPECT_EQ(m.at("arched"), 1.0);
  EXPECT_GT(m.at("arch_coherence"), 0.95);
  EXPECT_NEAR(m.at("junction_out_of_plane") / (std::sqrt(4.0 * length * shortening) / kPi), 1.0,
              0.2);
}

TEST(CompressionTest, NoImperfectionNoArch) {
  // A perfectly flat patch has no out-of-plane force at all: it can only deform in its plane
  // (what the thesis saw at λ = 1.14, Figure 4.17b).
  const TestOutcome out =
      RunCompression({{"nx", 3}, {"ny", 2}, {"push_steps", 20000}, {"perturbation", 0.0}});
  EXPECT_EQ(out.metrics.at("max_out_of_plane"), 0.0);
  EXPECT_GT(out.metrics.at("peak_force"), 0.0);
}

TEST(CompressionTest, SeedSetsTheImperfection) {
  const json p = {{"nx", 2}, {"ny", 1}, {"push_steps", 2000}};
  const TestOutcome a = RunCompression(p, 5), b = RunCompression(p, 5), c = RunCompression(p, 6);
  EXPECT_EQ(a.metrics.at("max_out_of_plane"), b.metrics.at("max_out_of_plane"));
  EXPECT_NE(a.metrics.at("max_out_of_plane"), c.metrics.at("max_out_of_plane"));
}

// --- bad parameters ---

bool HasIssue(const std::vector<ConfigIssue>& issues, const std::string& pointer,
              const std::string& rule_part = "") {
  for (const ConfigIssue& i : issues) {
    if (i.pointer == pointer && i.rule.find(rule_part) != std::string::npos) return true;
  }
  return false;
}

std::string Dump(const std::vector<ConfigIssue>& issues) {
  std::string s;
  for (const ConfigIssue& i : issues) s += i.ToString() + "\n";
  return s;
}

TEST(FlexuralCheck, DefaultsAreValid) {
  EXPECT_TRUE(FlexuralTest().Check(json::object(), "/test/parameters").empty());
  EXPECT_TRUE(CompressionTest().Check(json::object(), "/test/parameters").empty());
}

TEST(FlexuralCheck, BadParametersNameTheirPointer) {
  const std::string at = "/test/parameters";
  const auto issues = FlexuralTest().Check({{"hexagons", 0},
                                            {"radius_multiplier", -1.0},
                                            {"product", "TX190"},
                                            {"edge_steps", "2"},
                                            {"settling", "viscous"},
                                            {"edge_step", 0.0},
                                            {"hexagon", 3},
                                            {"gravity", true}},
                                           at);
  EXPECT_TRUE(HasIssue(issues, at + "/hexagons", "integer in [1, 50]")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/radius_multiplier", "must be in (0")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/product", "did you mean 'TX190L'?")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/edge_steps", "integer")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/settling", "kinetic")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/edge_step")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/hexagon", "unknown key")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/gravity", "must be a number")) << Dump(issues);
  // The edge may not leave the first hexagon; one hexagon needs an edge step to overhang.
  EXPECT_TRUE(HasIssue(FlexuralTest().Check({{"edge_steps", 4}, {"edge_step", 0.5}}, at),
                       at + "/edge_steps", "below 2"));
  EXPECT_TRUE(HasIssue(FlexuralTest().Check({{"hexagons", 1}, {"edge_steps", 0}}, at),
                       at + "/edge_steps", "no overhang"));
  EXPECT_TRUE(
      HasIssue(FlexuralTest().Check({{"hexagons", 1}, {"edge_steps", 1}, {"edge_step", 0.05}}, at),
               at + "/edge_steps", "no overhang"));
  EXPECT_FALSE(FlexuralTest().Check(json::array(), at).empty());
}

TEST(CompressionCheck, BadParametersNameTheirPointer) {
  const std::string at = "/p";
  const auto issues = CompressionTest().Check({{"nx", 0},
                                               {"ny", 1.5},
                                               {"strain", -0.1},
                                               {"radius_multiplier", 0},
                                               {"gravity", 1},
                                               {"perturbation", -1e-3},
                                               {"product", "TX14"},
                                               {"push", 100}},
                                              at);
  EXPECT_TRUE(HasIssue(issues, at + "/nx")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/ny")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/strain")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/radius_multiplier")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/gravity", "true or false")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/perturbation")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/product", "did you mean 'TX140'?")) << Dump(issues);
  EXPECT_TRUE(HasIssue(issues, at + "/push", "unknown key")) << Dump(issues);
}

}  // namespace
}  // namespace interlock
