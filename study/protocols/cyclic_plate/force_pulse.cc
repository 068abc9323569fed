#include "study/protocols/cyclic_plate/force_pulse.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace interlock::cyclic {

double PulseTarget(double t, double duration, double seat, double peak) {
  const double s = std::sin(std::numbers::pi * std::clamp(t / duration, 0.0, 1.0));
  return seat + (peak - seat) * s * s;
}

double InertialNumber(double plate_speed, double plate_radius, double diameter, double pressure,
                      double density) {
  const double shear_rate = std::abs(plate_speed) / plate_radius;
  return shear_rate * diameter / std::sqrt(pressure / density);
}

double InertialGauge::At(double plate_speed, double force) const {
  const double area = std::numbers::pi * plate_radius * plate_radius;
  const double pressure = std::max(force, seat_force) / area;
  if (!(pressure > 0.0)) return 0.0;  // no seating force and no contact: nothing is loaded
  return InertialNumber(plate_speed, plate_radius, diameter, pressure, density);
}

double MassMedianDiameter(const World& world, std::uint32_t group_mask) {
  const Bodies& b = world.bodies();
  std::vector<std::pair<double, double>> radius_mass;  // (r, r³)
  double total = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask)) continue;
    const double r = b.radius[i];
    radius_mass.emplace_back(r, r * r * r);
    total += r * r * r;
  }
  if (radius_mass.empty()) return 0.0;
  std::sort(radius_mass.begin(), radius_mass.end());
  double below = 0.0;
  for (const auto& [r, m] : radius_mass) {
    below += m;
    if (below >= 0.5 * total) return 2.0 * r;
  }
  return 2.0 * radius_mass.back().first;
}

namespace {

constexpr double kGravity = 9.81;  // [m/s²], as the plate's weight in plate_load.cc

// Sets the plate's applied force so that, with gravity on its own mass, `down` newtons press it
// down (the applied part is upward where the mass alone weighs more).
void PressDown(World& world, ClumpId plate, double down) {
  const double weight = world.clumps().mass[plate] * kGravity;
  world.SetClumpAppliedForce(plate, Vec3{0.0, 0.0, -(down - weight)});
}

}  // namespace

std::string SeatPlate(World& world, ClumpId plate, const PlateTestOptions& o,
                      double& first_contact, CycleRecord& r) {
  PressDown(world, plate, o.seating_force);
  const double start = world.time();
  double contact_time = std::nan("");
  while (world.time() - start < o.max_cycle_time) {
    // Single steps until the first contact (the rut's zero is read there), blocks after it.
    const RunStatus status = world.Run(std::isnan(first_contact) ? 1 : kPulseBlockSteps);
    if (!status.ok()) return "cycle 1 (seating): " + status.message;
    r.peak_force = std::max(r.peak_force, world.clumps().contact_force[plate].z);
    if (std::isnan(first_contact)) {
      if (world.clumps().contact_force[plate].z > 0.0) {
        first_contact = world.clumps().position[plate].z;
        contact_time = world.time();
      }
      continue;
    }
    if (world.time() - contact_time >= o.pulse_duration) return "";
  }
  return fmt::format(
      "cycle 1 (seating): the plate, pressed by the seating force {:.4g} N, did not come to rest "
      "on the layer within max_cycle_time {:.3g} s (plate centre {:.4g} m)",
      o.seating_force, o.max_cycle_time, world.clumps().position[plate].z);
}

std::string PulseCycle(World& world, ClumpId plate, const PlateTestOptions& o,
                       const InertialGauge& gauge, CycleRecord& r) {
  const double t0 = world.time();
  const double dt = world.time_step();
  const double T = o.pulse_duration;
  const double block = kPulseBlockSteps * dt;
  bool read = false;
  const double window = T / kInertialWindows;
  double window_start = 0.0, window_z = world.clumps().position[plate].z;
  // Blocks until t reaches T (to half a block: the pulse ends on the block end nearest T); each
  // block is pressed by the target at its middle.
  while (world.time() - t0 < T - 0.5 * block) {
    const double middle = world.time() - t0 + 0.5 * block;
    PressDown(world, plate, PulseTarget(middle, T, o.seating_force, o.stop_force));
    const RunStatus status = world.Run(kPulseBlockSteps);
    if (!status.ok()) return fmt::format("cycle {}: {}", r.cycle, status.message);
    const double t = world.time() - t0;
    const double force = world.clumps().contact_force[plate].z;
    const double target = PulseTarget(t, T, o.seating_force, o.stop_force);
    r.peak_force = std::max(r.peak_force, force);
    r.tracking_error = std::max(r.tracking_error, std::abs(force - target) / o.stop_force);
    // The inertial number from the plate's mean speed over a twentieth of the pulse: the light
    // plate's own speed jitters as single stones slip under it, which is not the layer's
    // deformation rate.
    if (t >= window_start + window - 0.5 * block) {
      const double z = world.clumps().position[plate].z;
      const double speed = (z - window_z) / (t - window_start);
      r.inertial_number_max = std::max(r.inertial_number_max, gauge.At(speed, force));
      window_start = t;
      window_z = z;
    }
    if (!read && t >= 0.5 * T - 0.5 * block) {
      r.plate_height = world.clumps().position[plate].z;
      read = true;
    }
  }
  PressDown(world, plate, o.seating_force);
  r.unloaded_height = world.clumps().position[plate].z;
  r.unload_duration = world.time() - t0 - 0.5 * T;
  return "";
}

}  // namespace interlock::cyclic
