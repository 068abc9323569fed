#include "study/protocols/cyclic_plate/plate_load.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <memory>
#include <set>

#include "engine/format.h"
#include "study/lab/clumps/builtin_templates.h"
#include "study/protocols/cyclic_plate/force_pulse.h"
#include "study/protocols/cyclic_plate/layer_metrics.h"
#include "study/protocols/cyclic_plate/world_frame.h"
#include "study/lab/clumps/clump_scene.h"

namespace interlock::cyclic {
namespace {

constexpr double kGravity = 9.81;  // [m/s²]

void GeogridStatistics(const World& world, CycleRecord& r) {
  const BondList& bonds = world.bonds();
  double sum = 0.0;
  int intact = 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const BondReport b = world.BondStateAt(k);
    if (b.broken) {
      ++r.broken_bonds;
      continue;
    }
    ++intact;
    sum += std::abs(b.normal_force);
    if (b.normal_force > 0.0) {
      r.bond_max_tension = std::max(r.bond_max_tension, b.normal_force);
    } else {
      r.bond_max_compression = std::max(r.bond_max_compression, -b.normal_force);
    }
  }
  r.bond_mean_abs_force = intact > 0 ? sum / intact : 0.0;
}

int ParticlesCrossing(const World& world, double plane) {
  const Bodies& b = world.bodies();
  int n = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if ((b.groups[i] & kAggregateGroup) && std::abs(b.position[i].z - plane) < b.radius[i]) ++n;
  }
  return n;
}

}  // namespace

void PlateTestOptions::Validate(const std::string& path, double box_x, double box_y) const {
  auto fail = [&](const std::string& field, double value, const std::string& rule) {
    throw InputError(path + "/" + field, FormatNumber(value), rule);
  };
  if (!(plate_diameter > 0.0)) fail("plate_diameter", plate_diameter, "must be > 0 [m]");
  if (plate_diameter > std::min(box_x, box_y)) {
    fail("plate_diameter", plate_diameter,
         fmt::format("must not exceed the box's smaller side ({:.4g} m x {:.4g} m): the plate "
                     "would overlap its own periodic image",
                     box_x, box_y));
  }
  if (!(plate_pebble_radius > 0.0 && 2.0 * plate_pebble_radius <= plate_diameter)) {
    fail("plate_pebble_radius", plate_pebble_radius, "must be > 0 and at most plate_diameter / 2");
  }
  if (!(plate_weight > 0.0)) fail("plate_weight", plate_weight, "must be > 0 [N]");
  if (!(stop_force > 0.0 && stop_force < plate_weight)) {
    fail("stop_force", stop_force,
         fmt::format("must be > 0 and below plate_weight ({} N): a plate cannot press the layer "
                     "harder than its weight at rest, so the cycle would never end",
                     FormatNumber(plate_weight)));
  }
  if (!(plate_inertia_scale > 0.0 && plate_inertia_scale <= 1.0)) {
    fail("plate_inertia_scale", plate_inertia_scale, "must be in (0, 1]");
  }
  if (cycles < 1) fail("cycles", cycles, "must be >= 1");
  if (!(first_drop_height >= 0.0)) fail("first_drop_height", first_drop_height, "must be >= 0 [m]");
  if (!(redrop_gap >= 0.0)) fail("redrop_gap", redrop_gap, "must be >= 0 [m]");
  if (!(seating_force >= 0.0 && seating_force < stop_force)) {
    fail("seating_force", seating_force, "must be >= 0 and below stop_force [N]");
  }
  if (!(local_damping >= 0.0 && local_damping < 1.0)) {
    fail("local_damping", local_damping, "must be in [0, 1)");
  }
  if (loading == PlateLoading::kForcePulse) {
    if (!(pulse_duration > 0.0)) fail("pulse_duration", pulse_duration, "must be > 0 [s]");
    if (!(pulse_plate_mass > 0.0)) fail("pulse_plate_mass", pulse_plate_mass, "must be > 0 [kg]");
    if (!guided) {
      throw InputError(path + "/guided_plate", "false",
                       "must be true with loading \"force_pulse\" (a free plate pressed by a "
                       "force tilts on the heave)");
    }
    if (!(seating_force > 0.0)) {
      fail("seating_force", seating_force,
           "must be > 0 with loading \"force_pulse\": the pulse starts and ends there");
    }
  }
  if (!(max_cycle_time > 0.0)) fail("max_cycle_time", max_cycle_time, "must be > 0 [s]");
  if (!(porosity_slice > 0.0)) fail("porosity_slice", porosity_slice, "must be > 0 [m]");
}

namespace {

// The loading plate, a rigid clump put high above the layer (placed at each drop), with its
// weight: gravity on its (scaled) mass and the rest applied.
// `flat`: its orientation as created (its principal frame), to put it back flat at each drop.
ClumpId AddPlate(World& world, const PlateTestOptions& options, double plate_mass, double cx,
                 double cy, Quat& flat) {
  const Domain& d = world.domain();
  ClumpSpec plate_spec;
  plate_spec.shape = AddClumpTemplate(
      world, clumps::LoadingPlate(options.plate_diameter, options.plate_pebble_radius));
  plate_spec.material = kSteelMaterial;
  plate_spec.groups = kPlateGroup;
  // force_pulse: a light plate whose applied force is the pulse (force_pulse.h).
  const bool pulse = options.loading == PlateLoading::kForcePulse;
  plate_spec.mass = pulse ? options.pulse_plate_mass : plate_mass * options.plate_inertia_scale;
  plate_spec.position = {cx, cy, d.upper.z - 2.0 * options.plate_pebble_radius};
  const ClumpId plate = world.AddClump(plate_spec);
  flat = world.clumps().orientation[plate];
  if (options.guided) world.SetClumpFreeDofs(plate, kClumpMoveZ);
  // Gravity pulls on the plate's (scaled) mass; the rest of its weight is applied (exactly
  // nothing at scale 1, so that the default run is the one it always was).
  const double gravity_weight = plate_spec.mass * kGravity;
  const Vec3 weight_top_up = options.plate_inertia_scale == 1.0 || pulse
                                 ? Vec3{}
                                 : Vec3{0.0, 0.0, -(options.plate_weight - gravity_weight)};
  world.SetClumpAppliedForce(plate, weight_top_up);
  return plate;
}

// Unloading: the plate is raised at unload_speed, its weight carried, until it touches
// nothing (or its force fell to seating_force). Lifting it off in one step would release the
// layer's elastic energy at once and shoot the top particles out at metres per second (a fine
// sphere under a 5 kN contact at kn = 2e7 N/m leaves at about 17 m/s).
// The plate is driven at exactly unload_speed, every degree of freedom locked at that
// velocity (engine: SetClumpFreeDofs with a held velocity), as by a jack. (Lifting it in
// runs of 10 steps, so that the steps' passes fuse, measured no faster.)
void Unload(World& world, ClumpId plate, const PlateTestOptions& options,
            const InertialGauge& gauge, int cycle, CycleRecord& r, PlateTestResult& result) {
  world.SetClumpFreeDofs(plate, 0, Vec3{0.0, 0.0, options.unload_speed});
  const double unload_start = world.time();
  while (world.time() - unload_start < options.max_cycle_time) {
    const RunStatus status = world.Step();
    if (!status.ok()) {
      result.ok = false;
      result.message = fmt::format("cycle {} (unloading): {}", cycle, status.message);
      break;
    }
    const double force = world.clumps().contact_force[plate].z;
    if (force > 0.0) {
      r.inertial_number_max =
          std::max(r.inertial_number_max, gauge.At(world.clumps().velocity[plate].z, force));
    }
    if (force <= options.seating_force) break;
  }
  r.unload_duration = world.time() - unload_start;
  r.unloaded_height = world.clumps().position[plate].z;
}

// The layer's state after a cycle: porosity profile, the slabs beside the geogrid, its bonds.
void MeasureLayer(const World& world, const PreparedSpecimen& specimen,
                  const PlateTestOptions& options, CycleRecord& r) {
  r.porosity_profile =
      PorosityProfile(world, kAggregateGroup, 0.0, specimen.surface_height, options.porosity_slice);
  if (specimen.geogrid_spheres > 0) {
    const double plane = MeanHeight(world, kGeogridGroup);
    r.porosity_above_geogrid =
        SlabPorosity(world, kAggregateGroup, plane, plane + options.porosity_slice);
    r.porosity_below_geogrid =
        SlabPorosity(world, kAggregateGroup, plane - options.porosity_slice, plane);
    GeogridStatistics(world, r);
    r.particles_in_apertures = ParticlesCrossing(world, plane);
  }
}

// One drop cycle (the header's steps 1 to 4): released (from where it rests when `seated`),
// loaded to stop_force, unloaded; `seated` says how it ended. result.ok false: the cycle failed.
void DropCycle(World& world, ClumpId plate, const PlateTestOptions& options,
               const InertialGauge& gauge, const Quat& flat, int cycle, bool& seated,
               double& first_contact, CycleRecord& r, PlateTestResult& result) {
  const Domain& d = world.domain();
  const double cx = 0.5 * (d.lower.x + d.upper.x), cy = 0.5 * (d.lower.y + d.upper.y);
  const double plate_radius = 0.5 * options.plate_diameter;
  if (seated) {
    // Released where it rests: weight on, held velocity off.
    world.SetClumpVelocity(plate, Vec3{});
  } else {
    const double surface =
        HighestTopUnder(world, kAggregateGroup | kGeogridGroup, cx, cy, plate_radius);
    const double gap = cycle == 1 ? options.first_drop_height : options.redrop_gap;
    world.SetClumpPose(plate, {cx, cy, surface + gap + options.plate_pebble_radius}, flat);
    world.Prepare();
  }
  const double cycle_start = world.time();
  bool reached = false;
  double force = 0.0;
  while (world.time() - cycle_start < options.max_cycle_time) {
    // Single steps near the events a cycle reads (first contact, stop_force), runs of a few
    // steps elsewhere (a run fuses each step's integrate pass with the next one's predict).
    // The inertial number is read at the steps in contact that end a run.
    const bool far = !std::isnan(first_contact) && force < 0.8 * options.stop_force;
    const RunStatus status = world.Run(far ? 10 : 1);
    if (!status.ok()) {
      result.ok = false;
      result.message = fmt::format("cycle {}: {}", cycle, status.message);
      return;
    }
    force = world.clumps().contact_force[plate].z;
    r.peak_force = std::max(r.peak_force, force);
    if (force > 0.0) {
      r.inertial_number_max =
          std::max(r.inertial_number_max, gauge.At(world.clumps().velocity[plate].z, force));
    }
    if (std::isnan(first_contact) && force > 0.0) first_contact = world.clumps().position[plate].z;
    if (force >= options.stop_force) {
      reached = true;
      break;
    }
  }
  if (!reached) {
    result.ok = false;
    result.message = fmt::format(
        "cycle {}: the plate contact force reached only {:.4g} N of stop_force {:.4g} N within "
        "max_cycle_time {:.3g} s (plate centre {:.4g} m; the layer gave way or the plate is too "
        "light)",
        cycle, r.peak_force, options.stop_force, options.max_cycle_time,
        world.clumps().position[plate].z);
    return;
  }
  r.plate_height = world.clumps().position[plate].z;
  r.rut = first_contact - r.plate_height;
  Unload(world, plate, options, gauge, cycle, r, result);
  seated = options.seating_force > 0.0 && result.ok;
  // Free to fall again (guided vertically, if it was), at rest until released.
  world.SetClumpFreeDofs(plate, options.guided ? kClumpMoveZ : kAllDofs);
}

}  // namespace

PlateTestResult RunPlateTest(PreparedSpecimen& specimen, const PlateTestOptions& options,
                             const std::function<void(const CycleRecord&)>& on_cycle) {
  const auto start = std::chrono::steady_clock::now();
  World& world = specimen.world;
  const Domain& d = world.domain();
  const double cx = 0.5 * (d.lower.x + d.upper.x), cy = 0.5 * (d.lower.y + d.upper.y);
  const double plate_radius = 0.5 * options.plate_diameter;
  PlateTestResult result;
  result.pressure = options.stop_force / (std::numbers::pi * plate_radius * plate_radius);
  result.plate_mass = options.plate_weight / kGravity;

  world.SetLocalDamping(options.local_damping);
  Quat flat;
  const ClumpId plate = AddPlate(world, options, result.plate_mass, cx, cy, flat);
  world.Prepare();
  const std::int64_t step0 = world.step_count();
  const double t0 = world.time();
  const StageTimes times0 = world.stage_times();

  double first_contact = std::nan("");
  std::set<int> snapshots(options.snapshot_cycles.begin(), options.snapshot_cycles.end());
  const std::set<int> frame_cycles(options.frame_cycles.begin(), options.frame_cycles.end());
  std::unique_ptr<FrameFile> frames;
  if (!frame_cycles.empty() && !options.frame_stem.empty()) {
    frames = std::make_unique<FrameFile>(options.frame_stem);
    if (frame_cycles.count(0)) frames->Append(FrameOf(world, 0));
  }
  // The inertial number's grain size and density: the aggregate's (force_pulse.h).
  const InertialGauge gauge{plate_radius, MassMedianDiameter(world, kAggregateGroup),
                            options.aggregate_density, options.seating_force};
  const bool pulse = options.loading == PlateLoading::kForcePulse;
  bool seated = false;  // the plate rests on the layer at the seating force (seating_force > 0)
  for (int cycle = 1; cycle <= options.cycles; ++cycle) {
    const double cycle_start = world.time();
    CycleRecord r;
    r.cycle = cycle;
    if (pulse) {
      std::string failure;
      if (cycle == 1) {
        const double surface =
            HighestTopUnder(world, kAggregateGroup | kGeogridGroup, cx, cy, plate_radius);
        world.SetClumpPose(
            plate, {cx, cy, surface + options.redrop_gap + options.plate_pebble_radius}, flat);
        world.Prepare();
        failure = SeatPlate(world, plate, options, first_contact, r);
      }
      if (failure.empty()) failure = PulseCycle(world, plate, options, gauge, r);
      if (!failure.empty()) {
        result.ok = false;
        result.message = failure;
        break;
      }
      r.rut = first_contact - r.plate_height;
    } else {
      DropCycle(world, plate, options, gauge, flat, cycle, seated, first_contact, r, result);
      if (!result.ok) break;
    }
    r.duration = world.time() - cycle_start;
    MeasureLayer(world, specimen, options, r);
    result.cycles.push_back(r);
    if (on_cycle) on_cycle(r);
    if (frames && frame_cycles.count(cycle)) frames->Append(FrameOf(world, cycle));
    if (snapshots.count(cycle) && !options.snapshot_dir.empty()) {
      std::filesystem::create_directories(options.snapshot_dir);
      world.SaveSnapshot(fmt::format("{}/cycle-{:04d}.snap", options.snapshot_dir, cycle));
    }
  }
  result.first_contact_height = std::isnan(first_contact) ? 0.0 : first_contact;
  result.simulated_time = world.time() - t0;
  result.steps = world.step_count() - step0;
  result.stage_times = world.stage_times();
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k) {
    result.stage_times.seconds[k] -= times0.seconds[k];
  }
  result.stage_times.neighbor_rebuilds -= times0.neighbor_rebuilds;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace interlock::cyclic
