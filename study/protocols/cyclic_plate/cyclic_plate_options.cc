#include "study/protocols/cyclic_plate/cyclic_plate_options.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/error.h"
#include "study/lab/gradation/packing.h"
#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/parameter_reader.h"
#include "study/virtual_test/run_validity.h"

namespace interlock {
namespace {

namespace cy = interlock::cyclic;

// A nested object read by its own reader (its keys checked against what it reads).
const nlohmann::json& Nested(const nlohmann::json& p, const std::string& key) {
  static const nlohmann::json empty = nlohmann::json::object();
  return p.is_object() && p.contains(key) ? p.at(key) : empty;
}

// An optional array of cycle numbers >= `first` under `key`.
std::vector<int> ReadCycleList(ParameterReader& r, const nlohmann::json& p, const std::string& key,
                               int first, const std::string& what) {
  std::vector<int> cycles;
  r.Allow(key);
  if (!r.Has(key)) return cycles;
  const nlohmann::json& list = p.at(key);
  if (!list.is_array()) {
    r.Issue(key, list.dump(), "must be an array of " + what);
    return cycles;
  }
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (!list[k].is_number_integer() || list[k].get<long long>() < first) {
      r.Issue(key + "/" + std::to_string(k), list[k].dump(),
              "must be an integer >= " + std::to_string(first));
    } else {
      cycles.push_back(list[k].get<int>());
    }
  }
  return cycles;
}

}  // namespace

CyclicPlateOptions ReadCyclicPlateOptions(const nlohmann::json& p, const std::string& pointer,
                                          std::vector<ConfigIssue>* issues) {
  CyclicPlateOptions o;
  cy::SpecimenSpec& s = o.specimen;
  ParameterReader r(p, pointer, issues);
  // The geogrid first: its rib length scales the gradation.
  r.Allow("geogrid");
  {
    ParameterReader g(Nested(p, "geogrid"), pointer + "/geogrid", issues);
    s.geogrid = ReadGeogridSpecimen(g);
    g.RejectUnknownKeys();
  }
  s.mixture.rib_length = s.geogrid.product.rib_length;
  s.mixture.dmax_over_rib = r.Positive("dmax_over_rib", 0.5, 10.0);
  s.mixture.size_ratio = r.Number("size_ratio", 2.1, 1.0, 100.0);
  s.mixture.fines_mass_fraction = r.Number("fines_mass_fraction", 0.4, 0.0, 1.0);
  r.Allow("sieve");
  if (r.Has("sieve")) {
    // {"sizes": [m, ...], "percent_passing": [%, ...]}: a general gradation.
    const nlohmann::json& t = p.at("sieve");
    const std::string where = pointer + "/sieve";
    gradation::SieveTable table;
    bool ok = t.is_object();
    if (ok) {
      for (const char* key : {"sizes", "percent_passing"}) {
        if (!t.contains(key) || !t.at(key).is_array()) {
          if (issues)
            issues->push_back({where + "/" + key, t.value(key, nlohmann::json()).dump(),
                               "must be an array of numbers"});
          ok = false;
          continue;
        }
        for (const nlohmann::json& v : t.at(key)) {
          if (!v.is_number()) {
            if (issues) issues->push_back({where + "/" + key, v.dump(), "must hold numbers"});
            ok = false;
          } else {
            (std::string(key) == "sizes" ? table.sizes : table.percent_passing)
                .push_back(v.get<double>());
          }
        }
      }
      for (const auto& [key, value] : t.items()) {
        if (key != "sizes" && key != "percent_passing" && issues) {
          issues->push_back(
              {where + "/" + key, value.dump(), "unknown key (allowed: sizes, percent_passing)"});
        }
      }
    } else if (issues) {
      issues->push_back(
          {where, t.dump(), "must be an object {\"sizes\": [...], \"percent_passing\": [...]}"});
    }
    for (const char* key : {"dmax_over_rib", "size_ratio", "fines_mass_fraction"}) {
      if (r.Has(key))
        r.Issue(key, p.at(key).dump(), "give a sieve table or the binary mixture, not both");
    }
    if (ok) s.sieve = table;
  }
  s.max_particles = r.Integer("max_particles", 200'000, 1, 100'000'000);
  s.stabilized = r.Boolean("stabilized", true);
  o.twin = r.Boolean("twin", false);
  {
    const std::string mode = r.String("twin_compaction", "same_porosity");
    if (mode != "same_porosity" && mode != "same_effort") {
      r.Issue("twin_compaction", "\"" + mode + "\"",
              "must be \"same_porosity\" or \"same_effort\"");
    }
    o.twin_same_porosity = mode != "same_effort";
  }
  if (o.twin && !s.stabilized) {
    r.Issue("twin", "true", "needs stabilized = true (the twin is the unstabilized case)");
  }
  s.geogrid_inertia_scale = r.Number("geogrid_inertia_scale", 0.0, 0.0, 1e9);
  s.layer_thickness = r.Positive("layer_thickness", s.layer_thickness, 10.0);
  s.target_porosity = r.Number("target_porosity", s.target_porosity, 0.2, 0.7, true);
  s.porosity_tolerance = r.Number("porosity_tolerance", s.porosity_tolerance, 0.0, 0.2);
  s.compaction_porosity = r.Number("compaction_porosity", 0.0, 0.0, 0.7);
  s.compact_to_refusal = r.Boolean("compact_to_refusal", s.compact_to_refusal);
  s.refusal_porosity_change =
      r.Number("refusal_porosity_change", s.refusal_porosity_change, 0.0, 0.1, true);
  s.refusal_window = r.Positive("refusal_window", s.refusal_window, 1000.0);
  s.settled_porosity_target = r.Number("settled_porosity_target", 0.0, 0.0, 0.7);
  s.settled_porosity_tolerance =
      r.Number("twin_porosity_tolerance", s.settled_porosity_tolerance, 0.0, 0.05, true);
  s.settled_porosity_tries = r.Integer("twin_porosity_tries", s.settled_porosity_tries, 1, 20);
  s.periods_x = r.Integer("periods_x", s.periods_x, 1, 1000);
  s.periods_y = r.Integer("periods_y", s.periods_y, 1, 1000);
  s.lifts = r.Integer("lifts", s.lifts, 2, 20);
  s.geogrid_lift = r.Integer("geogrid_lift", s.geogrid_lift, 1, 19);
  {
    ParameterReader a(Nested(p, "aggregate"), pointer + "/aggregate", issues);
    cy::AggregateContact& c = s.aggregate;
    c.density = a.Positive("density", c.density, 1e5);
    c.normal_stiffness = a.Positive("normal_stiffness", c.normal_stiffness, 1e12);
    c.shear_stiffness = a.Positive("shear_stiffness", 0.5 * c.normal_stiffness, 1e12);
    c.friction = a.Number("friction", c.friction, 0.0, 10.0);
    c.normal_damping = a.DampingRatio("normal_damping", c.normal_damping);
    c.rolling_friction = a.Number("rolling_friction", c.rolling_friction, 0.0, 10.0);
    const std::string rotation = a.String("shear_rotation", "project");
    if (rotation != "project" && rotation != "rotate") {
      a.Issue("shear_rotation", "\"" + rotation + "\"", "must be \"project\" or \"rotate\"");
    }
    c.shear_rotation = rotation == "rotate" ? ShearRotation::kRotate : ShearRotation::kProject;
    a.RejectUnknownKeys();
  }
  r.Allow("aggregate");
  s.subgrade_stiffness = r.Positive("subgrade_stiffness", s.subgrade_stiffness, 1e12);
  s.subgrade_friction = r.Number("subgrade_friction", s.subgrade_friction, 0.0, 10.0);
  s.preparation_friction = r.Number("preparation_friction", s.preparation_friction, 0.0, 10.0);
  s.preparation_damping = r.Number("preparation_damping", s.preparation_damping, 0.0, 0.99);
  s.pour_solid_fraction = r.Number("pour_solid_fraction", s.pour_solid_fraction, 0.01, 0.35, true);
  s.surcharge_pressure = r.Number("surcharge_pressure", s.surcharge_pressure, 0.0, 1e8);
  s.settle_speed = r.Positive("settle_speed", s.settle_speed, 10.0);
  s.max_settle_time = r.Positive("max_settle_time", s.max_settle_time, 1000.0);
  s.max_compaction_time = r.Positive("max_compaction_time", s.max_compaction_time, 1000.0);
  s.time_step_safety = ReadTimeStepFraction(r, "time_step_safety", s.time_step_safety);
  s.threads = r.Integer("threads", 1, 0, 1024);

  cy::PlateTestOptions& l = o.plate;
  l.cycles = r.Integer("cycles", l.cycles, 1, 1'000'000);
  l.plate_diameter = r.Positive("plate_diameter", l.plate_diameter, 100.0);
  l.plate_pebble_radius = r.Positive("plate_pebble_radius", l.plate_pebble_radius, 1.0);
  l.plate_weight = r.Positive("plate_weight", l.plate_weight, 1e9);
  l.stop_force = r.Positive("stop_force", l.stop_force, 1e9);
  l.plate_inertia_scale = r.Number("plate_inertia_scale", l.plate_inertia_scale, 0.0, 1.0, true);
  l.first_drop_height = r.Number("first_drop_height", s.Dmax(), 0.0, 10.0);
  l.redrop_gap = r.Number("redrop_gap", l.redrop_gap, 0.0, 1.0);
  l.max_cycle_time = r.Positive("max_cycle_time", l.max_cycle_time, 100.0);
  l.porosity_slice = r.Positive("porosity_slice", l.porosity_slice, 10.0);
  l.guided = r.Boolean("guided_plate", l.guided);
  l.unload_speed = r.Positive("unload_speed", l.unload_speed, 100.0);
  // Defaults: the plate stays seated (5 % of the stop force) and the loading is quasi-static
  // (local damping 0.7). Measured on the demo's reduced BM70 specimen (docs/guide.md, "Where the
  // cyclic test stands"): lifted off and undamped, the rut ran to 85-95 mm in 5-7 cycles and
  // stayed there (the plate punched through); seated and damped it grows as a plate test's
  // permanent deformation does, 7.6 -> 21 mm over 10 cycles with the geogrid, 1.9 -> 40 mm
  // without.
  l.seating_force = r.Number("seating_force", 0.05 * l.stop_force, 0.0, 1e9);
  l.local_damping = r.Number("loading_damping", 0.7, 0.0, 0.99);
  l.snapshot_cycles = ReadCycleList(r, p, "snapshot_cycles", 1, "cycle numbers");
  l.frame_cycles = ReadCycleList(r, p, "frame_cycles", 0, "cycle numbers (0: before loading)");
  o.fit_first_cycle = r.Number("fit_first_cycle", o.fit_first_cycle, 1.0, 1e9);
  o.extrapolate_to = r.Number("extrapolate_to", o.extrapolate_to, 1.0, 1e9);
  o.specimen_cache = r.String("specimen_cache", "");
  o.log_progress = r.Boolean("log_progress", false);
  o.loading_inertia_scale = r.Number("geogrid_loading_inertia_scale", 0.0, 0.0, 1e9);
  o.aggregate_loading_inertia_scale =
      r.Number("aggregate_loading_inertia_scale", o.aggregate_loading_inertia_scale, 1.0, 1e6);
  o.loading_time_step_safety = ReadTimeStepFraction(r, "loading_time_step_safety",
                                                    o.loading_time_step_safety, true);
  o.geogrid_inert_while_loading = r.Boolean("geogrid_inert_while_loading", false);
  if (o.geogrid_inert_while_loading && !s.stabilized) {
    r.Issue("geogrid_inert_while_loading", "true", "needs stabilized = true (there is no geogrid)");
  }
  {
    ParameterReader g(Nested(p, "giroud_han"), pointer + "/giroud_han", issues);
    design_methods::GiroudHanInput& gh = o.giroud_han;
    gh.subgrade_cbr = g.Positive("subgrade_cbr", gh.subgrade_cbr, 100.0);
    gh.base_cbr = g.Positive("base_cbr", gh.base_cbr, 1000.0);
    gh.aperture_stability_modulus = g.Number("aperture_stability_modulus", 0.32, 0.0, 10.0);
    g.RejectUnknownKeys();
    gh.load = l.stop_force;
    gh.contact_radius = 0.5 * l.plate_diameter;
    gh.passes = l.cycles;
  }
  r.Allow("giroud_han");
  r.RejectUnknownKeys();

  // Cross-field rules, as the preparation and the test would throw them.
  auto record = [&](const InputError& e) {
    std::string where = e.where();
    if (where.rfind("gradation/", 0) == 0) where = pointer + "/" + where.substr(10);
    if (where == "layer/thickness") where = pointer + "/layer_thickness";
    if (where == "layer/length_x") where = pointer + "/periods_x";
    if (where == "layer/length_y") where = pointer + "/periods_y";
    if (where.rfind("gradation", 0) == 0 && where.size() == 9) where = pointer;
    if (where.rfind(pointer + "/sieve", 0) != 0 && where.rfind("/", 0) != 0)
      where = pointer + "/" + where;
    if (issues) issues->push_back({where, e.value(), e.rule()});
  };
  try {
    s.Validate(pointer);
    gradation::LayerBox box{s.BoxX(), s.BoxY(), s.layer_thickness};
    if (s.sieve) {
      gradation::SampleOptions sample;
      sample.max_particles = s.max_particles;
      const double expected = gradation::ExpectedParticleCount(
          *s.sieve, box.Volume() * (1.0 - s.target_porosity), sample.interval_law);
      if (expected > static_cast<double>(s.max_particles)) {
        throw InputError(pointer + "/sieve", fmt::format("{:.0f} particles", expected),
                         fmt::format("needs more particles than max_particles ({}) for this box",
                                     s.max_particles));
      }
    } else {
      gradation::BinaryMixtureCounts(s.mixture, box, s.target_porosity);
    }
    l.Validate(pointer, s.BoxX(), s.BoxY());
  } catch (const InputError& e) {
    record(e);
  }
  return o;
}

}  // namespace interlock
