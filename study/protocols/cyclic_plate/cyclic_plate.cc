#include "study/protocols/cyclic_plate/cyclic_plate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <thread>
#include <unistd.h>

#include "engine/error.h"
#include "study/protocols/cyclic_plate/layer_specimen.h"
#include "study/protocols/cyclic_plate/plate_load.h"
#include "study/lab/metrics/rut_fit.h"
#include "study/lab/metrics/shakedown.h"
#include "study/lab/design_methods/giroud_han.h"
#include "study/lab/gradation/packing.h"
#include "study/store/sha256.h"
#include "study/protocols/cyclic_plate/cyclic_plate_options.h"
#include "study/protocols/cyclic_plate/cyclic_plate_validity.h"

namespace interlock {
namespace {

namespace cy = interlock::cyclic;

// The Giroud & Han (2004) ruts for this layer, load and plate, with and without the geogrid, at
// N = cycles and N = extrapolate_to. Empty where the method has no answer for the input.
std::map<std::string, double> GiroudHanFigures(const CyclicPlateOptions& o) {
  namespace dm = design_methods;
  std::map<std::string, double> out;
  const double h = o.layer_thickness;
  for (const auto& [suffix, passes] : {std::pair{"", static_cast<double>(o.cycles)},
                                       std::pair{"_extrapolated", o.extrapolate_to}}) {
    dm::GiroudHanInput in = GiroudHanInputOf(o);
    in.passes = passes;
    try {
      const dm::GiroudHanInput bare = dm::Unreinforced(in);
      const dm::GiroudHanInput grid = dm::WithGeogrid(in, in.aperture_stability_modulus);
      out[std::string("giroud_han_rut_unstabilized") + suffix] = dm::PredictedRut(bare, h);
      out[std::string("giroud_han_rut") + suffix] =
          dm::PredictedRut(o.stabilized ? grid : bare, h);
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
                const CyclicPlateOptions& o, const std::string& prefix, TestOutcome& out) {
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

// What the rut curve of one case says beyond its last value (shakedown.h): the rut after cycles
// 1 and 100, the late slope, the elastic rebound and Werkmeister's shakedown range. Names:
// `rut_prefix` ("rut" or "rut_unstabilized") for the rut figures, `suffix` ("" or
// "_unstabilized") for the others.
void ReportRutCurve(const CaseResult& c, double layer_thickness, const std::string& rut_prefix,
                    const std::string& suffix, TestOutcome& out) {
  const std::vector<cy::CycleRecord>& cycles = c.test.cycles;
  if (cycles.empty()) return;
  out.metrics[rut_prefix + "_cycle_1"] = c.rut.front();
  if (c.rut.size() >= 100) out.metrics[rut_prefix + "_cycle_100"] = c.rut[99];
  const double slope = cy::LateRutSlope(c.rut);
  if (std::isfinite(slope)) out.metrics[rut_prefix + "_slope_late"] = slope;
  const std::size_t last = std::min<std::size_t>(10, cycles.size());
  double rebound = 0.0;
  for (std::size_t k = cycles.size() - last; k < cycles.size(); ++k) {
    rebound += cycles[k].unloaded_height - cycles[k].plate_height;
  }
  out.metrics["resilient_rebound" + suffix] = rebound / static_cast<double>(last);
  const cy::ShakedownClassification shakedown = cy::ClassifyShakedown(c.rut, layer_thickness);
  if (shakedown.ok) out.metrics["shakedown_range" + suffix] = shakedown.range;
}

CaseResult RunCase(const CyclicPlateOptions& o, const cy::SpecimenSpec& spec,
                   const cy::PlateTestOptions& plate_options, std::uint64_t seed,
                   const std::string& cache, const std::string& run_key) {
  std::function<void(const std::string&)> log;
  if (o.log_progress) log = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
  CaseResult c{cy::PrepareSpecimen(spec, seed, cache, log), {}, {}, {}};
  cy::PlateTestOptions plate = plate_options;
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
                 "[cycle {}] rut {:.3f} mm, peak {:.0f} N, {:.4f} s simulated ({:.4f} s unloading), "
                 "I max {:.3g}, tracking error {:.3g}\n",
                 r.cycle, 1e3 * r.rut, r.peak_force, r.duration, r.unload_duration,
                 r.inertial_number_max, r.tracking_error);
    };
  }
  // Mass scaling for the loading. The aggregate's inertia (not its weight) scaled by s lengthens
  // the step by √s while the cycle's duration, set by the plate's own mass and weight, stays the
  // same: a quasi-static cycle costs √s times fewer steps. The geogrid's scale follows, so that
  // it still does not set the step. The check that neither changes the rut: docs/guide.md, "Where the
  // cyclic test stands".
  const double aggregate_scale = o.aggregate_loading_inertia_scale;
  if (aggregate_scale != 1.0) c.specimen.world.SetInertiaScale(cy::kAggregateGroup, aggregate_scale);
  const double loading_scale = o.geogrid_loading_inertia_scale;
  if ((loading_scale > 0.0 || aggregate_scale != 1.0) && c.specimen.geogrid_spheres > 0) {
    const double geogrid_scale =
        (loading_scale > 0.0 ? loading_scale : c.specimen.geogrid_inertia_scale) * aggregate_scale;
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

std::vector<MetricInfo> CyclicPlateTest::MetricInfos() const {
  return {
      {"rut", "m", "plate settlement below its first contact, at the last cycle run"},
      {"cycles_run", "", "cycles completed"},
      {"rut_power_a", "m", "a of the power-law fit rut = a·N^b"},
      {"rut_power_b", "1", "b of the power-law fit"},
      {"rut_power_r2", "1", "R² of the power-law fit"},
      {"rut_power_extrapolated", "m", "power-law rut at N = extrapolate_to"},
      {"rut_log_a", "m", "a of the fit rut = a + b·ln N"},
      {"rut_log_b", "m", "b of the logarithmic fit"},
      {"rut_log_r2", "1", "R² of the logarithmic fit"},
      {"rut_log_extrapolated", "m", "logarithmic rut at N = extrapolate_to"},
      {"rut_cycle_1", "m", "rut after the first cycle"},
      {"rut_cycle_100", "m", "rut after cycle 100 (runs of at least 100 cycles)"},
      {"rut_slope_late", "m/cycle",
       "least-squares slope of rut against cycle over cycles 100..last (at least 200 cycles run), "
       "else over the last half of the cycles"},
      {"resilient_rebound", "m",
       "mean over the last 10 cycles of the plate's rise from stop_force to the end of unloading"},
      {"shakedown_range", "",
       "Werkmeister et al.'s (2001) range from the late permanent strain rate: 1 A (shakedown), "
       "2 B (plastic creep), 3 C (incremental collapse); at least 5 cycles (shakedown.h)"},
      {"rut_unstabilized", "m", "the twin's rut at its last cycle (twin only)"},
      {"rut_unstabilized_cycle_1", "m", "the twin's rut after the first cycle"},
      {"rut_unstabilized_cycle_100", "m", "the twin's rut after cycle 100"},
      {"rut_unstabilized_slope_late", "m/cycle", "the twin's rut_slope_late"},
      {"resilient_rebound_unstabilized", "m", "the twin's resilient_rebound"},
      {"shakedown_range_unstabilized", "", "the twin's shakedown_range"},
      {"rut_unstabilized_power_extrapolated", "m", "the twin's power-law rut at extrapolate_to"},
      {"rut_unstabilized_log_extrapolated", "m", "the twin's logarithmic rut at extrapolate_to"},
      {"geogrid_benefit", "1", "1 − rut / rut_unstabilized (twin only)"},
      {"geogrid_benefit_extrapolated", "1", "the same of the power-law ruts at extrapolate_to"},
      {"plate_pressure", "Pa", "stop_force / plate area"},
      {"peak_force_mean", "N", "mean over the cycles of the peak plate contact force"},
      {"inertial_number_max", "1",
       "largest inertial number I = (|plate vz| / plate radius)·d50 / √(p/ρ) under the plate over "
       "the run (GDR MiDi 2004; quasi-static below about 1e-3; force_pulse.h)"},
      {"inertial_number_median", "1", "median over the cycles of each cycle's largest I"},
      {"pulse_tracking_error", "1",
       "force_pulse: largest |F − F_target| over all pulses / stop_force (the plate's inertia and the stones' jumps)"},
      {"layer_porosity", "1", "porosity of the prepared layer at rest"},
      {"layer_porosity_unstabilized", "1", "the twin's (twin only)"},
      {"porosity_before_compaction", "1", "the layer's porosity before the final compaction"},
      {"compaction_time", "s", "simulated time under the surcharge"},
      {"porosity_lift_1", "1", "porosity of lift 1 in the prepared layer"},
      {"porosity_lift_2", "1", "porosity of lift 2"},
      {"porosity_lift_3", "1", "porosity of lift 3"},
      {"porosity_lift_4", "1", "porosity of lift 4"},
      {"surface_height", "m", "the prepared layer's surface"},
      {"coarse_count", "", "coarse spheres (binary mixture)"},
      {"fine_count", "", "fine spheres (binary mixture)"},
      {"coarse_diameter", "m", "Dmax"},
      {"fine_diameter", "m", "Dmin"},
      {"geogrid_spheres", "", "spheres of the geogrid sheet"},
      {"geogrid_inertia_scale", "1", "the geogrid's inertia scale while loading"},
      {"time_step", "s", "the loading's time step"},
      {"bond_max_tension", "N", "largest bond tension at the last cycle (geogrid only)"},
      {"bond_max_compression", "N", "largest bond compression at the last cycle"},
      {"broken_bonds", "", "broken geogrid bonds at the last cycle"},
      {"particles_in_apertures", "", "aggregate spheres crossing the geogrid's mean plane"},
      {"preparation_seconds", "s", "wall time of the preparation (both cases)"},
      {"loading_seconds", "s", "wall time of the loading (both cases)"},
      {"specimen_from_cache", "", "1 when the prepared specimen came from specimen_cache"},
      {"giroud_han_rut", "m", "Giroud & Han's rut for this layer at N = cycles"},
      {"giroud_han_rut_unstabilized", "m", "the same without the geogrid"},
      {"giroud_han_rut_extrapolated", "m", "Giroud & Han's rut at N = extrapolate_to"},
      {"giroud_han_rut_unstabilized_extrapolated", "m", "the same without the geogrid"},
  };
}

std::vector<std::string> CyclicPlateTest::Metrics() const {
  std::vector<std::string> names;
  for (const MetricInfo& m : MetricInfos()) names.push_back(m.name);
  return names;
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

std::map<std::string, double> CyclicPlateTest::EstimateWith(const CyclicPlateOptions& o) const {
  std::map<std::string, double> out = GiroudHanFigures(o);
  try {
    const cy::SpecimenSpec s = SpecimenSpecOf(o);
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

std::string CyclicPlateTest::MetricUnavailableWith(const CyclicPlateOptions& o,
                                                   const std::string& metric) const {
  const bool twin_metric = metric.rfind("rut_unstabilized", 0) == 0 ||
                           metric.rfind("geogrid_benefit", 0) == 0 ||
                           metric == "layer_porosity_unstabilized" ||
                           metric == "resilient_rebound_unstabilized" ||
                           metric == "shakedown_range_unstabilized";
  const bool geogrid_metric = metric.rfind("bond_", 0) == 0 || metric == "broken_bonds" ||
                              metric == "particles_in_apertures";
  if (geogrid_metric && !o.stabilized) {
    return "'" + metric + "' is a geogrid figure, and this study fixes the geogrid off "
           "(stabilized: false)";
  }
  if (twin_metric && !o.stabilized) {
    return "'" + metric + "' compares the case with the geogrid to its unstabilized twin, and "
           "this study fixes the geogrid off (stabilized: false): set stabilized: true and twin: "
           "true";
  }
  if (twin_metric && !o.twin) {
    return "'" + metric + "' needs the unstabilized twin of each specimen: set twin: true in "
           "/test/parameters";
  }
  // Figures of the rut curve that need enough cycles (ReportRutCurve).
  const auto ends_with = [&](const std::string& tail) {
    return metric.size() >= tail.size() &&
           metric.compare(metric.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends_with("_cycle_100") && o.cycles < 100) {
    return "'" + metric + "' is the rut after cycle 100, and this study runs " +
           std::to_string(o.cycles) + " cycles: set cycles >= 100";
  }
  if (metric.rfind("shakedown_range", 0) == 0 && o.cycles < 5) {
    return "'" + metric + "' compares the rut's rates in the second and last fifths of the "
           "cycles, and this study runs " + std::to_string(o.cycles) + ": set cycles >= 5";
  }
  if (metric == "pulse_tracking_error" && o.loading != "force_pulse") {
    return "'pulse_tracking_error' is the force pulse's tracking error, and this study drops the "
           "plate: set loading: \"force_pulse\"";
  }
  if (ends_with("_slope_late") && o.cycles < 2) {
    return "'" + metric + "' is a slope over the last cycles, and this study runs 1: set "
           "cycles >= 2";
  }
  return "";
}

namespace {

// How far from quasi-static the loading was (force_pulse.h): the inertial number's largest and
// median per-cycle maximum, and the pulse's tracking error.
void ReportLoadingRate(const std::vector<cy::CycleRecord>& cycles, const CyclicPlateOptions& o,
                       TestOutcome& out) {
  std::vector<double> per_cycle;
  double tracking = 0.0;
  for (const cy::CycleRecord& r : cycles) {
    per_cycle.push_back(r.inertial_number_max);
    tracking = std::max(tracking, r.tracking_error);
  }
  std::sort(per_cycle.begin(), per_cycle.end());
  const std::size_t n = per_cycle.size();
  out.metrics["inertial_number_max"] = per_cycle.back();
  out.metrics["inertial_number_median"] =
      n % 2 == 1 ? per_cycle[n / 2] : 0.5 * (per_cycle[n / 2 - 1] + per_cycle[n / 2]);
  if (o.loading == "force_pulse") out.metrics["pulse_tracking_error"] = tracking;
}

// The stabilized (or only) case's figures and series.
void ReportMainCase(const CaseResult& main, const CyclicPlateOptions& o, TestOutcome& out) {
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
    ReportLoadingRate(t.cycles, o, out);
    if (sp.geogrid_spheres > 0) {
      out.metrics["bond_max_tension"] = last.bond_max_tension;
      out.metrics["bond_max_compression"] = last.bond_max_compression;
      out.metrics["broken_bonds"] = last.broken_bonds;
      out.metrics["particles_in_apertures"] = last.particles_in_apertures;
    }
  }
  ReportRutCurve(main, o.layer_thickness, "rut", "", out);
  ReportFits(main.cycles, main.rut, o, "rut", out);
}

void ReportMainSeries(const CaseResult& main, const CyclicPlateOptions& o, TestOutcome& out) {
  const cy::PlateTestResult& t = main.test;
  const bool grid = main.specimen.geogrid_spheres > 0;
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
    if (grid) {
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
        profile.x.push_back((k + 0.5) * o.porosity_slice);
        profile.y.push_back(record->porosity_profile[k]);
      }
      out.series.push_back(profile);
    }
  }
  if (grid) {
    out.series.push_back(at_grid);
    out.series.push_back(tension);
  }
}

// The unstabilized twin of `main`: run, reported, checked; `message` set when it failed.
void RunTwin(const CaseResult& main, const CyclicPlateOptions& o, const cy::SpecimenSpec& spec,
             const cy::PlateTestOptions& plate, std::uint64_t seed, const std::string& cache,
             const std::string& run_key, RunValidity& validity, std::string& message,
             TestOutcome& out) {
  const cy::PreparedSpecimen& sp = main.specimen;
  cy::SpecimenSpec bare = spec;
  bare.stabilized = false;
  // One target porosity for both cases (thesis §5.3.2): the twin is compacted so that at
  // rest it has the stabilized specimen's settled porosity (settled_porosity_match.h). A
  // set compaction_porosity or compact_to_refusal = false applies to both cases as it
  // stands. Not a requirement: a twin that refuses looser keeps its refusal porosity.
  if (o.twin_compaction == "same_porosity" && bare.compact_to_refusal &&
      bare.compaction_porosity == 0.0 && sp.compaction_time > 0.0) {
    bare.settled_porosity_target = sp.layer_porosity;
  }
  CaseResult twin = RunCase(o, bare, plate, seed, cache, run_key);
  TimeSeries rut_u = Series("rut_unstabilized_vs_cycle", "cycle", "rut [m]");
  rut_u.x = twin.cycles;
  rut_u.y = twin.rut;
  out.series.push_back(rut_u);
  ReportFits(twin.cycles, twin.rut, o, "rut_unstabilized", out);
  out.metrics["loading_seconds"] += twin.test.wall_seconds;
  out.metrics["preparation_seconds"] += twin.specimen.prepared_wall_seconds;
  out.metrics["layer_porosity_unstabilized"] = twin.specimen.layer_porosity;
  out.metrics["compaction_tries_unstabilized"] = twin.specimen.compaction_tries;
  CheckCyclicCase("unstabilized twin", bare.layer_thickness, plate.stop_force,
                  twin.specimen.layer_porosity, twin.test.cycles, validity);
  if (!twin.test.ok) {
    message = "unstabilized twin: " + twin.test.message;
    out.status = EvaluationStatus::kFailed;
  } else if (!twin.rut.empty()) {
    const double bare_rut = twin.rut.back();
    out.metrics["rut_unstabilized"] = bare_rut;
    ReportRutCurve(twin, bare.layer_thickness, "rut_unstabilized", "_unstabilized", out);
    if (bare_rut > 0.0) out.metrics["geogrid_benefit"] = 1.0 - out.metrics["rut"] / bare_rut;
    const auto a = out.metrics.find("rut_power_extrapolated");
    const auto b = out.metrics.find("rut_unstabilized_power_extrapolated");
    if (a != out.metrics.end() && b != out.metrics.end() && b->second > 0.0) {
      out.metrics["geogrid_benefit_extrapolated"] = 1.0 - a->second / b->second;
    }
  }
}

}  // namespace

TestOutcome CyclicPlateTest::RunWith(const CyclicPlateOptions& o, std::uint64_t seed) const {
  TestOutcome out;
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
    const cy::SpecimenSpec spec = SpecimenSpecOf(o);
    const cy::PlateTestOptions plate = PlateTestOptionsOf(o);
    // Names this run's frame files: every option (a confirmation's 500 cycles apart from a
    // screening's 30) and the seed.
    const std::string run_key = Sha256Hex(Declaration().ToJson(o).dump()).substr(0, 12);
    const CaseResult main = RunCase(o, spec, plate, seed, cache, run_key);
    ReportMainCase(main, o, out);
    ReportMainSeries(main, o, out);
    std::string message;
    if (!main.test.ok) {
      message = main.test.message;
      out.status = EvaluationStatus::kFailed;
    }
    // Validity of each case run (cyclic_plate_validity.h); applied once both are in.
    RunValidity validity;
    CheckCyclicCase("", spec.layer_thickness, plate.stop_force, main.specimen.layer_porosity,
                    main.test.cycles, validity);
    if (o.twin && main.test.ok) {
      RunTwin(main, o, spec, plate, seed, cache, run_key, validity, message, out);
    }
    out.message = message;
    validity.ApplyTo(out);
  } catch (const InputError& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = kBadInputPrefix + std::string(e.what());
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
