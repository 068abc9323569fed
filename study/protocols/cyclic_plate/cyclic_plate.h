// CyclicPlateTest ("cyclic_plate"): thesis chapter V's experiment as a virtual test — a layer of a
// binary mixture prepared on a soft subgrade, with or without a geogrid, loaded by repeated drops
// of a 300 mm plate (study/protocols/cyclic_plate/layer_specimen.h, plate_load.h); the surface rut is the answer.
//
// Parameters (SI units; defaults in brackets). Gradation (the design variables of a search):
//   dmax_over_rib        Dmax / geogrid rib length (0.5: the thesis's BM50)
//   size_ratio           Dmax / Dmin (2.1)
//   fines_mass_fraction  (0.4)
//   sieve                instead of the three above, a general gradation {"sizes": [m ...],
//                        "percent_passing": [% ...]} (study/lab/gradation/sieve_gradation.h), sampled
//                        into spheres for the layer's solid volume; max_particles (200000) caps it
// Geogrid:
//   geogrid              {product ("TX190L"), radius_multiplier, spheres_per_rib,
//                        bond_normal_stiffness(_factor), bond_tensile_strength,
//                        bond_moment_contribution (β̄, 0), bond_bending_yield_stress (the
//                        tensile strength; 0: elastic bending), contact_friction}
//                        as the geogrid lab tests read them (geogrid_specimen.h); its rib length
//                        scales Dmax
//   stabilized           with the geogrid (true)
//   twin                 also run the same gradation and seed without the geogrid, from the
//                        identical lower lifts, and report the benefit (false)
//   twin_compaction      "same_porosity" (the twin is compacted so that at rest it has the
//                        stabilized specimen's settled porosity, within twin_porosity_tolerance
//                        (5e-4), in at most twin_porosity_tries (4) compactions from the same
//                        state: the thesis's one target porosity for both) or "same_effort"
//                        (each to its own refusal)
//   geogrid_inertia_scale  selective mass scaling of the geogrid (0: automatic)
//   geogrid_loading_inertia_scale  another scale for the loading only (0: the same), to check on
//                        one prepared specimen that the scaling does not change the rut
//   aggregate_loading_inertia_scale  inertia (not weight) of the aggregate × this while loading
//                        (1); the geogrid's scale is multiplied by it too. A quasi-static cycle
//                        then takes √scale times fewer steps
//   loading_time_step_safety  fraction of the critical time step while loading (0.45; 0: the
//                        specimen's time_step_safety, 0.3); the prepared specimen is the same
//   geogrid_inert_while_loading  diagnostic (false): the prepared sheet stays in place but its
//                        contacts with stones and plate carry nothing — the stabilized
//                        specimen's packing without its reinforcement
// Specimen: layer_thickness (0.25), target_porosity (0.40), porosity_tolerance (0.01),
//   compact_to_refusal (true: after the last lift the surcharge compacts the layer until its
//   porosity fell less than refusal_porosity_change (5e-4) over refusal_window (0.05 s);
//   false: only while above target + tolerance), compaction_porosity (0: none; else the
//   compaction ends there, and must get there), settled_porosity_target (0: none; else the
//   compaction to refusal is redone from the same state until the layer *at rest* has this
//   porosity, as the same_porosity twin is: within twin_porosity_tolerance, in at most
//   twin_porosity_tries, the closest kept; for preparing one case at chosen densities),
//   periods_x (6), periods_y (3) (TX190L: 0.36 m × 0.312 m), lifts (4), geogrid_lift (2),
//   aggregate {density 2650, normal_stiffness 2e7, shear_stiffness kn/2, friction 0.7,
//   normal_damping 0.3, rolling_friction 0: μr of its contacts from the final settling on},
//   subgrade_stiffness (4.9e6), subgrade_friction (0.5),
//   preparation_friction (0.1), preparation_damping (0.3), pour_solid_fraction (0.3),
//   surcharge_pressure (1e4), settle_speed (0.005, rms), max_settle_time (1.5),
//   max_compaction_time (3), time_step_safety (0.3)
// Loading: cycles (500), plate_diameter (0.3), plate_weight (5e4), stop_force (4e4),
//   plate_inertia_scale (1: the plate's inertial mass × this, its weight kept; a check),
//   first_drop_height (Dmax), redrop_gap (5e-4), max_cycle_time (0.5), porosity_slice (0.025),
//   guided_plate (true: the plate moves only vertically; false: the thesis's free clump),
//   unload_speed (0.05: the plate is raised at this speed after each loading until free),
//   seating_force (5 % of stop_force [N]: raised only to this contact force and released from
//   there, so the plate stays seated on the layer; 0: lifted until free and re-dropped
//   redrop_gap above the new surface), loading_damping (0.7: local damping coefficient while
//   loading, quasi-static cycles; 0: a dynamic run),
//   snapshot_cycles ([]: World snapshots after these cycles, in specimen_cache/snapshots-…),
//   frame_cycles ([]: ParaView frames after these cycles, 0 = before loading, in
//   specimen_cache/frames-KEY-seedN-CASE.h5 and .xdmf: `paraview FILE.xdmf`)
// Rut fits: fit_first_cycle (1), extrapolate_to (500)
// Continuum baseline (study/lab/design_methods/giroud_han.h): giroud_han {subgrade_cbr (1.7: the
//   thesis's E = 25 MPa subgrade), base_cbr (20), aperture_stability_modulus (0.32 m·N/°:
//   BX1100's, the value Giroud & Han calibrated; Tensar publishes none for TriAx products, so
//   set the product's own if known)}; load = stop_force on the plate's radius, N = cycles
// Run: specimen_cache ("": none; a study sets DIR/specimens), threads (1)
//
// Metrics: rut [m] (at the last cycle run), cycles_run, rut_power_a [m], rut_power_b,
// rut_power_r2, rut_power_extrapolated [m] (at extrapolate_to), rut_log_a [m], rut_log_b [m],
// rut_log_r2, rut_log_extrapolated [m]; twin only: rut_unstabilized [m], layer_porosity_unstabilized,
// rut_unstabilized_power_extrapolated [m], geogrid_benefit (1 − rut / rut_unstabilized),
// geogrid_benefit_extrapolated; plate_pressure [Pa], peak_force_mean [N], layer_porosity,
// porosity_before_compaction, compaction_time [s] (simulated, under the surcharge),
// porosity_lift_1 … porosity_lift_N, surface_height [m], coarse_count, fine_count,
// coarse_diameter [m], fine_diameter [m], geogrid_spheres, geogrid_inertia_scale, time_step [s],
// bond_max_tension [N], bond_max_compression [N], broken_bonds, particles_in_apertures,
// preparation_seconds, loading_seconds, specimen_from_cache; giroud_han_rut [m] (the method's
// rut for this layer at N = cycles: with the geogrid when stabilized), giroud_han_rut_unstabilized,
// giroud_han_rut_extrapolated and giroud_han_rut_unstabilized_extrapolated (N = extrapolate_to).
// Estimates (before running): estimated_particles, estimated_fines, estimated_coarse and the
// four giroud_han_* figures.
// Validity (cyclic_plate_validity.h, run_validity.h: a run failing one is recorded failed, with
// the reason): each case's ruts within ±layer_thickness, its peak plate forces within 10 ×
// stop_force, its porosity in (0, 1); time_step_safety and loading_time_step_safety at most
// 0.9 (check time). Estimates: estimated_cost is particles / time step (particle-steps per
// simulated second, a ranking of designs by run time, not seconds).
// Series: rut_vs_cycle, rut_unstabilized_vs_cycle (twin), peak_force_vs_cycle,
// porosity_profile_first, porosity_profile_last (height [m], porosity), porosity_at_geogrid_vs_cycle,
// bond_max_tension_vs_cycle.
#pragma once

#include "study/virtual_test/virtual_test.h"

namespace interlock {

class CyclicPlateTest : public VirtualTest {
 public:
  std::string name() const override { return "cyclic_plate"; }
  std::vector<ConfigIssue> Check(const nlohmann::json& parameters,
                                 const std::string& pointer) const override;
  std::vector<std::string> Metrics() const override;
  TestOutcome Run(const nlohmann::json& parameters, std::uint64_t seed) const override;
  std::vector<std::string> Estimates() const override;
  // particles / time step: proportional to a run's time, not a time (virtual_test.h).
  std::string EstimatedCostUnit() const override { return "particle-steps per simulated second"; }
  std::map<std::string, double> Estimate(const nlohmann::json& parameters) const override;
  std::string MetricUnavailable(const nlohmann::json& parameters,
                                const std::string& metric) const override;
};

}  // namespace interlock
