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
// Options: `interlock describe rib_tensile` (RibTensileOptionSet() in rib_tensile.cc): the
// geogrid options (geogrid_specimen.h) and the pull's own (grip speed, the strain the stiffness
// is read at, where the pull stops, gauge length, damping, samples of the curve).
// Metrics (units: MetricInfos()): stiffness [N/m] (at stiffness_strain),
// force_at_stiffness_strain [N], peak_force [N], strain_at_peak, broken_bonds, force_spread (max−min bond force over mean at the stiffness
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

#include <optional>

#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/typed_interface.h"

namespace interlock {

// Defaults: RibTensileOptionSet().
struct RibTensileOptions {
  GeogridOptions geogrid;  // the keys beside the pull's own
  double pull_velocity;
  double stiffness_strain;
  std::optional<double> max_strain;    // computed: depends on to_failure
  bool to_failure;
  std::optional<double> gauge_length;  // computed: the rib length
  double local_damping;
  int samples;
  GeogridSpecimen specimen;  // derived by Resolve()
};

const OptionSet<RibTensileOptions>& RibTensileOptionSet();

class RibTensileTest : public TypedVirtualTest<RibTensileOptions> {
 public:
  std::string name() const override { return "rib_tensile"; }
  std::vector<std::string> Metrics() const override;
  std::vector<MetricInfo> MetricInfos() const override;
  std::vector<std::string> Estimates() const override;
  const OptionSet<RibTensileOptions>& Declaration() const override {
    return RibTensileOptionSet();
  }
  void Resolve(RibTensileOptions& options) const override;
  std::vector<ConfigIssue> CheckWith(const RibTensileOptions& options,
                                     const nlohmann::json& parameters,
                                     const std::string& pointer) const override;
  TestOutcome RunWith(const RibTensileOptions& options, std::uint64_t seed) const override;
  std::map<std::string, double> EstimateWith(const RibTensileOptions& options) const override;
};

}  // namespace interlock
