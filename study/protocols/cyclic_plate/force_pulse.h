// The force-pulse loading of the cyclic plate test, and the inertial number that says how far a
// loading is from quasi-static (either mode).
//
// Force pulse ("loading": "force_pulse"). The drop (plate_load.h) loads the layer at the rate
// the 5.1 t plate's own fall sets, so the rut depends on the plate's inertia and on the local
// damping that also brakes the plate (docs/cyclic-test-log.md, "A lighter plate: no"). Here the
// plate is loaded like the ram of a servo-hydraulic repeated-load test (the haversine pulse of,
// e.g., AASHTO T 307's resilient modulus test): the force pressing the plate down follows
//     F(t) = F_seat + (F_stop − F_seat)·sin²(π t / T),  t in [0, T],  T = pulse_duration,
// one pulse per cycle, back to back (no lift-off: at t = T the plate rests at F_seat and the
// next pulse starts). The cycle's reading is the plate height at t = T/2 (F at its peak).
//
// The plate is force-controlled, not servo-controlled: a guided plate of a small inertial mass m
// (pulse_plate_mass; a steel plate and its load cell, not the 5.1 t clump) carries the applied
// force F(t), set before every block of kPulseBlockSteps steps (gravity pulls on m, the rest is
// applied). Its equation of motion m·z̈ = −F(t) + F_contact makes the contact force follow F(t)
// to within m·z̈: with the default m = 5 kg on a layer of secant stiffness k ≈ 3e7 N/m the
// plate's own period 2π√(m/k) ≈ 2.6 ms is a twentieth of a 50 ms pulse (a 50 kg plate, near the
// pulse's period on a soft layer, overshot the target by 31 %; tests/.../force_pulse_test.cc),
// and the local damping on the plate's net
// force damps what the pulse excites. (A velocity servo on the measured contact force, as PFC's
// servo-controlled walls, was tried first: the per-step contact force under a plate on a few
// dozen stones jumps as each stone slips, and the servo chased those jumps, missing the target
// by 40–70 % of F_stop; docs/cyclic-convergence.md.) The loading rate is then the pulse's: T
// halved or doubled is a check the convergence table runs, and so is m / 4.
//
// Inertial number (GDR MiDi 2004, "On dense granular flows", Eur. Phys. J. E 14; da Cruz et al.
// 2005, Phys. Rev. E 72): I = γ̇·d / √(p/ρ), the ratio of the time a grain takes to rearrange
// under the pressure p to the time of the deformation; I < 1e-3 is the usual quasi-static
// limit. Under the plate γ̇ ≈ |vz| / R: a footing's deforming zone reaches about a plate radius
// R deep and wide (Prandtl's mechanism under a footing), so the plate's settlement rate shears
// it over R. d is the aggregate's mass-median diameter d50, p = max(F, F_seat) / plate area, ρ
// the aggregate's density.
#pragma once

#include <string>

#include "engine/world.h"
#include "study/protocols/cyclic_plate/plate_load.h"

namespace interlock::cyclic {

// Steps per block of the pulse: the applied force is held over a block (10 steps of ~4 µs are
// 1/1000 of a 50 ms pulse) so that World::Run fuses each step's passes with the next's.
inline constexpr int kPulseBlockSteps = 10;

// The inertial number of a pulse is read from the plate's mean speed over this many windows of
// the pulse (force_pulse.cc).
inline constexpr int kInertialWindows = 20;

// The haversine target force at time t of a pulse of duration T from `seat` to `peak` [N].
double PulseTarget(double t, double duration, double seat, double peak);

// I = (|plate_speed| / plate_radius)·diameter / √(pressure / density), SI units.
double InertialNumber(double plate_speed, double plate_radius, double diameter, double pressure,
                      double density);

// The inertial number under the plate at one step: fixed by the specimen and plate, given the
// plate's speed and contact force.
struct InertialGauge {
  double plate_radius = 0.0;  // [m]
  double diameter = 0.0;      // d50 by mass of the aggregate [m]
  double density = 0.0;       // of the aggregate [kg/m³]
  double seat_force = 0.0;    // the pressure's floor is seat_force / plate area [N]
  double At(double plate_speed, double force) const;
};

// Diameter d50 by mass of the bodies in `group_mask` (mass ∝ r³, one density) [m]; 0 for none.
double MassMedianDiameter(const World& world, std::uint32_t group_mask);

// The first cycle's start: the plate, put redrop_gap above the highest stone under it, is pressed
// down by seating_force until it touches (`first_contact`: its centre height at the first step
// with a contact force, the rut's zero) and then for pulse_duration more, so that it rests seated
// when the first pulse begins. Seating is placement, not loading: it adds no inertial number.
// Returns "" or why it failed (no contact within max_cycle_time, or the engine's message).
std::string SeatPlate(World& world, ClumpId plate, const PlateTestOptions& options,
                      double& first_contact, CycleRecord& r);

// One pulse from seating_force through stop_force and back (above), filling r's plate_height (at
// T/2), peak_force, tracking_error, inertial_number_max, unloaded_height (at T) and
// unload_duration (T/2). Returns "" or the engine's message.
std::string PulseCycle(World& world, ClumpId plate, const PlateTestOptions& options,
                       const InertialGauge& gauge, CycleRecord& r);

}  // namespace interlock::cyclic
