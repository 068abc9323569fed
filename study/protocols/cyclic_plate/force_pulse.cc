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

double ServoVelocity(double target, double force, int contacts, double kn, double dt,
                     double max_speed) {
  const double k_est = std::max(contacts, 1) * kn;
  const double gain = kServoFraction / (k_est * dt);
  return std::clamp(-gain * (target - force), -max_speed, max_speed);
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

int ContactsUnder(const World& world, std::uint32_t group_mask, double x, double y,
                  double plate_radius, double underside) {
  const Domain& d = world.domain();
  const Bodies& b = world.bodies();
  int n = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask) || b.position[i].z + b.radius[i] < underside) continue;
    const Vec3 delta = d.MinimumImage(Vec3{b.position[i].x - x, b.position[i].y - y, 0.0});
    if (delta.x * delta.x + delta.y * delta.y < plate_radius * plate_radius) ++n;
  }
  return n;
}

namespace {

// One step with the plate's velocity held at the servo's answer to `target` (the force wanted
// after the step): the error is the last step's measured force against it.
RunStatus ServoStep(World& world, const ServoPlate& p, const PlateTestOptions& o, double target) {
  const Clumps& c = world.clumps();
  const double force = c.contact_force[p.plate].z;
  const double underside = c.position[p.plate].z - p.pebble_radius;
  const int contacts =
      ContactsUnder(world, kAggregateGroup | kGeogridGroup, p.cx, p.cy, p.radius, underside);
  const double vz = ServoVelocity(target, force, contacts, o.contact_normal_stiffness,
                                  world.time_step(), o.servo_max_speed);
  world.SetClumpFreeDofs(p.plate, 0, Vec3{0.0, 0.0, vz});
  return world.Step();
}

}  // namespace

std::string ApproachSeat(World& world, const ServoPlate& p, const PlateTestOptions& o,
                         const InertialGauge& gauge, double& first_contact, CycleRecord& r) {
  const double start = world.time();
  while (world.time() - start < o.max_cycle_time) {
    const RunStatus status = ServoStep(world, p, o, o.seating_force);
    if (!status.ok()) return "cycle 1 (approach): " + status.message;
    const double force = world.clumps().contact_force[p.plate].z;
    if (force <= 0.0) continue;
    if (std::isnan(first_contact)) first_contact = world.clumps().position[p.plate].z;
    r.peak_force = std::max(r.peak_force, force);
    r.inertial_number_max =
        std::max(r.inertial_number_max, gauge.At(world.clumps().velocity[p.plate].z, force));
    if (force >= 0.9 * o.seating_force) return "";
  }
  return fmt::format(
      "cycle 1 (approach): the plate's force did not reach the seating force {:.4g} N within "
      "max_cycle_time {:.3g} s (plate centre {:.4g} m)",
      o.seating_force, o.max_cycle_time, world.clumps().position[p.plate].z);
}

std::string PulseCycle(World& world, const ServoPlate& p, const PlateTestOptions& o,
                       const InertialGauge& gauge, CycleRecord& r) {
  const double t0 = world.time();
  const double dt = world.time_step();
  const double T = o.pulse_duration;
  bool read = false;
  // Steps until t reaches T (to half a step: the pulse ends on the step nearest T).
  while (world.time() - t0 < T - 0.5 * dt) {
    const double next = world.time() - t0 + dt;
    const RunStatus status =
        ServoStep(world, p, o, PulseTarget(next, T, o.seating_force, o.stop_force));
    if (!status.ok()) return fmt::format("cycle {}: {}", r.cycle, status.message);
    const double t = world.time() - t0;
    const Clumps& c = world.clumps();
    const double force = c.contact_force[p.plate].z;
    const double target = PulseTarget(t, T, o.seating_force, o.stop_force);
    r.peak_force = std::max(r.peak_force, force);
    r.tracking_error = std::max(r.tracking_error, std::abs(force - target) / o.stop_force);
    r.inertial_number_max = std::max(r.inertial_number_max, gauge.At(c.velocity[p.plate].z, force));
    if (!read && t >= 0.5 * T - 0.5 * dt) {
      r.plate_height = c.position[p.plate].z;
      read = true;
    }
  }
  r.unloaded_height = world.clumps().position[p.plate].z;
  r.unload_duration = world.time() - t0 - 0.5 * T;
  return "";
}

}  // namespace interlock::cyclic
