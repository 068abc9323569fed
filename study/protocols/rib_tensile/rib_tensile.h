// RibTensileTest ("rib_tensile"): the single-rib tensile test of ASTM D6637 (modified, thesis
// §4.4.3, Figure 4.13) on the bonded-sphere model of one geogrid rib.
//
// The specimen is one rib with its two junctions (study/lab/geogrid/tx_patches.h). The junctions
// are the grips: kinematic, pulled apart along the rib at ±pull_velocity. As in the thesis, the
// extension is twice one end's displacement and the force is read from the bonds (their mean
// normal force: the bonds are in series, so each carries the rib's load when it is pulled
// quasi-statically). The stiffness at 0.5% strain is the secant F(ε)/Δ(ε) at ε =
// stiffness_strain, with strain = extension / gauge length (the rib length by default) — the
// figure the product table's target_stiffness holds (thesis Table 4.1: K at 0.5% strain).
//
// Parameters: the GeogridSpecimen keys (geogrid_specimen.h) and
//   pull_velocity     speed of each grip [m/s] (default 0.05: 1e-5 of the rib's wave speed)
//   stiffness_strain  strain at which the secant stiffness is read (default 0.005)
//   max_strain        where the pull stops (default 0.006; to_failure: 0.5)
//   to_failure        pull until a bond breaks (default false)
//   gauge_length      [m] (default: the rib length)
//   local_damping     (default 0.7) removes the start-up ringing
//   samples           points of the force–extension curve (default 200)
// Metrics: stiffness [N/m] (at stiffness_strain), force_at_stiffness_strain [N], peak_force [N],
// strain_at_peak, broken_bonds, force_spread (max−min bond force over mean at the stiffness
// strain: near 0 when the pull is quasi-static), bond_normal_stiffness, bond_shear_stiffness
// [Pa/m], radius_multiplier, sphere_count, steps, time_step [s].
// Series: force_vs_extension (extension [m], force [N]).
//
// Validity (run_validity.h: a run failing one is recorded failed, with the reason):
//   * no bond broken before the stiffness strain (the run stops at the first sample that finds
//     one: an over-stiff bond breaks at a strain of strength / stiffness, and a stiffness read
//     on a broken rib means nothing; 1e16 Pa/m broke 9 of 29 bonds and read 2.6e-6 N/m);
//   * no free sphere faster than 100 × pull_velocity before the stiffness strain (blow-up).
//   force_spread is reported, not checked: a fast pull (10 m/s: spread 1.2) still reads the
//   stiffness of a slow one, the bonds' mean force being that of a chain in series.
//   The time step is 0.2 of the engine's critical one (not a parameter); the energy balance is
//   not checked: the grips are kinematic spheres, whose work the engine's ledger does not hold.
// Check() refuses a pull of more than 1e9 steps (naming the bond stiffness that sets the step).
// Estimates: estimated_time_step [s], estimated_steps and estimated_cost [s] (steps × spheres ×
// 4e-7 s, measured on the build machine; an upper bound with to_failure).
#pragma once

#include "study/virtual_test/virtual_test.h"

namespace interlock {

class RibTensileTest : public VirtualTest {
 public:
  std::string name() const override { return "rib_tensile"; }
  std::vector<ConfigIssue> Check(const nlohmann::json& parameters,
                                 const std::string& pointer) const override;
  std::vector<std::string> Metrics() const override;
  TestOutcome Run(const nlohmann::json& parameters, std::uint64_t seed) const override;
  std::vector<std::string> Estimates() const override;
  std::map<std::string, double> Estimate(const nlohmann::json& parameters) const override;
};

}  // namespace interlock
