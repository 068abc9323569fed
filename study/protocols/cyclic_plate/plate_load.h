// The cyclic plate load test on a prepared layer (thesis Peralta 2016, §5.3.1 "Loading clump" and
// §5.3.2): a 300 mm circular clump whose weight is 50 kN is released from Dmax above the surface
// and "allowed to remain at the surface of the specimen until the contact force under the
// loading clump reached 40 kN"; "at this point the clump was positioned just above the surface
// of the specimen and dropped again". One drop is one cycle; 500 cycles.
//
// Here, each cycle:
//   1. the plate is put flat, at rest, centred on the box, its lowest point `redrop_gap` above the
//      highest aggregate particle under its footprint (cycle 1: first_drop_height above it);
//   2. it falls under gravity onto the layer (no local damping: a dynamic test);
//   3. the loading ends at the first step whose total plate contact force (vertical component)
//      reaches stop_force — the test is driven by force (40 kN over a 300 mm plate is 566 kPa,
//      the pressure reported; the thesis's 556 kPa is a slip). The plate centre height then is
//      the cycle's reading; the rut is its drop below the height at first contact (cycle 1);
//   4. the plate is driven up at unload_speed, with no other motion, until it touches nothing
//      (the thesis lifts it at once; doing so releases the layer's elastic energy in one step
//      and launches the top particles), then put back for the next drop.
// The plate is a rigid clump, by default guided: it moves only vertically, as the loading plate
// of a plate-load test under its jack. The thesis's clump was free; a free plate on a layer that
// heaves round its rim lands tilted on the heave, its centre height then reads the tilt rather
// than the rut (the curve went down as well as up), and its edge digs in until the run stops on
// an overlap — `guided = false` gives that free clump. It is put back flat and centred at each
// drop either way.
//
// That is the "drop" loading (the default). "force_pulse" instead drives the guided plate's
// down by a haversine force pulse applied to a light guided plate (force_pulse.h): the loading rate is
// the pulse's, not the plate's fall.
//
// Recorded per cycle: plate centre height and rut, its height after unloading, peak plate
// contact force, the porosity profile in slabs through the depth (and the slabs just above and
// below the geogrid), geogrid bond statistics (largest tensile and compressive normal force,
// mean |F̄n|, broken bonds) and the aggregate particles that lie in the apertures (their sphere
// crosses the geogrid's mean plane). A cycle that does not reach stop_force within
// max_cycle_time ends the test with a message (the layer gave way, or the plate is too light).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "study/protocols/cyclic_plate/layer_specimen.h"

namespace interlock::cyclic {

// Built from the test's options by PlateTestOptionsOf (cyclic_plate_options.h); the defaults are
// the declaration's (`interlock describe cyclic_plate`), not repeated here.
enum class PlateLoading {
  kDrop,        // the plate falls under its weight until stop_force (above)
  kForcePulse,  // a light plate pressed by a haversine force pulse (force_pulse.h)
};

struct PlateTestOptions {
  PlateLoading loading{};
  double plate_diameter{};       // [m]
  double plate_pebble_radius{};  // radius of the plate clump's pebbles [m]
  double plate_weight{};         // [N]
  double stop_force{};           // plate contact force that ends a cycle [N]
  // The plate's inertial mass × this, its weight unchanged (the rest of the weight is an applied
  // force) [-]. The 5.1 t plate's own dynamics set how long a cycle takes; a lighter plate loads
  // faster. A check, not a default: whether the rut depends on it is measured (docs/guide.md).
  double plate_inertia_scale{};
  int cycles{};
  double first_drop_height{};  // gap below the plate at the first release [m]
  double redrop_gap{};         // gap at every later release [m]
  double max_cycle_time{};     // simulated time a cycle may take [s]
  double porosity_slice{};     // slab thickness of the porosity profile [m]
  bool guided{};               // the plate moves only along z (false: a free clump)
  double unload_speed{};       // the plate is raised at this speed until free [m/s]
  // > 0: the plate is raised only until its contact force falls to this seating force [N], and
  // the next cycle releases it from there: it never leaves the surface, so stones heaved beside
  // it cannot roll under it between cycles (a repeated plate load test's seating load, e.g.
  // ASTM D1195). 0: raised until free and re-dropped redrop_gap above the new surface.
  double seating_force{};
  // PFC's local non-viscous damping coefficient during the loading (0: a dynamic run, every
  // dissipation from the contacts' dashpots and friction; PFC3D 4 gave balls 0.7 by default,
  // which makes every cycle quasi-static).
  double local_damping{};
  // Force pulse only (force_pulse.h): the pulse's duration T [s] and the plate's inertial mass
  // [kg] (the pulse replaces its weight).
  double pulse_duration{};
  double pulse_plate_mass{};
  double aggregate_density{};  // the inertial number's density [kg/m³]
  std::vector<int> frame_cycles;     // ParaView frames after these cycles (0: before loading) ...
  std::string frame_stem;            // ... into frame_stem.h5 / .xdmf (study/store/frame_file.h)
  std::vector<int> snapshot_cycles;  // save a World snapshot after these cycles ...
  std::string snapshot_dir;          // ... into this directory

  // Throws InputError ("<path>/field") for values out of range, or a plate wider than the box.
  void Validate(const std::string& path, double box_x, double box_y) const;
};

struct CycleRecord {
  int cycle = 0;
  // Plate centre height when stop_force was reached (force pulse: at t = T/2, the target's
  // peak) [m].
  double plate_height = 0.0;
  double rut = 0.0;           // first-contact height − plate_height [m]
  double peak_force = 0.0;    // largest plate contact force in the cycle [N]
  // Force pulse: the largest |F − F_target| over the pulse / stop_force [-] (0 for a drop).
  double tracking_error = 0.0;
  // The largest inertial number under the plate over the cycle's steps in contact
  // (force_pulse.h, InertialGauge) [-].
  double inertial_number_max = 0.0;
  double duration = 0.0;      // simulated [s]
  double unload_duration = 0.0;  // of which raising the plate to seating_force (or free) [s]
  // Plate centre height where the unloading ended (its force down to seating_force, or free) [m]:
  // unloaded_height − plate_height is the cycle's elastic rebound.
  double unloaded_height = 0.0;
  std::vector<double> porosity_profile;  // slabs of porosity_slice from z = 0 up [-]
  double porosity_above_geogrid = 0.0;   // slab of porosity_slice above the geogrid plane [-]
  double porosity_below_geogrid = 0.0;   // ... below it [-] (0 without a geogrid)
  double bond_max_tension = 0.0;         // largest tensile F̄n [N] (≥ 0)
  double bond_max_compression = 0.0;     // largest compressive |F̄n| [N] (≥ 0)
  double bond_mean_abs_force = 0.0;      // mean |F̄n| over intact bonds [N]
  int broken_bonds = 0;
  int particles_in_apertures = 0;  // aggregate spheres crossing the geogrid's mean plane
};

struct PlateTestResult {
  bool ok = true;
  std::string message;          // why the test stopped early
  std::vector<CycleRecord> cycles;
  double first_contact_height = 0.0;  // plate centre height at first contact [m]
  double plate_mass = 0.0;            // [kg]
  double pressure = 0.0;              // stop_force / plate area [Pa]
  double simulated_time = 0.0;        // [s]
  std::int64_t steps = 0;
  double wall_seconds = 0.0;
  StageTimes stage_times;  // wall seconds per step-pipeline stage, this test only
};

// Runs the test on `specimen` (its world is changed: the plate is added and the layer loaded).
// `on_cycle`, when given, sees each cycle's record as soon as it is made.
PlateTestResult RunPlateTest(PreparedSpecimen& specimen, const PlateTestOptions& options,
                             const std::function<void(const CycleRecord&)>& on_cycle = {});

}  // namespace interlock::cyclic
