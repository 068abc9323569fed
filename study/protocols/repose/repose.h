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
// Parameters (SI units; defaults in brackets):
//   template          built-in name ("peralta-5"; "sphere", "peralta-3" … "peralta-11",
//                     "peralta-round-3" … "peralta-round-11", …) or
//                     an inline template object {"name", "pebbles": [{"position", "radius"}]}
//   particle_size     size the template is scaled to [m] (0.04: the thesis's coarse aggregate
//                     is 30–42 mm; the time step grows with the size at a given overlap)
//   size_measure      "largest_dimension" (the longest caliper diameter) or
//                     "volume_equivalent" ("largest_dimension")
//   mass_rule         "union" (overlaps counted once) or "sum_of_pebbles" (PFC) ("union")
//   count             clumps poured (800: one to two minutes on one core for peralta-5, a heap
//                     about 3 particle sizes high). The angle rises with the heap: spheres
//                     level off by 2000 (22.5°, 25.3°, 25.8° at 1000, 2000, 4000), elongated
//                     clumps still rise at 4000 (peralta-3: 28.9°, 33.6°, 36.4°): measure with
//                     2000 or more and compare heaps of one size (docs/repose-test-log.md)
//   density           [kg/m³] (2650)
//   friction          clump–clump friction coefficient (0.7, the thesis's)
//   floor_friction    clump–floor friction (fixed spheres and the plane beneath) (= friction)
//   wall_friction     friction of the four side walls (0.3)
//   normal_stiffness  kn of every contact [N/m] (2e5: a 40 mm clump landing at 3.4 m/s
//                     overlaps about a quarter of its smallest pebble's radius at the peak;
//                     under the heap's weight, overlaps are below 0.1% of a particle size)
//   shear_stiffness   ks [N/m] (kn / 2)
//   normal_damping    fraction of critical damping (0.3)
//   shear_damping     fraction of critical damping (0)
//   rolling_friction  μr of grain–grain and grain–floor contacts (0: none; engine
//                     rolling_resistance.h, kr = ks·R̄²): spheres with rolling resistance
//                     against the angular clumps, to calibrate the cyclic test's
//                     aggregate.rolling_friction from the stones' shape
//   hopper_height     outlet height above the floor spheres' tops [m] (0.6, the thesis's)
//   outlet_diameter   [m] (3.15 bounding diameters: 5 clumps per column layer)
//   pour_rate         clumps per second leaving the outlet (200: the column descends, and
//                     the clumps leave the outlet, at 1.8 m/s for 40 mm clumps)
//   floor_sphere_diameter  [m] (particle_size: a sphere resting in a pocket of the layer must
//                     climb 0.37 of its radius to roll out of it; half that size gives 0.12)
//   floor_half_width  half side of the square floor and its walls [m] (auto: 1.5 × the base
//                     radius of a 20° cone of the poured volume at solid fraction 0.55, plus two
//                     particle sizes)
//   settle_energy     (1e-4: an rms speed of about 9 mm/s for 40 mm clumps)
//   settle_check      [s] (0.02)
//   max_settle_time   [s] after the last clump landed (2.0)
//   time_step_safety  fraction of the clump's own critical time step (0.3): translation
//                     sqrt(m/k), rotation about each principal axis sqrt(I/(k·l²)), l the
//                     farthest pebble surface from that axis, k = max(kn, ks) — for a sphere
//                     0.19 sqrt(m/kn), about what the engine's default gives; never above the
//                     engine's pebble-by-pebble limit (sqrt(m_pebble/k), which treats every
//                     pebble as a free sphere and is several times too strict for a clump)
//   skin              Verlet skin [m] (0: the engine's 0.2 × mean pebble radius)
//   sectors, bin_width, fit_lower, fit_upper, min_height  the surface fit
//                     (heap_surface.h): 8, particle_size / 4, 0.2, 0.8, particle_size
//   threads           OpenMP threads (1); results are the same for a given seed and count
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

#include "study/virtual_test/virtual_test.h"

namespace interlock {

class ReposeTest : public VirtualTest {
 public:
  std::string name() const override { return "angle_of_repose"; }
  std::vector<ConfigIssue> Check(const nlohmann::json& parameters,
                                 const std::string& pointer) const override;
  std::vector<std::string> Metrics() const override;
  TestOutcome Run(const nlohmann::json& parameters, std::uint64_t seed) const override;
  std::vector<std::string> Estimates() const override;
  std::map<std::string, double> Estimate(const nlohmann::json& parameters) const override;
};

}  // namespace interlock
