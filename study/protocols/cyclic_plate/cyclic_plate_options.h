// The cyclic plate test's options (the JSON object under /test/parameters), declared once in
// CyclicPlateOptionSet() (cyclic_plate_options.cc): each option's name, SI unit, default (or the
// rule that computes it), range or choices and meaning. `interlock describe cyclic_plate` prints
// that declaration; nothing else holds a default. The struct's fields have no initializers:
// Defaults() and Read() fill them.
//
// The run needs the options as the specimen, the plate and the Giroud & Han baseline take them:
// SpecimenSpecOf, PlateTestOptionsOf and GiroudHanInputOf build those typed pieces from the read
// and resolved options (the only code that maps options to the protocol's parts).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/lab/design_methods/giroud_han.h"
#include "study/protocols/cyclic_plate/layer_specimen.h"
#include "study/protocols/cyclic_plate/plate_load.h"
#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/option_set.h"

namespace interlock {

// The aggregate's linear contact ("aggregate": {...}); why these values: layer_specimen.h,
// AggregateContact.
struct CyclicAggregateOptions {
  double density;                        // [kg/m³]
  double normal_stiffness;               // kn [N/m]
  std::optional<double> shear_stiffness;  // ks [N/m]; absent: normal_stiffness / 2
  double friction;                       // μ [-]
  double normal_damping;                 // fraction of critical [-]
  double rolling_friction;               // μr [-]
  std::string shear_rotation;            // "project" or "rotate"
};

// The continuum baseline's soil ("giroud_han": {...}); the load, radius and passes come from the
// plate and the cycles.
struct CyclicGiroudHanOptions {
  double subgrade_cbr;                // [%]
  double base_cbr;                    // [%]
  double aperture_stability_modulus;  // J [m·N/°]
};

// Everything one cyclic plate test runs with, as declared (units in the declaration).
struct CyclicPlateOptions {
  // Gradation: the binary mixture, or a sieve table instead.
  double dmax_over_rib;
  double size_ratio;
  double fines_mass_fraction;
  nlohmann::json sieve;  // null, or {"sizes": [m ...], "percent_passing": [% ...]}
  int max_particles;
  // Geogrid.
  GeogridOptions geogrid;
  bool stabilized;
  bool twin;
  std::string twin_compaction;  // "same_porosity" or "same_effort"
  double geogrid_inertia_scale;
  double geogrid_loading_inertia_scale;
  double aggregate_loading_inertia_scale;
  double loading_time_step_safety;
  bool geogrid_inert_while_loading;
  // Specimen.
  double layer_thickness;
  double target_porosity;
  double porosity_tolerance;
  bool compact_to_refusal;
  double refusal_porosity_change;
  double refusal_window;
  double compaction_porosity;
  double settled_porosity_target;
  double twin_porosity_tolerance;
  int twin_porosity_tries;
  int periods_x;
  int periods_y;
  int lifts;
  int geogrid_lift;
  CyclicAggregateOptions aggregate;
  double subgrade_stiffness;
  double subgrade_friction;
  double preparation_friction;
  double preparation_damping;
  double pour_solid_fraction;
  double surcharge_pressure;
  double settle_speed;
  double max_settle_time;
  double max_compaction_time;
  double time_step_safety;
  int threads;
  // Loading.
  std::string loading;  // "drop" or "force_pulse"
  double pulse_duration;
  double pulse_plate_mass;
  int cycles;
  double plate_diameter;
  double plate_pebble_radius;
  double plate_weight;
  double stop_force;
  double plate_inertia_scale;
  std::optional<double> first_drop_height;  // absent: Dmax
  double redrop_gap;
  double max_cycle_time;
  double porosity_slice;
  bool guided_plate;
  double unload_speed;
  std::optional<double> seating_force;  // absent: 5 % of stop_force
  double loading_damping;
  std::vector<double> snapshot_cycles;  // whole numbers (a rule checks)
  std::vector<double> frame_cycles;     // whole numbers (a rule checks)
  // Rut fits and the continuum baseline.
  double fit_first_cycle;
  double extrapolate_to;
  CyclicGiroudHanOptions giroud_han;
  // Run.
  std::string specimen_cache;
  bool log_progress;
};

// The declaration (a function-local static).
const OptionSet<CyclicPlateOptions>& CyclicPlateOptionSet();

// Fills the computed defaults (shear_stiffness, first_drop_height, seating_force) of options
// read without issues.
void ResolveCyclicPlateOptions(CyclicPlateOptions& options);

// The typed pieces, from options read without issues (resolved or not: a computed default still
// unset is computed here, by the same rule as Resolve's).
cyclic::SpecimenSpec SpecimenSpecOf(const CyclicPlateOptions& options);
cyclic::PlateTestOptions PlateTestOptionsOf(const CyclicPlateOptions& options);
design_methods::GiroudHanInput GiroudHanInputOf(const CyclicPlateOptions& options);

}  // namespace interlock
