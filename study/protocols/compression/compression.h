// CompressionTest ("sheet_compression"): in-plane compression of a finite geogrid patch, the
// qualitative check of the model's out-of-plane stiffness in thesis Peralta 2016, §4.4.4
// (Figure 4.17: a TX190L specimen pushed together arches; the λ = 1.14 DEM model deformed in its
// plane instead; Figures 4.22-4.23: the same patch with radius multipliers up to 25, "after
// 50,000 steps" — arching needed λ between 15 and 25).
//
// Protocol: a patch nx ribs long and ny aperture rows wide (tx_patches.h GenerateFinitePatch) in
// the plane z = 0, every sphere offset out of plane by a uniform random amount in ±perturbation
// (drawn from the run's seed: the imperfection that breaks the symmetry; the bonds are made in the
// perturbed shape, so it carries no stress). The junctions of the −x edge are clamped (kinematic
// at rest); those of the +x edge are kinematic and pushed towards −x at the constant speed that
// shortens the patch by strain × L in push_steps steps (L = nx·a, a the rib length), then held for
// hold_steps steps. No gravity unless asked (the patch is not supported). Local damping (default
// 0.7, the usual quasi-static value in PFC) keeps the push from ringing.
//
// How fast is the push? The time step is fixed by the stiffest bond, so a fixed number of steps
// is a fixed fraction of the sheet's slowest (arching) mode period whatever λ is (both scale
// alike), about 10⁵ steps for the default patch. The thesis's 50,000 steps is therefore a fast
// push, under which inertia favours short wavelengths (ribs buckling between junctions) over the
// global arch; a push of several 10⁵ steps is nearly quasi-static. Beam theory puts the default
// patch's global (clamped plate) buckling strain, 4π²·D/(L²·C) with D the lattice bending
// stiffness (flexural.h) and C ≈ 1.6e6 N/m its in-plane stiffness, near 10⁻⁴ at λ = 1.14,
// rising as λ² to ~0.045 at λ = 25: the thick-bonded patches barely reach it within 5%.
//
// Measured (TX190L 5 × 4, 5% strain, seed 7, one core): push 50,000 steps (15-25 s):
//   λ 1.14: 25.5 mm out of plane, ripples (coherence 0.04);  λ 5: 14.6 mm, ripples, 40 bonds broke;
//   λ 15 and 25: flat (< 4 µm), carried in the plane at ~15.7 kN.
// Push 400,000 steps (4-6 min): λ 1.14: 29 mm, coherence 0.58;  λ 5: one clean arch, 41 mm at the
// junctions (inextensible arch √(4·L·ΔL)/π = 43 mm), coherence 0.99;  λ 15: 48 bonds broke;
// λ 25: flat. So this engine does not reproduce the thesis's trend (arching needs λ = 15-25): a
// thin-bonded patch with any out-of-plane imperfection leaves its plane readily, and a perfectly
// flat one (perturbation 0) never does — the model is symmetric, so nothing pushes it out of
// plane, which may be what the thesis's λ = 1.14 patch showed.
//
// Readings, at the end of the hold (z0 each sphere's initial height):
//   max_out_of_plane       max |z − z0| over all spheres [m]
//   junction_out_of_plane  max |z − z0| over the free junctions [m] (a rib buckling between two
//                          junctions hardly moves them; an arch does)
//   arch_coherence         |cosine similarity| of the free junctions' z − z0 with the first
//                          buckling mode of a strip clamped at both ends, (1 − cos(2πx/L))/2
//                          [-]: 1 for a clean arch, near 0 for ripples or an S shape
//   arch_ratio             max_out_of_plane / L [-]
//   buckled                1 when max_out_of_plane > buckle_threshold
//   arched                 1 when junction_out_of_plane > buckle_threshold and
//                          arch_coherence > 0.8
//   in_plane_shortening    imposed displacement of the +x edge [m]; strain = it / L
//   peak_force, final_force  compressive reaction on the clamped −x junctions [N]
//   broken_bonds, sphere_count, steps, radius_multiplier, time_step [s]
// Series: out_of_plane_vs_shortening (shortening [m], max_out_of_plane [m]) and
// force_vs_shortening (shortening [m], force [N]).
//
// Validity (run_validity.h: a run failing one is recorded failed, with the reason):
//   * no sphere farther out of plane than the patch length L at any sample (an inextensible
//     arch of the whole shortening rises √(4·L·ΔL)/π, 0.14·L at 5% strain: the patch blew up;
//     the run stops there);
//   * time_step_safety at most 0.9 (Check(): the step is that fraction of the critical one).
//   Broken bonds are a finding here (a patch that buckles may break), reported, not failed; the
//   energy balance is not checked: the pushed edge is kinematic, and the engine's ledger holds
//   no work of kinematic spheres.
// Estimates: estimated_steps (push_steps + hold_steps) and estimated_cost [s] (steps × spheres
// × 2.2e-7 s, measured on the build machine).
//
// Options: `interlock describe sheet_compression` (CompressionOptionSet() in compression.cc):
// the geogrid options (geogrid_specimen.h) and the push's (patch size nx × ny, 5 × 4 by default:
// 0.30 m × 0.21 m of TX190L, 1,792 spheres; strain, push and hold steps, the imperfection, the
// buckling threshold, gravity, damping, mass scale, time-step fraction, samples, threads).
#pragma once

#include <optional>

#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/typed_interface.h"

namespace interlock {

// Defaults: CompressionOptionSet().
struct CompressionOptions {
  GeogridOptions geogrid;  // the keys beside the push's own
  int nx;
  int ny;
  double strain;
  int push_steps;
  int hold_steps;
  std::optional<double> perturbation;      // [m]; computed from the sphere radius
  std::optional<double> buckle_threshold;  // [m]; likewise
  bool gravity;
  double local_damping;
  double mass_scale;
  double time_step_safety;
  int samples;
  int threads;
  GeogridSpecimen specimen;  // derived by Resolve()
};

const OptionSet<CompressionOptions>& CompressionOptionSet();

class CompressionTest : public TypedVirtualTest<CompressionOptions> {
 public:
  std::string name() const override { return "sheet_compression"; }
  std::vector<std::string> Metrics() const override;
  std::vector<MetricInfo> MetricInfos() const override;
  std::vector<std::string> Estimates() const override;
  const OptionSet<CompressionOptions>& Declaration() const override {
    return CompressionOptionSet();
  }
  void Resolve(CompressionOptions& options) const override;
  TestOutcome RunWith(const CompressionOptions& options, std::uint64_t seed) const override;
  std::map<std::string, double> EstimateWith(const CompressionOptions& options) const override;
};

}  // namespace interlock
