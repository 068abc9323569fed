#include "study/protocols/cyclic_plate/cyclic_plate_options.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/error.h"
#include "engine/format.h"
#include "study/lab/gradation/binary_mixture.h"
#include "study/lab/gradation/packing.h"
#include "study/virtual_test/run_validity.h"

namespace interlock {
namespace {

namespace cy = interlock::cyclic;
using O = CyclicPlateOptions;
using R = OptionRange;

// {"sizes": [m, ...], "percent_passing": [%, ...]}: a general gradation (sieve_gradation.h).
void CheckSieveTable(const nlohmann::json& t, const std::string& where,
                     std::vector<ConfigIssue>* issues) {
  if (!t.is_object()) {
    issues->push_back(
        {where, t.dump(), "must be an object {\"sizes\": [...], \"percent_passing\": [...]}"});
    return;
  }
  for (const char* key : {"sizes", "percent_passing"}) {
    if (!t.contains(key) || !t.at(key).is_array()) {
      issues->push_back({where + "/" + key, t.value(key, nlohmann::json()).dump(),
                         "must be an array of numbers"});
      continue;
    }
    for (const nlohmann::json& v : t.at(key)) {
      if (!v.is_number()) issues->push_back({where + "/" + key, v.dump(), "must hold numbers"});
    }
  }
  for (const auto& [key, value] : t.items()) {
    if (key != "sizes" && key != "percent_passing") {
      issues->push_back(
          {where + "/" + key, value.dump(), "unknown key (allowed: sizes, percent_passing)"});
    }
  }
}

std::optional<gradation::SieveTable> SieveTableOf(const nlohmann::json& t) {
  if (t.is_null()) return std::nullopt;
  gradation::SieveTable table;
  for (const nlohmann::json& v : t.at("sizes")) table.sizes.push_back(v.get<double>());
  for (const nlohmann::json& v : t.at("percent_passing")) {
    table.percent_passing.push_back(v.get<double>());
  }
  return table;
}

// A list of cycle numbers must hold whole numbers (the declaration's NumberList checks the range).
void RequireWholeCycles(const std::vector<double>& cycles, const std::string& pointer,
                        std::vector<ConfigIssue>* issues) {
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    if (cycles[k] != std::floor(cycles[k]) || cycles[k] > 1e9) {
      issues->push_back({pointer + "/" + std::to_string(k), FormatNumber(cycles[k]),
                         "must be a whole cycle number"});
    }
  }
}

std::vector<int> CycleList(const std::vector<double>& cycles) {
  return std::vector<int>(cycles.begin(), cycles.end());
}

const OptionSet<CyclicAggregateOptions>& AggregateOptionSet() {
  using A = CyclicAggregateOptions;
  static const OptionSet<A> set =
      OptionSet<A>("the aggregate's linear contact (layer_specimen.h, AggregateContact)")
          .Number("density", &A::density, "kg/m^3", 2650.0, R::OpenClosed(0, 1e5), "limestone")
          .Number("normal_stiffness", &A::normal_stiffness, "N/m", 2.0e7, R::OpenClosed(0, 1e12),
                  "kn: a Hertz secant of two 14 mm limestone spheres at 500 N")
          .OptionalNumber("shear_stiffness", &A::shear_stiffness, "N/m", "normal_stiffness / 2",
                          R::OpenClosed(0, 1e12), "ks")
          .Number("friction", &A::friction, "1", 0.7, R::Closed(0, 10),
                  "μ, restored before the final settling (thesis §3.3)")
          .Number("normal_damping", &A::normal_damping, "1", 0.3, R::HalfOpen(0, 1),
                  "fraction of critical damping of the normal dashpot")
          .Number("rolling_friction", &A::rolling_friction, "1", 0.0, R::Closed(0, 10),
                  "μr of the stone's contacts from the final settling on (0: spheres roll freely)")
          .String("shear_rotation", &A::shear_rotation, "project", {"project", "rotate"},
                  "how the shear spring follows a turning contact (docs/shear-rotation.md)");
  return set;
}

const OptionSet<CyclicGiroudHanOptions>& GiroudHanOptionSet() {
  using G = CyclicGiroudHanOptions;
  static const OptionSet<G> set =
      OptionSet<G>("the Giroud & Han (2004) baseline's soil (study/lab/design_methods/giroud_han.h)")
          .Number("subgrade_cbr", &G::subgrade_cbr, "%", 1.7, R::OpenClosed(0, 100),
                  "subgrade CBR (the thesis's E = 25 MPa subgrade)")
          .Number("base_cbr", &G::base_cbr, "%", 20.0, R::OpenClosed(0, 1000),
                  "CBR of the aggregate layer")
          .Number("aperture_stability_modulus", &G::aperture_stability_modulus, "m·N/°", 0.32,
                  R::Closed(0, 10),
                  "J: BX1100's, the value Giroud & Han calibrated (Tensar gives none for TriAx)");
  return set;
}

void DeclareGradationAndGeogrid(OptionSet<O>& s) {
  s.Number("dmax_over_rib", &O::dmax_over_rib, "1", gradation::kThesisBm50DmaxOverRib,
           R::OpenClosed(0, 10), "Dmax / geogrid rib length (0.5: the thesis's BM50)")
      .Number("size_ratio", &O::size_ratio, "1", gradation::kThesisSizeRatio, R::Closed(1, 100),
              "Dmax / Dmin of the binary mixture")
      .Number("fines_mass_fraction", &O::fines_mass_fraction, "1",
              gradation::kThesisFinesMassFraction, R::Closed(0, 1),
              "mass of the fine spheres / total mass")
      .Json("sieve", &O::sieve,
            "instead of the binary mixture, a gradation {\"sizes\": [m ...], \"percent_passing\": "
            "[% ...]} sampled into spheres (sieve_gradation.h)",
            CheckSieveTable)
      .Integer("max_particles", &O::max_particles, "", 200'000, 1, 100'000'000,
               "a sieve sample needing more particles is refused")
      .Object("geogrid", &O::geogrid, GeogridOptionSet(),
              "product and bond properties, as the geogrid lab tests read them; its rib length "
              "scales Dmax")
      .Boolean("stabilized", &O::stabilized, true, "with the geogrid")
      .Boolean("twin", &O::twin, false,
               "also run the same gradation and seed without the geogrid, from the identical "
               "lower lifts, and report the benefit")
      .String("twin_compaction", &O::twin_compaction, "same_porosity",
              {"same_porosity", "same_effort"},
              "the twin compacted to the stabilized specimen's settled porosity (the thesis's "
              "one target porosity), or each to its own refusal")
      .Number("geogrid_inertia_scale", &O::geogrid_inertia_scale, "1", 0.0, R::Closed(0, 1e9),
              "selective mass scaling of the geogrid (0: (dt_aggregate / dt_geogrid)², >= 1)")
      .Number("geogrid_loading_inertia_scale", &O::geogrid_loading_inertia_scale, "1", 0.0,
              R::Closed(0, 1e9), "another geogrid scale for the loading only (0: the same)")
      .Number("aggregate_loading_inertia_scale", &O::aggregate_loading_inertia_scale, "1", 1.0,
              R::Closed(1, 1e6),
              "the aggregate's inertia (not weight) × this while loading; the geogrid's too")
      // 0.45: the rut and the cycle's course agree with 0.15 and 0.3 within the scatter of a
      // thread count's rounding; 0.6 shortens each cycle by a sixth, 0.8 is unstable
      // (docs/guide.md, "Where the cyclic test stands").
      .Number("loading_time_step_safety", &O::loading_time_step_safety, "1", 0.45,
              R::Closed(0, kMaxTimeStepFraction),
              "fraction of the critical time step while loading (0: time_step_safety)")
      .Boolean("geogrid_inert_while_loading", &O::geogrid_inert_while_loading, false,
               "diagnostic: the prepared sheet stays but its contacts carry nothing");
}

void DeclareSpecimen(OptionSet<O>& s) {
  s.Number("layer_thickness", &O::layer_thickness, "m", 0.25, R::OpenClosed(0, 10),
           "thickness of the prepared layer (thesis: 250 mm)")
      .Number("target_porosity", &O::target_porosity, "1", 0.40, R::Open(0.2, 0.7),
              "of the whole layer: sets the particle counts")
      .Number("porosity_tolerance", &O::porosity_tolerance, "1", 0.01, R::HalfOpen(0, 0.2),
              "the prepared layer is at most target_porosity + this")
      .Boolean("compact_to_refusal", &O::compact_to_refusal, true,
               "the surcharge compacts the layer until its porosity stops falling (false: only "
               "while above target + tolerance)")
      .Number("refusal_porosity_change", &O::refusal_porosity_change, "1", 5e-4, R::Open(0, 0.1),
              "refusal: the porosity fell less than this over refusal_window")
      .Number("refusal_window", &O::refusal_window, "s", 0.05, R::OpenClosed(0, 1000),
              "simulated, surcharge resting")
      .Number("compaction_porosity", &O::compaction_porosity, "1", 0.0, R::HalfOpen(0, 0.7),
              "0: none; else the compaction ends there, and must get there")
      .Number("settled_porosity_target", &O::settled_porosity_target, "1", 0.0,
              R::HalfOpen(0, 0.7),
              "0: none; else the compaction is redone until the layer at rest has this porosity")
      .Number("twin_porosity_tolerance", &O::twin_porosity_tolerance, "1", 5e-4, R::Open(0, 0.05),
              "how close a settled porosity must come to its target")
      .Integer("twin_porosity_tries", &O::twin_porosity_tries, "", 4, 1, 20,
               "compactions tried for a settled porosity target")
      .Integer("periods_x", &O::periods_x, "", 6, 1, 1000, "box length in rib lengths a")
      .Integer("periods_y", &O::periods_y, "", 3, 1, 1000, "box width in a√3 (TX190L: 0.312 m)")
      .Integer("lifts", &O::lifts, "", 4, 2, 20, "lifts the layer is poured in")
      .Integer("geogrid_lift", &O::geogrid_lift, "", 2, 1, 19,
               "the geogrid lies on this lift, where the first surcharge acts too")
      .Object("aggregate", &O::aggregate, AggregateOptionSet(), "the aggregate's linear contact")
      .Number("subgrade_stiffness", &O::subgrade_stiffness, "N/m", 4.9e6, R::OpenClosed(0, 1e12),
              "kn = ks of the subgrade wall (the thesis's; E ≈ 25 MPa, CBR 1.7)")
      .Number("subgrade_friction", &O::subgrade_friction, "1", 0.5, R::Closed(0, 10),
              "friction of the subgrade wall")
      .Number("preparation_friction", &O::preparation_friction, "1", 0.1, R::Closed(0, 10),
              "aggregate friction while lifts are poured and compacted")
      .Number("preparation_damping", &O::preparation_damping, "1", 0.3, R::Closed(0, 0.99),
              "PFC local damping during preparation")
      .Number("pour_solid_fraction", &O::pour_solid_fraction, "1", 0.3, R::OpenClosed(0.01, 0.35),
              "solid fraction of the loose cloud a lift starts as")
      .Number("surcharge_pressure", &O::surcharge_pressure, "Pa", 1e4, R::Closed(0, 1e8),
              "surcharge weight / box area")
      .Number("settle_speed", &O::settle_speed, "m/s", 0.005, R::OpenClosed(0, 10),
              "at rest: rms particle speed below this")
      .Number("max_settle_time", &O::max_settle_time, "s", 1.5, R::OpenClosed(0, 1000),
              "simulated, per pour or settle stage")
      .Number("max_compaction_time", &O::max_compaction_time, "s", 3.0, R::OpenClosed(0, 1000),
              "simulated, final surcharge stage")
      .Number("time_step_safety", &O::time_step_safety, "1", 0.3,
              R::OpenClosed(0, kMaxTimeStepFraction),
              "fraction of the critical time step while preparing (nearer 1 the integration "
              "is at its stability limit)")
      .Integer("threads", &O::threads, "", 1, 0, 1024, "OpenMP threads (0: all)");
}

void DeclareLoading(OptionSet<O>& s) {
  s.String("loading", &O::loading, "drop", {"drop", "force_pulse"},
           "drop: the plate falls under its weight until stop_force (thesis §5.3.2); force_pulse: "
           "a light guided plate is pressed by a haversine force pulse from seating_force to "
           "stop_force and back (force_pulse.h)")
      // 0.05 s: docs/cyclic-convergence.md (the rut with 0.1 s against 0.05 s).
      .Number("pulse_duration", &O::pulse_duration, "s", 0.05, R::OpenClosed(0, 100),
              "force_pulse: duration T of one pulse; the loading rate is set by it")
      .Number("pulse_plate_mass", &O::pulse_plate_mass, "kg", 5, R::OpenClosed(0, 1e6),
              "force_pulse: the plate's inertial mass (its force is the pulse, not its weight)")
      .Integer("cycles", &O::cycles, "", 500, 1, 1'000'000, "plate drops (or pulses)")
      .Number("plate_diameter", &O::plate_diameter, "m", 0.3, R::OpenClosed(0, 100),
              "the loading plate")
      .Number("plate_pebble_radius", &O::plate_pebble_radius, "m", 0.01, R::OpenClosed(0, 1),
              "radius of the plate clump's pebbles")
      .Number("plate_weight", &O::plate_weight, "N", 5e4, R::OpenClosed(0, 1e9), "the plate's weight")
      .Number("stop_force", &O::stop_force, "N", 4e4, R::OpenClosed(0, 1e9),
              "plate contact force that ends a cycle")
      .Number("plate_inertia_scale", &O::plate_inertia_scale, "1", 1.0, R::OpenClosed(0, 1),
              "the plate's inertial mass × this, its weight kept (a check)")
      .OptionalNumber("first_drop_height", &O::first_drop_height, "m", "Dmax", R::Closed(0, 10),
                      "gap below the plate at the first release")
      .Number("redrop_gap", &O::redrop_gap, "m", 5e-4, R::Closed(0, 1),
              "gap at every later release (seating_force 0)")
      .Number("max_cycle_time", &O::max_cycle_time, "s", 0.5, R::OpenClosed(0, 100),
              "simulated time a cycle may take")
      .Number("porosity_slice", &O::porosity_slice, "m", 0.025, R::OpenClosed(0, 10),
              "slab thickness of the porosity profile")
      .Boolean("guided_plate", &O::guided_plate, true,
               "the plate moves only vertically (false: the thesis's free clump)")
      .Number("unload_speed", &O::unload_speed, "m/s", 0.05, R::OpenClosed(0, 100),
              "the plate is raised at this speed after each loading")
      // Seated and damped by default: on the demo's reduced BM70 specimen, lifted off and
      // undamped the rut ran to 85-95 mm in 5-7 cycles (the plate punched through); seated and
      // damped it grows as a plate test's permanent deformation does (docs/guide.md, "Where the
      // cyclic test stands").
      .OptionalNumber("seating_force", &O::seating_force, "N", "5 % of stop_force",
                      R::Closed(0, 1e9),
                      "the plate is raised only to this force and stays seated (0: lifted free)")
      .Number("loading_damping", &O::loading_damping, "1", 0.7, R::Closed(0, 0.99),
              "PFC local damping while loading: quasi-static cycles (0: a dynamic run)")
      .NumberList("snapshot_cycles", &O::snapshot_cycles, "", R::Closed(1, 1e9),
                  "World snapshots after these cycles, in specimen_cache/snapshots-...")
      .NumberList("frame_cycles", &O::frame_cycles, "", R::Closed(0, 1e9),
                  "ParaView frames after these cycles (0: before loading), in specimen_cache")
      .Number("fit_first_cycle", &O::fit_first_cycle, "", 1.0, R::Closed(1, 1e9),
              "first cycle the rut fits use")
      .Number("extrapolate_to", &O::extrapolate_to, "", 500.0, R::Closed(1, 1e9),
              "cycle the fitted ruts are extrapolated to")
      .Object("giroud_han", &O::giroud_han, GiroudHanOptionSet(),
              "the continuum baseline: load = stop_force on the plate's radius, N = cycles")
      .String("specimen_cache", &O::specimen_cache, "", {},
              "directory of prepared specimens (\"\": none; a study sets DIR/specimens)")
      .OutsideResults()
      .Boolean("log_progress", &O::log_progress, false, "a line per stage and cycle on stderr")
      .OutsideResults();
}

// An InputError of the specimen's or the plate's validation, as an issue at its parameter.
ConfigIssue IssueOf(const InputError& e, const std::string& pointer) {
  std::string where = e.where();
  if (where.rfind("gradation/", 0) == 0) where = pointer + "/" + where.substr(10);
  if (where == "layer/thickness") where = pointer + "/layer_thickness";
  if (where == "layer/length_x") where = pointer + "/periods_x";
  if (where == "layer/length_y") where = pointer + "/periods_y";
  if (where.rfind("gradation", 0) == 0 && where.size() == 9) where = pointer;
  if (where.rfind(pointer + "/sieve", 0) != 0 && where.rfind("/", 0) != 0) {
    where = pointer + "/" + where;
  }
  return {where, e.value(), e.rule()};
}

// The rules over several options, as the preparation and the test would throw them.
void DeclareRules(OptionSet<O>& s) {
  s.Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
    if (o.twin && !o.stabilized) {
      issues->push_back({pointer + "/twin", "true",
                         "needs stabilized = true (the twin is the unstabilized case)"});
    }
    if (o.geogrid_inert_while_loading && !o.stabilized) {
      issues->push_back({pointer + "/geogrid_inert_while_loading", "true",
                         "needs stabilized = true (there is no geogrid)"});
    }
    if (o.geogrid_lift >= o.lifts) {
      issues->push_back({pointer + "/geogrid_lift", std::to_string(o.geogrid_lift),
                         fmt::format("must be <= lifts - 1 = {}", o.lifts - 1)});
    }
    RequireWholeCycles(o.snapshot_cycles, pointer + "/snapshot_cycles", issues);
    RequireWholeCycles(o.frame_cycles, pointer + "/frame_cycles", issues);
  });
  s.Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
    if (o.sieve.is_null()) return;
    const O d = CyclicPlateOptionSet().Defaults();
    for (const auto& [key, value, fallback] :
         {std::tuple{"dmax_over_rib", o.dmax_over_rib, d.dmax_over_rib},
          std::tuple{"size_ratio", o.size_ratio, d.size_ratio},
          std::tuple{"fines_mass_fraction", o.fines_mass_fraction, d.fines_mass_fraction}}) {
      if (value != fallback) {
        issues->push_back({pointer + "/" + key, FormatNumber(value),
                           "give a sieve table or the binary mixture, not both"});
      }
    }
  });
  // The specimen and the plate as the run builds them: a Dmax too large for a lift or the box,
  // a sieve sample too large, a plate wider than the box.
  s.Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
    if (!issues->empty()) return;  // an earlier rule's issue would be reported twice
    try {
      const cy::SpecimenSpec sp = SpecimenSpecOf(o);
      sp.Validate(pointer);
      const gradation::LayerBox box{sp.BoxX(), sp.BoxY(), sp.layer_thickness};
      if (sp.sieve) {
        gradation::SampleOptions sample;
        sample.max_particles = sp.max_particles;
        const double expected = gradation::ExpectedParticleCount(
            *sp.sieve, box.Volume() * (1.0 - sp.target_porosity), sample.interval_law);
        if (expected > static_cast<double>(sp.max_particles)) {
          throw InputError(pointer + "/sieve", fmt::format("{:.0f} particles", expected),
                           fmt::format("needs more particles than max_particles ({}) for this box",
                                       sp.max_particles));
        }
      } else {
        gradation::BinaryMixtureCounts(sp.mixture, box, sp.target_porosity);
      }
      PlateTestOptionsOf(o).Validate(pointer, sp.BoxX(), sp.BoxY());
    } catch (const InputError& e) {
      issues->push_back(IssueOf(e, pointer));
    }
  });
}

double ShearStiffness(const CyclicAggregateOptions& a) {
  return a.shear_stiffness.value_or(0.5 * a.normal_stiffness);
}

double SeatingForce(const O& o) { return o.seating_force.value_or(0.05 * o.stop_force); }

double FirstDropHeight(const O& o) {
  return o.first_drop_height ? *o.first_drop_height : SpecimenSpecOf(o).Dmax();
}

}  // namespace

const OptionSet<CyclicPlateOptions>& CyclicPlateOptionSet() {
  static const OptionSet<O> set = [] {
    OptionSet<O> s(
        "cyclic plate load test (thesis chapter V): a binary-mixture layer on a soft subgrade, "
        "with or without a geogrid, loaded by repeated drops of a plate; the surface rut is the "
        "answer");
    DeclareGradationAndGeogrid(s);
    DeclareSpecimen(s);
    DeclareLoading(s);
    DeclareRules(s);
    return s;
  }();
  return set;
}

void ResolveCyclicPlateOptions(CyclicPlateOptions& o) {
  o.aggregate.shear_stiffness = ShearStiffness(o.aggregate);
  o.seating_force = SeatingForce(o);
  o.first_drop_height = FirstDropHeight(o);
  ResolveGeogridOptions(o.geogrid);
}

cy::SpecimenSpec SpecimenSpecOf(const CyclicPlateOptions& o) {
  cy::SpecimenSpec s;
  s.geogrid = MakeGeogridSpecimen(o.geogrid);
  s.mixture.rib_length = s.geogrid.product.rib_length;
  s.mixture.dmax_over_rib = o.dmax_over_rib;
  s.mixture.size_ratio = o.size_ratio;
  s.mixture.fines_mass_fraction = o.fines_mass_fraction;
  s.sieve = SieveTableOf(o.sieve);
  s.max_particles = o.max_particles;
  s.stabilized = o.stabilized;
  s.geogrid_inertia_scale = o.geogrid_inertia_scale;
  s.layer_thickness = o.layer_thickness;
  s.target_porosity = o.target_porosity;
  s.porosity_tolerance = o.porosity_tolerance;
  s.compaction_porosity = o.compaction_porosity;
  s.compaction_stop_porosity = 0.0;  // not an option: the twin's match proposes these stops
  s.compact_to_refusal = o.compact_to_refusal;
  s.refusal_porosity_change = o.refusal_porosity_change;
  s.refusal_window = o.refusal_window;
  s.settled_porosity_target = o.settled_porosity_target;
  s.settled_porosity_tolerance = o.twin_porosity_tolerance;
  s.settled_porosity_tries = o.twin_porosity_tries;
  s.periods_x = o.periods_x;
  s.periods_y = o.periods_y;
  s.lifts = o.lifts;
  s.geogrid_lift = o.geogrid_lift;
  cy::AggregateContact& c = s.aggregate;
  c.density = o.aggregate.density;
  c.normal_stiffness = o.aggregate.normal_stiffness;
  c.shear_stiffness = ShearStiffness(o.aggregate);
  c.friction = o.aggregate.friction;
  c.normal_damping = o.aggregate.normal_damping;
  c.rolling_friction = o.aggregate.rolling_friction;
  c.shear_rotation =
      o.aggregate.shear_rotation == "rotate" ? ShearRotation::kRotate : ShearRotation::kProject;
  s.subgrade_stiffness = o.subgrade_stiffness;
  s.subgrade_friction = o.subgrade_friction;
  s.preparation_friction = o.preparation_friction;
  s.preparation_damping = o.preparation_damping;
  s.pour_solid_fraction = o.pour_solid_fraction;
  s.surcharge_pressure = o.surcharge_pressure;
  s.settle_speed = o.settle_speed;
  s.max_settle_time = o.max_settle_time;
  s.max_compaction_time = o.max_compaction_time;
  s.time_step_safety = o.time_step_safety;
  s.threads = o.threads;
  return s;
}

cy::PlateTestOptions PlateTestOptionsOf(const CyclicPlateOptions& o) {
  cy::PlateTestOptions l;
  l.loading = o.loading == "force_pulse" ? cy::PlateLoading::kForcePulse : cy::PlateLoading::kDrop;
  l.pulse_duration = o.pulse_duration;
  l.pulse_plate_mass = o.pulse_plate_mass;
  l.aggregate_density = o.aggregate.density;
  l.cycles = o.cycles;
  l.plate_diameter = o.plate_diameter;
  l.plate_pebble_radius = o.plate_pebble_radius;
  l.plate_weight = o.plate_weight;
  l.stop_force = o.stop_force;
  l.plate_inertia_scale = o.plate_inertia_scale;
  l.first_drop_height = FirstDropHeight(o);
  l.redrop_gap = o.redrop_gap;
  l.max_cycle_time = o.max_cycle_time;
  l.porosity_slice = o.porosity_slice;
  l.guided = o.guided_plate;
  l.unload_speed = o.unload_speed;
  l.seating_force = SeatingForce(o);
  l.local_damping = o.loading_damping;
  l.snapshot_cycles = CycleList(o.snapshot_cycles);
  l.frame_cycles = CycleList(o.frame_cycles);
  return l;
}

design_methods::GiroudHanInput GiroudHanInputOf(const CyclicPlateOptions& o) {
  design_methods::GiroudHanInput gh;
  gh.subgrade_cbr = o.giroud_han.subgrade_cbr;
  gh.base_cbr = o.giroud_han.base_cbr;
  gh.aperture_stability_modulus = o.giroud_han.aperture_stability_modulus;
  gh.load = o.stop_force;
  gh.contact_radius = 0.5 * o.plate_diameter;
  gh.passes = o.cycles;
  return gh;
}

}  // namespace interlock
