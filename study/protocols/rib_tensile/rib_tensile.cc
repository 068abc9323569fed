#include "study/protocols/rib_tensile/rib_tensile.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/format.h"
#include "engine/world.h"
#include "study/lab/geogrid/tx_patches.h"
#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/run_validity.h"

namespace interlock {
namespace {

// max_strain's default: just past the stiffness strain, or far enough to break the rib.
constexpr double kDefaultMaxStrain = 0.006;
constexpr double kDefaultMaxStrainToFailure = 0.5;

// The rib in its grips, ready to run (Run() and Estimate() build the same one).
struct RibScene {
  World world;
  std::uint32_t grip_minus = 0, grip_plus = 0;  // geometry indices of the grips
};

// `o` resolved (RibTensileTest::Resolve).
RibScene MakeRibScene(const RibTensileOptions& o) {
  const GeogridSpecimen& s = o.specimen;
  const geogrid::GeogridGeometry g = geogrid::GenerateSingleRib(s.product);
  WorldOptions wo;
  wo.gravity = {0, 0, 0};  // the rib lies in the grips; its weight is 1e-6 of the load
  wo.local_damping = o.local_damping;
  wo.threads = 1;  // tens of spheres: threads would cost more than they save
  const double half = 0.5 * s.product.rib_length;
  const double margin = s.product.rib_length;
  RibScene scene{World(wo, Domain{{-half - margin, -margin, -margin},
                                  {half + margin, margin, margin},
                                  {false, false, false}}),
                 g.minus_x_edge.at(0), g.plus_x_edge.at(0)};
  World& world = scene.world;
  const MaterialId material = world.AddMaterial(s.material);
  std::vector<BodyId> ids;
  for (std::size_t i = 0; i < g.size(); ++i) {
    SphereSpec spec;
    spec.position = g.position[i];
    spec.radius = g.radius[i];
    spec.material = material;
    spec.kinematic = i == scene.grip_minus || i == scene.grip_plus;
    if (i == scene.grip_minus) spec.velocity = {-o.pull_velocity, 0, 0};
    if (i == scene.grip_plus) spec.velocity = {o.pull_velocity, 0, 0};
    ids.push_back(world.AddSphere(spec));
  }
  const BondTypeId bond_type = world.AddBondType(s.bond);
  for (const auto& [a, b] : g.bonds) world.AddBond(ids[a], ids[b], bond_type);
  world.Prepare();
  return scene;
}

// Steps of the pull: each grip moves max_strain · gauge / 2 at pull_velocity.
std::int64_t PullSteps(const RibTensileOptions& o, double dt) {
  return static_cast<std::int64_t>(
      std::ceil(*o.max_strain * *o.gauge_length / (2.0 * o.pull_velocity * dt)));
}

// Validity (rib_tensile.h): the largest speed of a free sphere before the stiffness strain,
// in units of the grip speed (a quasi-static pull moves none faster than the grips: measured at
// the first sample, the start-up, 0.98 of it for the default pull and below it for pulls of 0.5
// to 10 m/s).
constexpr double kMaxSpeedOverPull = 100.0;
// A run of more steps than this is refused at check time.
constexpr double kMaxPullSteps = 1e9;
// Seconds per sphere-step of a rib run, measured: the default TX190L rib (30 spheres) took
// 73,895 steps in 0.75 s and a bond_normal_stiffness of 1e16, 3,449,885 steps in 45 s, on one
// core of the 2-core build machine shared with other builds (3.4e-7 and 4.4e-7 s).
constexpr double kSecondsPerSphereStep = 4e-7;

}  // namespace

const OptionSet<RibTensileOptions>& RibTensileOptionSet() {
  using O = RibTensileOptions;
  static const OptionSet<O> set =
      OptionSet<O>("single-rib tensile test (ASTM D6637 modified, thesis §4.4.3)")
          .Include(&O::geogrid, GeogridOptionSet())
          .Number("pull_velocity", &O::pull_velocity, "m/s", 0.05, OptionRange::OpenClosed(0, 10),
                  "speed of each grip (0.05: 1e-5 of the rib's wave speed)")
          .Number("stiffness_strain", &O::stiffness_strain, "1", 0.005,
                  OptionRange::OpenClosed(0, 0.5), "strain at which the secant stiffness is read")
          .OptionalNumber("max_strain", &O::max_strain, "1",
                          FormatNumber(kDefaultMaxStrain) + "; " +
                              FormatNumber(kDefaultMaxStrainToFailure) + " with to_failure",
                          OptionRange::OpenClosed(0, 1), "where the pull stops")
          .Boolean("to_failure", &O::to_failure, false, "pull until a bond breaks")
          .OptionalNumber("gauge_length", &O::gauge_length, "m", "the rib length",
                          OptionRange::OpenClosed(0, 10), "strain = extension / gauge length")
          .Number("local_damping", &O::local_damping, "1", 0.7, OptionRange::Closed(0, 0.99),
                  "local damping (removes the start-up ringing)")
          .Integer("samples", &O::samples, "", 200, 10, 100000,
                   "points of the force–extension curve");
  return set;
}

std::vector<MetricInfo> RibTensileTest::MetricInfos() const {
  return {{"stiffness", "N/m", "secant stiffness at stiffness_strain"},
          {"force_at_stiffness_strain", "N", "rib force at stiffness_strain"},
          {"peak_force", "N", "largest rib force of the pull"},
          {"strain_at_peak", "1", "strain at peak_force"},
          {"broken_bonds", "", "bonds broken at the end"},
          {"force_spread", "1", "(max − min bond force) / mean at stiffness_strain"},
          {"bond_normal_stiffness", "Pa/m", "k̄n used"},
          {"bond_shear_stiffness", "Pa/m", "k̄s used"},
          {"radius_multiplier", "1", "λ used"},
          {"sphere_count", "", "spheres of the rib"},
          {"steps", "", "steps run"},
          {"time_step", "s", "time step"}};
}

void RibTensileTest::Resolve(RibTensileOptions& o) const {
  o.specimen = MakeGeogridSpecimen(o.geogrid);
  ResolveGeogridOptions(o.geogrid);
  if (!o.max_strain) o.max_strain = o.to_failure ? kDefaultMaxStrainToFailure : kDefaultMaxStrain;
  if (!o.gauge_length) o.gauge_length = o.specimen.product.rib_length;
}

std::vector<ConfigIssue> RibTensileTest::CheckWith(const RibTensileOptions& o,
                                                   const nlohmann::json& parameters,
                                                   const std::string& pointer) const {
  std::vector<ConfigIssue> issues;
  if (!o.to_failure && *o.max_strain < o.stiffness_strain) {
    issues.push_back({pointer + "/max_strain", nlohmann::json(*o.max_strain).dump(),
                      "must be at least stiffness_strain (" +
                          nlohmann::json(o.stiffness_strain).dump() +
                          "): the stiffness is read on the way"});
    return issues;
  }
  try {
    const RibScene scene = MakeRibScene(o);
    const double dt = scene.world.time_step();
    const double steps = static_cast<double>(PullSteps(o, dt));
    if (steps > kMaxPullSteps) {
      // The step is set by the stiffest bond (0.2 of its critical step, sqrt(m/k)); the pull's
      // length by max_strain, gauge_length and pull_velocity.
      const std::string key =
          parameters.contains("bond_normal_stiffness")          ? "bond_normal_stiffness"
          : parameters.contains("bond_normal_stiffness_factor") ? "bond_normal_stiffness_factor"
                                                                : "pull_velocity";
      issues.push_back(
          {pointer + "/" + key, parameters.contains(key) ? parameters.at(key).dump() : "default",
           fmt::format("makes the pull {:.3g} steps of {:.3g} s (more than {:.0e}, about {:.0f} "
                       "hours): the time step is 0.2 of the critical step of the stiffest bond; "
                       "use a softer bond, a larger pull_velocity or a smaller max_strain",
                       steps, dt, kMaxPullSteps,
                       steps * scene.world.bodies().size() * kSecondsPerSphereStep / 3600.0)});
    }
  } catch (const std::exception& e) {
    issues.push_back(
        {pointer, parameters.dump(), std::string("the rib cannot be built: ") + e.what()});
  }
  return issues;
}

std::vector<std::string> RibTensileTest::Estimates() const {
  return {"estimated_time_step", "estimated_steps", "estimated_cost"};
}

std::map<std::string, double> RibTensileTest::EstimateWith(const RibTensileOptions& o) const {
  try {
    const RibScene scene = MakeRibScene(o);
    const double dt = scene.world.time_step();
    const double steps = static_cast<double>(PullSteps(o, dt));
    const double spheres = static_cast<double>(scene.world.bodies().size());
    // The whole pull, also with to_failure (an upper bound: the run stops at the first break).
    return {{"estimated_time_step", dt},
            {"estimated_steps", steps},
            {"estimated_cost", steps * spheres * kSecondsPerSphereStep}};
  } catch (const std::exception&) {
    return {};
  }
}

std::vector<std::string> RibTensileTest::Metrics() const {
  return {"stiffness",     "force_at_stiffness_strain", "peak_force",     "strain_at_peak",
          "broken_bonds",  "force_spread",              "bond_normal_stiffness",
          "bond_shear_stiffness", "radius_multiplier",  "sphere_count",   "steps",
          "time_step"};
}

TestOutcome RibTensileTest::RunWith(const RibTensileOptions& o, std::uint64_t) const {
  const GeogridSpecimen& s = o.specimen;
  const double gauge_length = *o.gauge_length;
  RibScene scene = MakeRibScene(o);
  World& world = scene.world;
  TestOutcome out;
  const double dt = world.time_step();
  const std::int64_t total_steps = PullSteps(o, dt);
  const std::int64_t stride = std::max<std::int64_t>(1, total_steps / o.samples);
  const std::size_t bond_count = world.bonds().size();

  TimeSeries curve{"force_vs_extension", "extension [m]", "force [N]", {0.0}, {0.0}};
  const double target_extension = o.stiffness_strain * gauge_length;
  double force_at_target = NAN, spread_at_target = NAN;
  double peak_force = 0.0, strain_at_peak = 0.0;
  double previous_extension = 0.0, previous_force = 0.0;
  std::int64_t step = 0;
  auto mean_bond_force = [&] {
    double sum = 0.0;
    for (std::size_t k = 0; k < bond_count; ++k) sum += world.bonds().normal_force[k];
    return sum / static_cast<double>(bond_count);  // broken bonds count as 0
  };
  while (step < total_steps) {
    const std::int64_t n = std::min(stride, total_steps - step);
    RunStatus status;
    if (o.to_failure) {
      // Step by step, so that the peak is the last load before the first bond breaks, not
      // the last sample of the curve.
      for (std::int64_t k = 0; k < n && status.ok() && world.BrokenBondCount() == 0; ++k) {
        status = world.Step();
        peak_force = std::max(peak_force, mean_bond_force());
        if (peak_force == mean_bond_force()) {
          strain_at_peak = 2.0 * o.pull_velocity * world.time() / gauge_length;
        }
      }
    } else {
      status = world.Run(n);
    }
    step = world.step_count();
    if (!status.ok()) {
      out.status = EvaluationStatus::kFailed;
      out.message = "the rib run failed: " + status.message;
      return out;
    }
    // Grips move exactly at their velocity: extension = 2 · one end's displacement.
    const double extension = 2.0 * o.pull_velocity * world.time();
    if (std::isnan(force_at_target)) {
      // Validity up to the stiffness strain (rib_tensile.h): a bond broken before it, or a
      // sphere flying about, leaves nothing to measure; the run stops here.
      RunValidity validity;
      validity.Require(extension >= target_extension || world.BrokenBondCount() == 0,
                       fmt::format("{} of {} bonds broke at strain {:.3g}, before the stiffness "
                                   "strain {}: the stiffness is not measured (bond stiffness "
                                   "{:.3g} Pa/m against a tensile strength of {:.3g} Pa)",
                                   world.BrokenBondCount(), bond_count,
                                   extension / gauge_length, o.stiffness_strain,
                                   s.bond.normal_stiffness, s.bond.tensile_strength));
      double fastest = 0.0;
      for (std::size_t i = 0; i < world.bodies().size(); ++i) {
        if (world.bodies().inv_mass[i] > 0.0) {
          fastest = std::max(fastest, Norm(world.bodies().velocity[i]));
        }
      }
      validity.Require(fastest <= kMaxSpeedOverPull * o.pull_velocity,
                       fmt::format("a sphere moves at {:.3g} m/s, more than {} times the grip "
                                   "speed {} m/s: the rib blew up",
                                   fastest, kMaxSpeedOverPull, o.pull_velocity));
      if (!validity.ok()) {
        validity.ApplyTo(out);
        return out;
      }
    }
    double low = HUGE_VAL, high = -HUGE_VAL;
    for (std::size_t k = 0; k < bond_count; ++k) {
      low = std::min(low, world.bonds().normal_force[k]);
      high = std::max(high, world.bonds().normal_force[k]);
    }
    const double force = mean_bond_force();
    curve.x.push_back(extension);
    curve.y.push_back(force);
    if (force > peak_force) {
      peak_force = force;
      strain_at_peak = extension / gauge_length;
    }
    if (std::isnan(force_at_target) && extension >= target_extension) {
      // Linear interpolation between the two samples around the target extension.
      const double w = (target_extension - previous_extension) / (extension - previous_extension);
      force_at_target = previous_force + w * (force - previous_force);
      spread_at_target = (high - low) / std::max(std::abs(force), 1e-300);
    }
    previous_extension = extension;
    previous_force = force;
    if (world.BrokenBondCount() > 0 && o.to_failure) break;
  }
  if (std::isnan(force_at_target)) {
    out.status = EvaluationStatus::kFailed;
    out.message = fmt::format("the rib broke (or the pull stopped) before strain {}",
                              o.stiffness_strain);
    return out;
  }
  out.metrics["stiffness"] = force_at_target / target_extension;
  out.metrics["force_at_stiffness_strain"] = force_at_target;
  out.metrics["peak_force"] = peak_force;
  out.metrics["strain_at_peak"] = strain_at_peak;
  out.metrics["broken_bonds"] = static_cast<double>(world.BrokenBondCount());
  out.metrics["force_spread"] = spread_at_target;
  out.metrics["bond_normal_stiffness"] = s.bond.normal_stiffness;
  out.metrics["bond_shear_stiffness"] = s.bond.shear_stiffness;
  out.metrics["radius_multiplier"] = s.product.radius_multiplier;
  out.metrics["sphere_count"] = static_cast<double>(world.bodies().size());
  out.metrics["steps"] = static_cast<double>(step);
  out.metrics["time_step"] = dt;
  out.series.push_back(std::move(curve));
  return out;
}

}  // namespace interlock
