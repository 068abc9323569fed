// FlexuralTest ("flexural_rigidity"): the cantilever flexural-rigidity test of ASTM D7748 (geogrids; the
// principle of ASTM D1388 option A) on the bonded-sphere geogrid model (thesis Peralta 2016,
// §4.4.4, Figures 4.19-4.21, Table 4.8).
//
// The standard pushes a strip over the edge of a horizontal platform until its tip, bending under
// its own weight, touches the line inclined 41.5° below the platform through the edge. The
// overhang O then gives the bending length c = O/2 and the flexural rigidity G = W·c³ (W the mass
// per unit area; the standard reports mg·cm with W in mg/cm² and c in cm). In SI this file
// reports G = W·g·c³ [N·m²/m = N·m], the bending stiffness per unit width of an equivalent plate.
// 41.5° is where Peirce's cantilever formula (F. T. Peirce 1930, "The handle of cloth as a
// measurable quantity", the basis of ASTM D1388), c = O·[cos(θ/2)/(8·tan θ)]^(1/3), gives
// c ≈ O/2 (0.509·O); the same formula turns the tip angle θ at any overhang into a bending length.
//
// DEM protocol (the thesis held the first hexagon between two boxes, Figure 4.20): a strip of
// `hexagons` hexagons (tx_patches.h GenerateHexagonStrip) under gravity −z; the platform edge is
// a clamp line: spheres whose centre lies at x ≤ x_edge are kinematic at rest, the rest free.
// Stage 0 puts the edge at the end of the first hexagon (x = a, a the rib length); each further
// stage recedes it by `edge_step` rib lengths (pushing the strip over the edge), up to
// `edge_steps` times. A stage is a fresh world (a kinematic sphere cannot be released, and a
// parallel bond made in a deformed shape would be stress-free there) settled from flat. The tip
// angle is that of the line from the edge point (x_edge, z = 0) to the strip's tip junction (the
// sphere farthest from the clamp); the overhang is the tip junction's initial x − x_edge.
//
// Settling. The strip is slender: its first bending mode is ~10⁵ time steps long, so PFC's local
// damping (settling = "local", α = local_damping, default 0.7) creeps towards equilibrium (a
// 4-hexagon stage had not settled after 10⁶ steps). The default, settling = "kinetic", is kinetic
// damping (Cundall 1976; the dynamic-relaxation variant of Day 1965): undamped motion, every
// body's velocity zeroed whenever the total kinetic energy passes a peak (checked every 20 steps).
// A stage ends at a reset whose peak kinetic energy is at most kinetic_tolerance × the work
// gravity has done on the strip (amplitude error ~ √tolerance), after at least two resets, or at
// max_steps_per_stage (the metric `converged` is then 0). Uniform density scaling (mass_scale)
// does not shorten this: the step count is set by the ratio of the stiffest to the softest mode,
// which inertia scales alike (the scaled run is the same run in stretched time, step for step);
// the option exists for comparison with PFC runs and leaves the statics unchanged.
//
// Measured (TX190L, defaults: 4 hexagons, 3 stages, tension-only k̄n; one core shared with other
// work): λ = 1.14: G_Peirce = 0.338 N·m (3.4e6 mg·cm), tip angle 1.34° → 2.14° over overhangs
// 0.36 → 0.42 m, 8.2e5 steps, 200 s; λ = 5: 6.50 N·m, 4.8e5 steps, 165 s; λ = 15: 58.3 N·m;
// λ = 25: 163 N·m (≈ 4.8e5 steps, 200-390 s). G ∝ λ² (k̄n ∝ 1/λ² keeps the rib's tensile
// stiffness, so k̄n·Ī ∝ λ²; with k̄n fixed it would be λ⁴). Beam theory for the physical rib
// gives 0.378 N·m (reference_flexural_rigidity): the λ = 1.14 model is within 11% of it.
//
// Readings:
//   * when two stages bracket 41.5°, the overhang is interpolated linearly in the angle, and
//     c = O/2, G = W·g·c³ (the standard's reading);
//   * when even the first (shortest) overhang bends beyond 41.5°, exceeds_at_min_overhang = 1 and
//     G is the upper bound at that overhang (the thesis's λ = 1.14 model, §4.4.4, Figure 4.21);
//   * when even the longest overhang keeps the tip above the line (a smaller angle),
//     short_at_max_overhang = 1 and G is the lower bound at that overhang.
// The *_peirce metrics apply Peirce's formula at the stage whose angle is nearest 41.5°: the
// estimate to use when the angle is not bracketed (with the tension-only bond stiffness the
// TX190L strip bends about 1.3° at λ = 1.14 with three free hexagons: the standard's line is
// never reached by four hexagons). bending_length_spread is the relative range of the Peirce
// bending length over the stages (0 for a uniform elastic strip).
//
// W is the strip's own mass over its area (its lattice triangles, (8k − 2)·√3/4·a²).
//
// Options: `interlock describe flexural_rigidity` (FlexuralOptionSet() in flexural.cc): the
// geogrid options (geogrid_specimen.h) and the strip's (hexagons, the edge's stages, settling,
// damping, tolerance, step limits, mass scale, time-step fraction — 0.8, stable here with either
// settling; the engine's own default is 0.2 —, gravity, threads).
// Metrics: overhang_length [m], bending_length [m], flexural_rigidity [N·m],
// flexural_rigidity_mgcm [mg·cm], bending_length_peirce [m], flexural_rigidity_peirce [N·m],
// flexural_rigidity_peirce_mgcm, bending_length_spread [-], mass_per_area [kg/m²], tip_angle_deg
// (last stage) [°], exceeds_at_min_overhang, short_at_max_overhang, converged, min_overhang,
// max_overhang [m], model_lattice_flexural_rigidity [N·m] (beam-theory prediction for the model's
// bonds, see LatticeFlexuralRigidity), radius_multiplier, bond_normal_stiffness [Pa/m],
// broken_bonds (most in any stage; the message warns), sphere_count, steps; and, when the
// product's rib section is known (TX190L), reference_rib_bending_stiffness = E·I_x of the physical
// rectangular rib [N·m²] (thesis Table 4.5) and reference_flexural_rigidity =
// LatticeFlexuralRigidity of the physical rib (E·I_x, G·J) [N·m] — beam theory for the real
// geogrid, not a measurement.
// Series: tip_angle_vs_overhang (overhang [m], angle [°]) and
// peirce_bending_length_vs_overhang (overhang [m], c [m]).
//
// Validity (run_validity.h: a run failing one is recorded failed, with the reason):
//   * no bond broken in any stage (a strip that broke under its weight is not bending);
//   * no sphere farther from its flat start than twice its stage's overhang (a hanging strip
//     cannot get there: the strip blew up);
//   * time_step_safety at most 0.9 (Check(): the step is that fraction of the critical one).
//   The energy balance is not checked: kinetic damping zeroes the velocities, which the ledger
//   does not book. A stage that reached max_steps_per_stage is reported (converged = 0, a note
//   in the message), not failed: its reading is the strip's shape at that step.
// Estimates: estimated_steps (2.7e5 per stage, measured, capped by max_steps_per_stage) and
// estimated_cost [s] (steps × spheres × 1.6e-7 s, measured on the build machine).
#pragma once

#include <optional>

#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/typed_interface.h"

namespace interlock {

// The angle of ASTM D1388 / D7748's inclined line [°].
inline constexpr double kCantileverLineAngleDeg = 41.5;

// Peirce's bending length c = O·[cos(θ/2)/(8·tan θ)]^(1/3) of a strip whose tip, at overhang O
// [m], lies θ [rad] below the edge's plane (valid for 0 < θ < π/2).
double PeirceBendingLength(double overhang, double tip_angle);

// G = W·g·c³ [N·m] (flexural rigidity per unit width, SI) from W [kg/m²] and c [m].
double FlexuralRigidity(double mass_per_area, double bending_length, double gravity = 9.81);

// G = W·c³ in the standards' unit mg·cm, W in mg/cm² (= 100 × kg/m²) and c in cm.
double FlexuralRigidityMgCm(double mass_per_area, double bending_length);

// Bending stiffness per unit width [N·m] of a triangular lattice of ribs of length a [m], each of
// bending stiffness EI [N·m²] and torsional stiffness GJ [N·m²], bent cylindrically about an axis
// across one rib family (the strip's y axis). Each of the three rib families has rib length
// 2/(√3·a) per unit area; a rib at angle φ to the bending direction sees curvature κ·cos²φ and
// twist κ·sinφ·cosφ, so D = 2/(√3·a)·Σφ(EI·cos⁴φ + GJ·sin²φ·cos²φ) = 2/(√3·a)·(9/8·EI + 3/8·GJ)
// (affine deformation, rigid junctions: an upper bound of the lattice's stiffness).
double LatticeFlexuralRigidity(double rib_length, double bending_stiffness,
                               double torsional_stiffness);

// Torsion constant of a solid rectangle (Roark's Formulas for Stress and Strain, torsion of a
// rectangular section), sides w and t in any order [m] → J [m⁴].
double RectangularTorsionConstant(double width, double thickness);

// Defaults: FlexuralOptionSet().
struct FlexuralOptions {
  GeogridOptions geogrid;  // the keys beside the strip's own
  int hexagons;
  int edge_steps;
  double edge_step;  // [rib lengths]
  std::string settling;  // "kinetic" or "local"
  std::optional<double> local_damping;  // computed: depends on settling
  double kinetic_tolerance;
  int max_steps_per_stage;
  double mass_scale;
  double time_step_safety;
  double gravity;
  int threads;
  // Derived by Resolve().
  GeogridSpecimen specimen;
  bool kinetic = true;
};

const OptionSet<FlexuralOptions>& FlexuralOptionSet();

class FlexuralTest : public TypedVirtualTest<FlexuralOptions> {
 public:
  std::string name() const override { return "flexural_rigidity"; }
  std::vector<std::string> Metrics() const override;
  std::vector<MetricInfo> MetricInfos() const override;
  std::vector<std::string> Estimates() const override;
  const OptionSet<FlexuralOptions>& Declaration() const override { return FlexuralOptionSet(); }
  void Resolve(FlexuralOptions& options) const override;
  TestOutcome RunWith(const FlexuralOptions& options, std::uint64_t seed) const override;
  std::map<std::string, double> EstimateWith(const FlexuralOptions& options) const override;
};

}  // namespace interlock
