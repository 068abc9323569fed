#include "study/virtual_tests/cyclic_plate_test.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <thread>
#include <unistd.h>

#include "engine/error.h"
#include "study/cyclic/layer_specimen.h"
#include "study/cyclic/plate_load.h"
#include "study/cyclic/rut_fit.h"
#include "study/design_methods/giroud_han.h"
#include "study/gradation/packing.h"
#include "study/store/sha256.h"
#include "study/virtual_tests/parameter_reader.h"

namespace interlock {
namespace {

namespace cy = interlock::cyclic;

struct CyclicOptions {
  cy::SpecimenSpec specimen;
  cy::PlateTestOptions plate;
  bool twin = false;
  double fit_first_cycle = 1.0;
  double extrapolate_to = 500.0;
  std::string specimen_cache;
  bool log_progress = false;
  double loading_inertia_scale = 0.0;  // geogrid inertia scale while loading; 0: preparation's
  double aggregate_loading_inertia_scale = 1.0;  // aggregate inertia scale while loading
  // Fraction of the critical step while loading (0: the preparation's time_step_safety). 0.45:
  // the rut and the cycle's course agree with 0.15 and 0.3 within the scatter of a thread
  // count's rounding; 0.6 shortens each cycle by a sixth, 0.8 is unstable (README, "Where the
  // cyclic test stands").
  double loading_time_step_safety = 0.45;
  bool geogrid_inert_while_loading = false;  // the sheet stays but touches nothing (diagnostic)
  // The twin's compaction: to the porosity the stabilized specimen's compaction ended at (the
  // thesis's rule, one target porosity for both cases), or to its own refusal (the same effort).
  bool twin_same_porosity = true;
  design_methods::GiroudHanInput giroud_han;  // load and radius filled from the plate
};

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

CyclicOptions Read(const nlohmann::json& p, const std::string& pointer,
                   std::vector<ConfigIssue>* issues) {
  CyclicOptions o;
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
          if (issues) issues->push_back({where + "/" + key, t.value(key, nlohmann::json()).dump(),
                                         "must be an array of numbers"});
          ok = false;
          continue;
        }
        for (const nlohmann::json& v : t.at(key)) {
          if (!v.is_number()) {
            if (issues) issues->push_back({where + "/" + key, v.dump(), "must hold numbers"});
            ok = false;
          } else {
            (std::string(key) == "sizes" ? table.sizes : table.percent_passing).push_back(v.get<double>());
          }
        }
      }
      for (const auto& [key, value] : t.items()) {
        if (key != "sizes" && key != "percent_passing" && issues) {
          issues->push_back({where + "/" + key, value.dump(), "unknown key (allowed: sizes, percent_passing)"});
        }
      }
    } else if (issues) {
      issues->push_back({where, t.dump(), "must be an object {\"sizes\": [...], \"percent_passing\": [...]}"});
    }
    for (const char* key : {"dmax_over_rib", "size_ratio", "fines_mass_fraction"}) {
      if (r.Has(key)) r.Issue(key, p.at(key).dump(), "give a sieve table or the binary mixture, not both");
    }
    if (ok) s.sieve = table;
  }
  s.max_particles = r.Integer("max_particles", 200'000, 1, 100'000'000);
  s.stabilized = r.Boolean("stabilized", true);
  o.twin = r.Boolean("twin", false);
  {
    const std::string mode = r.String("twin_compaction", "same_porosity");
    if (mode != "same_porosity" && mode != "same_effort") {
      r.Issue("twin_compaction", "\"" + mode + "\"", "must be \"same_porosity\" or \"same_effort\"");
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
    c.shear_stiffness = a.Number("shear_stiffness", 0.5 * c.normal_stiffness, 0.0, 1e12);
    c.friction = a.Number("friction", c.friction, 0.0, 10.0);
    c.normal_damping = a.Number("normal_damping", c.normal_damping, 0.0, 1.0);
    c.rolling_friction = a.Number("rolling_friction", c.rolling_friction, 0.0, 10.0);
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
  s.time_step_safety = r.Positive("time_step_safety", s.time_step_safety, 1.0);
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
  // (local damping 0.7). Measured on the demo's reduced BM70 specimen (README, "Where the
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
  o.loading_time_step_safety = r.Number("loading_time_step_safety", o.loading_time_step_safety, 0.0, 1.0);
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
    if (where.rfind(pointer + "/sieve", 0) != 0 && where.rfind("/", 0) != 0) where = pointer + "/" + where;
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

// The Giroud & Han (2004) ruts for this layer, load and plate, with and without the geogrid, at
// N = cycles and N = extrapolate_to. Empty where the method has no answer for the input.
std::map<std::string, double> GiroudHanFigures(const CyclicOptions& o) {
  namespace dm = design_methods;
  std::map<std::string, double> out;
  const double h = o.specimen.layer_thickness;
  for (const auto& [suffix, passes] : {std::pair{"", static_cast<double>(o.plate.cycles)},
                                       std::pair{"_extrapolated", o.extrapolate_to}}) {
    dm::GiroudHanInput in = o.giroud_han;
    in.passes = passes;
    try {
      const dm::GiroudHanInput bare = dm::Unreinforced(in);
      const dm::GiroudHanInput grid = dm::WithGeogrid(in, in.aperture_stability_modulus);
      out[std::string("giroud_han_rut_unstabilized") + suffix] = dm::PredictedRut(bare, h);
      out[std::string("giroud_han_rut") + suffix] =
          dm::PredictedRut(o.specimen.stabilized ? grid : bare, h);
    } catch (const std::exception&) {
      // Outside the method's domain: no figure rather than a wrong one.
    }
  }
  return out;
}

TimeSeries Series(const std::string& name, const std::string& x_label, const std::string& y_label) {
  TimeSeries t;
  t.name = name;
  t.x_label = x_label;
  t.y_label = y_label;
  return t;
}

// Fits and reports the rut curve of one case under `prefix` ("rut" or "rut_unstabilized").
void ReportFits(const std::vector<double>& cycles, const std::vector<double>& rut,
                const CyclicOptions& o, const std::string& prefix, TestOutcome& out) {
  const cy::RutFit power = cy::FitPowerLaw(cycles, rut, o.fit_first_cycle);
  const cy::RutFit log = cy::FitLogarithmic(cycles, rut, o.fit_first_cycle);
  if (power.ok) {
    out.metrics[prefix + "_power_a"] = power.a;
    out.metrics[prefix + "_power_b"] = power.b;
    out.metrics[prefix + "_power_r2"] = power.r_squared;
    out.metrics[prefix + "_power_extrapolated"] = power.Predict(o.extrapolate_to);
  }
  if (log.ok) {
    out.metrics[prefix + "_log_a"] = log.a;
    out.metrics[prefix + "_log_b"] = log.b;
    out.metrics[prefix + "_log_r2"] = log.r_squared;
    out.metrics[prefix + "_log_extrapolated"] = log.Predict(o.extrapolate_to);
  }
}

struct CaseResult {
  cy::PreparedSpecimen specimen;
  cy::PlateTestResult test;
  std::vector<double> cycles, rut;
};

CaseResult RunCase(const CyclicOptions& o, const cy::SpecimenSpec& spec, std::uint64_t seed,
                   const std::string& cache, const std::string& run_key) {
  std::function<void(const std::string&)> log;
  if (o.log_progress) log = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
  CaseResult c{cy::PrepareSpecimen(spec, seed, cache, log), {}, {}, {}};
  cy::PlateTestOptions plate = o.plate;
  if (!plate.frame_cycles.empty() && !cache.empty()) {
    plate.frame_stem = cache + fmt::format("/frames-{}-seed{}-{}", run_key, seed,
                                           spec.stabilized ? "stabilized" : "unstabilized");
  }
  if (!plate.snapshot_cycles.empty() && !cache.empty()) {
    plate.snapshot_dir = cache + fmt::format("/snapshots-seed{}-{}", seed,
                                             spec.stabilized ? "stabilized" : "unstabilized");
  }
  std::function<void(const cy::CycleRecord&)> on_cycle;
  if (o.log_progress) {
    on_cycle = [](const cy::CycleRecord& r) {
      fmt::print(stderr,
                 "[cycle {}] rut {:.3f} mm, peak {:.0f} N, {:.4f} s simulated ({:.4f} s unloading)\n",
                 r.cycle, 1e3 * r.rut, r.peak_force, r.duration, r.unload_duration);
    };
  }
  // Mass scaling for the loading. The aggregate's inertia (not its weight) scaled by s lengthens
  // the step by √s while the cycle's duration, set by the plate's own mass and weight, stays the
  // same: a quasi-static cycle costs √s times fewer steps. The geogrid's scale follows, so that
  // it still does not set the step. The check that neither changes the rut: README, "Where the
  // cyclic test stands".
  const double aggregate_scale = o.aggregate_loading_inertia_scale;
  if (aggregate_scale != 1.0) c.specimen.world.SetInertiaScale(cy::kAggregateGroup, aggregate_scale);
  if ((o.loading_inertia_scale > 0.0 || aggregate_scale != 1.0) && c.specimen.geogrid_spheres > 0) {
    const double geogrid_scale =
        (o.loading_inertia_scale > 0.0 ? o.loading_inertia_scale : c.specimen.geogrid_inertia_scale) *
        aggregate_scale;
    c.specimen.world.SetInertiaScale(cy::kGeogridGroup, geogrid_scale);
    c.specimen.geogrid_inertia_scale = geogrid_scale;
  }
  // The loading's time step: the specimen is prepared (and cached) at time_step_safety, and
  // may be loaded at another fraction of the same critical step; the convergence check in the
  // time step is in docs/cyclic-test-log.md.
  if (o.loading_time_step_safety > 0.0) {
    c.specimen.world.SetTimeStepSafety(o.loading_time_step_safety);
  }
  if (o.geogrid_inert_while_loading && c.specimen.geogrid_spheres > 0) {
    // The stabilized specimen's packing without its reinforcement: the sheet stays where it is
    // (so the voids it left stay too) but stones and plate pass through it. Separates what the
    // geogrid does from what its presence did to the preparation.
    for (MaterialId m : {cy::kAggregateMaterial, cy::kSteelMaterial}) {
      c.specimen.world.SetPairInteraction(cy::kGeogridMaterial, m, false);
    }
  }
  c.test = cy::RunPlateTest(c.specimen, plate, on_cycle);
  if (o.log_progress) {
    // Where the loading's time went, for speed work (docs/cyclic-test-log.md):
    // the wall seconds of each pipeline stage in this case's loading.
    const StageTimes& st = c.test.stage_times;
    std::string stages;
    for (int k = 0; k < static_cast<int>(Stage::kCount); ++k) {
      stages += fmt::format(" {} {:.1f} s,", kStageNames[k], st.seconds[k]);
    }
    fmt::print(stderr,
               "[loading] {} cycles, {} steps in {:.1f} s ({:.3g} steps/s, {} neighbour "
               "rebuilds):{} other {:.1f} s\n",
               c.test.cycles.size(), c.test.steps, c.test.wall_seconds,
               c.test.steps / std::max(c.test.wall_seconds, 1e-9), st.neighbor_rebuilds,
               stages.substr(0, stages.size() - 1), c.test.wall_seconds - st.Total());
  }
  c.specimen.time_step = c.specimen.world.time_step();
  for (const cy::CycleRecord& r : c.test.cycles) {
    c.cycles.push_back(r.cycle);
    c.rut.push_back(r.rut);
  }
  return c;
}

}  // namespace

std::vector<ConfigIssue> CyclicPlateTest::Check(const nlohmann::json& parameters,
                                                const std::string& pointer) const {
  std::vector<ConfigIssue> issues;
  Read(parameters, pointer, &issues);
  return issues;
}

std::vector<std::string> CyclicPlateTest::Metrics() const {
  return {"rut", "cycles_run", "rut_power_a", "rut_power_b", "rut_power_r2",
          "rut_power_extrapolated", "rut_log_a", "rut_log_b", "rut_log_r2",
          "rut_log_extrapolated", "rut_unstabilized", "rut_unstabilized_power_extrapolated",
          "rut_unstabilized_log_extrapolated", "geogrid_benefit", "geogrid_benefit_extrapolated",
          "plate_pressure", "peak_force_mean", "layer_porosity", "layer_porosity_unstabilized",
          "porosity_before_compaction", "compaction_time", "porosity_lift_1",
          "porosity_lift_2", "porosity_lift_3", "porosity_lift_4", "surface_height",
          "coarse_count", "fine_count", "coarse_diameter", "fine_diameter", "geogrid_spheres",
          "geogrid_inertia_scale", "time_step", "bond_max_tension", "bond_max_compression",
          "broken_bonds", "particles_in_apertures", "preparation_seconds", "loading_seconds",
          "specimen_from_cache", "giroud_han_rut", "giroud_han_rut_unstabilized",
          "giroud_han_rut_extrapolated", "giroud_han_rut_unstabilized_extrapolated"};
}

std::vector<std::string> CyclicPlateTest::Estimates() const {
  return {"estimated_particles", "estimated_fines", "estimated_coarse",
          "estimated_time_step", "estimated_cost", "giroud_han_rut",
          "giroud_han_rut_unstabilized", "giroud_han_rut_extrapolated",
          "giroud_han_rut_unstabilized_extrapolated"};
}

namespace {

// The smallest particle diameter the specimen's gradation holds [m]: the binary mixture's
// fines, or a sieve table's largest size still at 0 % passing (where its curve starts).
double SmallestDiameter(const cy::SpecimenSpec& s) {
  if (!s.sieve) return s.mixture.FineDiameter();
  const gradation::SieveTable& t = *s.sieve;
  double smallest = t.sizes.front();
  for (std::size_t i = 0; i < t.sizes.size() && t.percent_passing[i] <= 0.0; ++i) {
    smallest = t.sizes[i];
  }
  return smallest;
}

}  // namespace

std::map<std::string, double> CyclicPlateTest::Estimate(const nlohmann::json& parameters) const {
  std::vector<ConfigIssue> issues;
  const CyclicOptions o = Read(parameters, "/test/parameters", &issues);
  std::map<std::string, double> out = GiroudHanFigures(o);
  const cy::SpecimenSpec& s = o.specimen;
  try {
    const gradation::LayerBox box{s.BoxX(), s.BoxY(), s.layer_thickness};
    if (s.sieve) {
      out["estimated_particles"] = gradation::ExpectedParticleCount(
          *s.sieve, box.Volume() * (1.0 - s.target_porosity), gradation::SampleOptions{}.interval_law);
    } else {
      // The aggregate the layer will hold at its target porosity: what preparation creates.
      const gradation::ParticleCounts c =
          gradation::BinaryMixtureCounts(s.mixture, box, s.target_porosity);
      out["estimated_coarse"] = static_cast<double>(c.coarse);
      out["estimated_fines"] = static_cast<double>(c.fine);
      out["estimated_particles"] = static_cast<double>(c.coarse + c.fine);
    }
    // The cost of a design: its particles times the steps per simulated second. The smallest
    // sphere sets the step (engine/world.cc, World::ComputeTimeStep: dt = sqrt(m / k)
    // translational, sqrt(I / (ks·r²)) rotational; the geogrid's inertia is scaled to match the
    // aggregate's, and the plate and surcharge are far heavier), so the cost grows as
    // N / Dmin^1.5 with constant springs; the preparation and the loading run over similar
    // simulated times for every gradation, so this ranks designs by their run time. The
    // geogrid's own spheres, the same for every gradation, are not counted.
    const double d_min = SmallestDiameter(s);
    const double mass = s.aggregate.density * M_PI * d_min * d_min * d_min / 6.0;
    const cy::AggregateContact& a = s.aggregate;
    const double translational = std::sqrt(mass / std::max(a.normal_stiffness, a.shear_stiffness));
    const double rotational = std::sqrt(0.4 * mass / a.shear_stiffness);
    const double step = s.time_step_safety * std::min(translational, rotational);
    out["estimated_time_step"] = step;
    out["estimated_cost"] = out["estimated_particles"] / step;
  } catch (const std::exception&) {
    // An invalid point has no estimate (Check() says why).
  }
  return out;
}

std::string CyclicPlateTest::MetricUnavailable(const nlohmann::json& parameters,
                                               const std::string& metric) const {
  const bool twin_metric = metric.rfind("rut_unstabilized", 0) == 0 ||
                           metric.rfind("geogrid_benefit", 0) == 0 ||
                          metric == "layer_porosity_unstabilized";
  const bool geogrid_metric = metric.rfind("bond_", 0) == 0 || metric == "broken_bonds" ||
                              metric == "particles_in_apertures";
  // The test's own reading of its parameters (defaults included); issues are Check()'s to report.
  std::vector<ConfigIssue> ignored;
  const CyclicOptions o = Read(parameters, "/test/parameters", &ignored);
  const bool stabilized = o.specimen.stabilized;
  const bool twin = o.twin;
  if (geogrid_metric && !stabilized) {
    return "'" + metric + "' is a geogrid figure, and this study fixes the geogrid off "
           "(stabilized: false)";
  }
  if (twin_metric && !stabilized) {
    return "'" + metric + "' compares the case with the geogrid to its unstabilized twin, and "
           "this study fixes the geogrid off (stabilized: false): set stabilized: true and twin: "
           "true";
  }
  if (twin_metric && !twin) {
    return "'" + metric + "' needs the unstabilized twin of each specimen: set twin: true in "
           "/test/parameters";
  }
  return "";
}

TestOutcome CyclicPlateTest::Run(const nlohmann::json& parameters, std::uint64_t seed) const {
  TestOutcome out;
  const CyclicOptions o = Read(parameters, "/test/parameters", nullptr);
  // The twin needs the lower lifts twice: without a cache they go to a private temporary one.
  std::string cache = o.specimen_cache;
  std::filesystem::path temporary;
  if (cache.empty() && o.twin) {
    // Unique among the runs under way: a study may run several tasks at once in this process
    // (--jobs), each on its own thread.
    temporary = std::filesystem::temp_directory_path() /
                fmt::format("interlock-specimens-{}-{}-{}", ::getpid(),
                            std::hash<std::thread::id>{}(std::this_thread::get_id()), seed);
    cache = temporary.string();
  }
  try {
    // Names this run's frame files: every parameter (a confirmation's 500 cycles apart from a
    // screening's 30) and the seed.
    const std::string run_key = Sha256Hex(parameters.dump()).substr(0, 12);
    CaseResult main = RunCase(o, o.specimen, seed, cache, run_key);
    const cy::PreparedSpecimen& sp = main.specimen;
    const cy::PlateTestResult& t = main.test;
    out.metrics["cycles_run"] = static_cast<double>(t.cycles.size());
    out.metrics["plate_pressure"] = t.pressure;
    out.metrics["layer_porosity"] = sp.layer_porosity;
    if (!sp.compaction_end.empty()) {  // recorded (specimens cached before this were not)
      out.metrics["porosity_before_compaction"] = sp.porosity_before_compaction;
      out.metrics["compaction_time"] = sp.compaction_time;
    }
    for (const cy::LiftRecord& l : sp.lifts) {
      out.metrics[fmt::format("porosity_lift_{}", l.index)] = l.porosity;
    }
    out.metrics["surface_height"] = sp.surface_height;
    out.metrics["coarse_count"] = static_cast<double>(sp.counts.coarse);
    out.metrics["fine_count"] = static_cast<double>(sp.counts.fine);
    out.metrics["coarse_diameter"] = sp.counts.coarse_diameter;
    out.metrics["fine_diameter"] = sp.counts.fine_diameter;
    out.metrics["geogrid_spheres"] = sp.geogrid_spheres;
    out.metrics["geogrid_inertia_scale"] = sp.geogrid_inertia_scale;
    out.metrics["time_step"] = sp.time_step;
    out.metrics["preparation_seconds"] = sp.prepared_wall_seconds;
    out.metrics["loading_seconds"] = t.wall_seconds;
    out.metrics["specimen_from_cache"] = sp.from_cache ? 1.0 : 0.0;
    for (const auto& [name, value] : GiroudHanFigures(o)) out.metrics[name] = value;
    if (!t.cycles.empty()) {
      const cy::CycleRecord& last = t.cycles.back();
      out.metrics["rut"] = last.rut;
      double peak = 0.0;
      for (const cy::CycleRecord& r : t.cycles) peak += r.peak_force;
      out.metrics["peak_force_mean"] = peak / static_cast<double>(t.cycles.size());
      if (sp.geogrid_spheres > 0) {
        out.metrics["bond_max_tension"] = last.bond_max_tension;
        out.metrics["bond_max_compression"] = last.bond_max_compression;
        out.metrics["broken_bonds"] = last.broken_bonds;
        out.metrics["particles_in_apertures"] = last.particles_in_apertures;
      }
    }
    ReportFits(main.cycles, main.rut, o, "rut", out);
    TimeSeries rut = Series("rut_vs_cycle", "cycle", "rut [m]");
    TimeSeries force = Series("peak_force_vs_cycle", "cycle", "peak plate force [N]");
    TimeSeries at_grid = Series("porosity_at_geogrid_vs_cycle", "cycle", "porosity above geogrid [-]");
    TimeSeries tension = Series("bond_max_tension_vs_cycle", "cycle", "largest bond tension [N]");
    TimeSeries duration = Series("cycle_duration", "cycle", "simulated time of the cycle [s]");
    for (const cy::CycleRecord& r : t.cycles) {
      rut.x.push_back(r.cycle);
      rut.y.push_back(r.rut);
      force.x.push_back(r.cycle);
      force.y.push_back(r.peak_force);
      duration.x.push_back(r.cycle);
      duration.y.push_back(r.duration);
      if (sp.geogrid_spheres > 0) {
        at_grid.x.push_back(r.cycle);
        at_grid.y.push_back(r.porosity_above_geogrid);
        tension.x.push_back(r.cycle);
        tension.y.push_back(r.bond_max_tension);
      }
    }
    out.series.push_back(rut);
    out.series.push_back(force);
    out.series.push_back(duration);
    if (!t.cycles.empty()) {
      for (const auto& [which, record] :
           {std::pair{"first", &t.cycles.front()}, std::pair{"last", &t.cycles.back()}}) {
        TimeSeries profile = Series(std::string("porosity_profile_") + which,
                                    "slab centre height [m]", "porosity [-]");
        for (std::size_t k = 0; k < record->porosity_profile.size(); ++k) {
          profile.x.push_back((k + 0.5) * o.plate.porosity_slice);
          profile.y.push_back(record->porosity_profile[k]);
        }
        out.series.push_back(profile);
      }
    }
    if (sp.geogrid_spheres > 0) {
      out.series.push_back(at_grid);
      out.series.push_back(tension);
    }
    std::string message;
    if (!t.ok) {
      message = t.message;
      out.status = EvaluationStatus::kFailed;
    }
    if (o.twin && t.ok) {
      cy::SpecimenSpec bare = o.specimen;
      bare.stabilized = false;
      // One target porosity for both cases (thesis §5.3.2): the twin is compacted so that at
      // rest it has the stabilized specimen's settled porosity (settled_porosity_match.h). A
      // set compaction_porosity or compact_to_refusal = false applies to both cases as it
      // stands. Not a requirement: a twin that refuses looser keeps its refusal porosity.
      if (o.twin_same_porosity && bare.compact_to_refusal && bare.compaction_porosity == 0.0 &&
          sp.compaction_time > 0.0) {
        bare.settled_porosity_target = sp.layer_porosity;
      }
      CaseResult twin = RunCase(o, bare, seed, cache, run_key);
      TimeSeries rut_u = Series("rut_unstabilized_vs_cycle", "cycle", "rut [m]");
      rut_u.x = twin.cycles;
      rut_u.y = twin.rut;
      out.series.push_back(rut_u);
      ReportFits(twin.cycles, twin.rut, o, "rut_unstabilized", out);
      out.metrics["loading_seconds"] += twin.test.wall_seconds;
      out.metrics["preparation_seconds"] += twin.specimen.prepared_wall_seconds;
      out.metrics["layer_porosity_unstabilized"] = twin.specimen.layer_porosity;
      out.metrics["compaction_tries_unstabilized"] = twin.specimen.compaction_tries;
      if (!twin.test.ok) {
        message = "unstabilized twin: " + twin.test.message;
        out.status = EvaluationStatus::kFailed;
      } else if (!twin.rut.empty()) {
        const double bare_rut = twin.rut.back();
        out.metrics["rut_unstabilized"] = bare_rut;
        if (bare_rut > 0.0) out.metrics["geogrid_benefit"] = 1.0 - out.metrics["rut"] / bare_rut;
        const auto a = out.metrics.find("rut_power_extrapolated");
        const auto b = out.metrics.find("rut_unstabilized_power_extrapolated");
        if (a != out.metrics.end() && b != out.metrics.end() && b->second > 0.0) {
          out.metrics["geogrid_benefit_extrapolated"] = 1.0 - a->second / b->second;
        }
      }
    }
    out.message = message;
  } catch (const InputError& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = e.what();
  } catch (const std::exception& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = e.what();
  }
  if (!temporary.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(temporary, ignored);
  }
  return out;
}

}  // namespace interlock
