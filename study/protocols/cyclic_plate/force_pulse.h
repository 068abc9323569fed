// The force-pulse loading of the cyclic plate test, and the inertial number that says how far a
// loading is from quasi-static (either mode).
//
// Force pulse ("loading": "force_pulse"). The drop (plate_load.h) loads the layer at the rate
// the 5.1 t plate's own fall sets, so the rut depends on the plate's inertia and on the local
// damping that also brakes the plate (docs/cyclic-test-log.md, "A lighter plate: no"). Here the
// plate is driven like the loading ram of a servo-hydraulic repeated plate load test: its force
// follows the haversine pulse
//     F(t) = F_seat + (F_stop − F_seat)·sin²(π t / T),  t in [0, T],  T = pulse_duration,
// one pulse per cycle, back to back (no lift-off: at t = T the plate rests at F_seat and the
// next pulse starts). The cycle's reading is the plate height at t = T/2 (F at its peak).
//
// Servo law: PFC's servo-controlled walls (Itasca 2008, PFC3D 4.0 manual, the servo-mechanism
// that holds a confining stress on walls): each step the plate's vertical velocity is HELD at
//     vz = −G·(F_target − F),  |vz| <= servo_max_speed,  G = α / (k_est·Δt),
// where F is the plate's measured contact force of the step and k_est = N_c·kn bounds the
// stiffness the plate feels from above: N_c contacts of normal stiffness kn in parallel (the
// layer beneath is in series with them, so the true stiffness is lower). One step then closes at
// most the fraction α of the force error, whatever the layer: stable for α < 1, PFC's
// stability condition. α = kServoFraction. N_c is counted geometrically
// (ContactsUnder): the spheres in the plate's footprint whose top reaches its underside.
// Because the velocity is held, PFC's local damping acts on the aggregate and the geogrid only,
// not on the plate: the loading rate is the pulse's, not what damping leaves of the plate's
// fall.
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

// α of the servo law: the fraction of the force error one step may close. 0.3 leaves room for
// k_est under-counting the contacts by a factor 3 before the servo overshoots.
inline constexpr double kServoFraction = 0.3;

// The haversine target force at time t of a pulse of duration T from `seat` to `peak` [N].
double PulseTarget(double t, double duration, double seat, double peak);

// The servo's held vertical velocity [m/s] (negative: down, pressing harder) for the error
// target − force [N], `contacts` plate contacts of normal stiffness `kn` [N/m] (at least one is
// assumed), step `dt` [s], clamped to ±max_speed [m/s].
double ServoVelocity(double target, double force, int contacts, double kn, double dt,
                     double max_speed);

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

// Spheres of `group_mask` in the footprint of a flat plate of radius `plate_radius` centred at
// (x, y) whose top reaches its underside at `underside` [m]: the plate's contacts, counted.
int ContactsUnder(const World& world, std::uint32_t group_mask, double x, double y,
                  double plate_radius, double underside);

// The guided plate under the servo: where it is centred, its radius, its pebbles' radius.
struct ServoPlate {
  ClumpId plate = 0;
  double cx = 0.0, cy = 0.0;     // centre of the footprint [m]
  double radius = 0.0;           // [m]
  double pebble_radius = 0.0;    // its underside is its centre height − this [m]
};

// The first cycle's start: the plate, put `first_drop_height` above the surface, is lowered by
// the servo towards seating_force (at servo_max_speed until it touches) until its force reaches
// 90 % of it (the servo nears it from below, and the stones creep away from it); `first_contact`
// is its centre height at the first step with a contact force.
// Returns "" or why it failed (max_cycle_time spent, or the engine's message).
std::string ApproachSeat(World& world, const ServoPlate& p, const PlateTestOptions& options,
                         const InertialGauge& gauge, double& first_contact, CycleRecord& r);

// One pulse from seating_force through stop_force and back (force_pulse.h), filling r's
// plate_height (at T/2), peak_force, tracking_error, inertial_number_max, unloaded_height (at
// T) and unload_duration (T/2). Returns "" or the engine's message.
std::string PulseCycle(World& world, const ServoPlate& p, const PlateTestOptions& options,
                       const InertialGauge& gauge, CycleRecord& r);

}  // namespace interlock::cyclic
