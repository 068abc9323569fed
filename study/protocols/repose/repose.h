// ReposeTest ("angle_of_repose"): the poured-heap angle of repose of a clump template (thesis
// Peralta 2016, §3.3, Figure 3.16: clumps of 1, 3, 5, 6, 9 and 11 pebbles "located inside of a
// hopper were dropped from a height of 60 cm" at friction 0.7, giving 22°, 26°, 28°, 32°, 34° and
// 36°).
//
// What is emulated. The thesis gives no hopper geometry, so the hopper is an ideal one: a
// vertical column of clumps above an outlet of `outlet_diameter` at `hopper_height` above the
// floor descends at the constant speed that discharges `pour_rate` clumps per second, and each
// clump is let go when its bounding sphere's bottom reaches the outlet; from there it falls
// freely (gravity, no air) onto the floor or the growing heap. Clumps still in the column feel
// no gravity (an applied force cancels their weight) and keep apart from each other (each sits
// in its own lattice cell, clear of its neighbours in any orientation), so no hopper walls, no
// arching and no jamming are modelled: a steady, narrow stream from a fixed height, as from a
// funnel held 0.6 m above the floor. All clumps are in the world from the start (the engine
// keeps contact history only while no body is added, and a heap must not lose its friction).
//
// The floor is rough: a hexagonal layer of fixed spheres (`floor_sphere_diameter`, one
// particle size by default, 2% apart) over a plane; four low-friction side walls far from the
// heap catch particles that roll away. Contacts: PFC's linear model (kn, ks, Coulomb friction,
// normal dashpot as a fraction of critical damping, no tension), rolling resistance only when
// rolling_friction is set, no local damping (the engine fixes local damping for a whole run, and it would slow the free fall).
//
// The run ends when every clump has been released, has had time to fall, and the clumps'
// kinetic energy is below settle_energy × (total weight × particle_size), checked every
// settle_check seconds; after max_settle_time more seconds it stops anyway (settled = 0).
// The heap's free surface is then fitted (study/lab/metrics/heap_surface.h) from the clumps'
// pebbles.
//
// Mass scaling is not offered: it multiplies inertia but not weight, which stretches every
// motion of a pour in time by sqrt(scale) and the critical time step by the same factor, so a
// pour takes the same number of steps at any scale.
//
// Options: `interlock describe angle_of_repose` (ReposeOptionSet() in repose.cc): the template (a
// built-in name, "peralta-5" by default, or an inline object {"name", "pebbles": [{"position",
// "radius"}]}), its size and how it is measured, the mass rule, the count (the angle rises with
// the heap: spheres level off by 2000 clumps, elongated clumps still rise at 4000 — measure with
// 2000 or more and compare heaps of one size, docs/repose-test-log.md), density, frictions
// (rolling_friction to calibrate the cyclic test's aggregate.rolling_friction from the stones'
// shape), contact stiffness and damping, the hopper, the floor, the settling criterion, the
// time-step fraction (of the clump's own critical step: translation sqrt(m/k), rotation about
// each principal axis sqrt(I/(k·l²)); never above the engine's pebble-by-pebble limit), the
// Verlet skin, the surface fit (heap_surface.h) and threads (results are the same for a given
// seed and count).
// The seed draws the clumps' orientations and their places in the column.
//
// Metrics: angle_of_repose_deg (mean over sectors), angle_std_deg (spread across sectors),
// angle_pooled_deg, heap_height [m] (above the floor spheres' tops), base_radius [m],
// sectors_fitted, flank_points, clump_count, pebbles_per_clump, heap_clumps (clumps whose
// centre is within 1.2 base radii of the axis), particle_size [m], clump_mass [kg],
// settled (1/0), settled_kinetic_energy [J], kinetic_energy_ratio (its ratio to total weight ×
// particle size), pour_time [s], simulated_time [s], steps, time_step [s],
// energy_balance_error [-] (see Validity).
// Series: surface_profile (radius [m], height [m]) and kinetic_energy (time [s], energy [J]).
// angle_pooled_deg and base_radius are left out (with a note) when the pooled fit fails.
//
// Validity (run_validity.h: a run failing one is recorded failed, with the reason):
//   * no clump faster than twice the speed of a fall from the column's top (plus the column's
//     speed), checked every settle_check: the pour blew up (the run stops there);
//   * no clump centre below the floor plane at the end (it fell through the floor);
//   * time_step_safety at most 0.9 (Check(): the step is that fraction of the clump's own
//     critical step; the engine's pebble-by-pebble limit caps it at 0.99 of that one).
//   * the energy balance error (the engine's ledger: kinetic + potential + strain + dissipated
//     − applied work, start to end) at most 0.25 of the energy dissipated (+ the kinetic energy
//     left): measured 0.034-0.054 for spheres with rolling resistance, peralta-5 and
//     peralta-round-11 (the time step at the engine's pebble limit); the metric
//     energy_balance_error reports it. Tracking the ledger changes no force (the defaults'
//     angle is bit-identical).
// Check() refuses a pour of more than 1e9 estimated steps (naming normal_stiffness when given).
// Estimates: estimated_time_step [s], estimated_steps ((pour + fall + 0.75 s of settling, or
// max_settle_time if shorter) / time step) and estimated_cost [s] (steps × (pebbles + floor
// spheres) × 2e-7 s, measured on the build machine: 101 s estimated, 105 s run, defaults).
#pragma once

#include <optional>

#include "engine/clumps.h"
#include "study/lab/clumps/clump_scene.h"
#include "study/lab/clumps/clump_template.h"
#include "study/lab/metrics/heap_surface.h"
#include "study/virtual_test/typed_interface.h"

namespace interlock {

// Defaults: ReposeOptionSet(). The `_given` fields are the options whose defaults follow from
// others (null until Resolve() fills them in); the run reads the derived fields below.
struct ReposeOptions {
  nlohmann::json template_json;  // "template": a built-in name or an inline object
  double particle_size;
  std::string size_measure_name;
  std::string mass_rule_name;
  int count;
  double density;
  double friction;
  std::optional<double> floor_friction_given;
  double wall_friction;
  double normal_stiffness;
  std::optional<double> shear_stiffness_given;
  double normal_damping;
  double shear_damping;
  double rolling_friction;  // μr of grain–grain and grain–floor contacts
  double hopper_height;
  std::optional<double> outlet_diameter_given;
  double pour_rate;
  std::optional<double> floor_sphere_diameter_given;
  std::optional<double> floor_half_width_given;
  double settle_energy;
  double settle_check;
  double max_settle_time;
  double time_step_safety;
  double skin;
  int sectors;
  std::optional<double> bin_width_given;
  double fit_lower;
  double fit_upper;
  std::optional<double> min_height_given;
  int threads;
  // Derived by Resolve().
  clumps::ClumpTemplate shape;  // scaled to particle_size
  clumps::SizeMeasure size_measure = clumps::SizeMeasure::kLargestDimension;
  ClumpMassRule mass_rule = ClumpMassRule::kUnion;
  double floor_friction = 0.0;
  double shear_stiffness = 0.0;
  double outlet_diameter = 0.0;
  double floor_sphere_diameter = 0.0;
  double floor_half_width = 0.0;
  HeapFitOptions fit;
  BoundingSphere bounding;
  double cell = 0.0;  // column lattice cell [m]
};

const OptionSet<ReposeOptions>& ReposeOptionSet();

class ReposeTest : public TypedVirtualTest<ReposeOptions> {
 public:
  std::string name() const override { return "angle_of_repose"; }
  std::vector<std::string> Metrics() const override;
  std::vector<MetricInfo> MetricInfos() const override;
  std::vector<std::string> Estimates() const override;
  const OptionSet<ReposeOptions>& Declaration() const override { return ReposeOptionSet(); }
  void Resolve(ReposeOptions& options) const override;
  std::vector<ConfigIssue> CheckWith(const ReposeOptions& options,
                                     const nlohmann::json& parameters,
                                     const std::string& pointer) const override;
  TestOutcome RunWith(const ReposeOptions& options, std::uint64_t seed) const override;
  std::map<std::string, double> EstimateWith(const ReposeOptions& options) const override;
};

}  // namespace interlock
