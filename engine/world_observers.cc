// World: observers computed from the state (contacts, energy, memory).
#include <algorithm>

#include "engine/rolling_resistance.h"
#include "engine/world.h"

namespace interlock {

std::size_t World::ContactCount() const {
  std::size_t count = 0;
  for (std::uint8_t t : state_.pairs.touching) count += t;
  return count;
}

double World::CoordinationNumber() const {
  const std::size_t n = state_.bodies.size();
  return n ? 2.0 * static_cast<double>(ContactCount()) / static_cast<double>(n) : 0.0;
}

EnergyReport World::Energy() const {
  EnergyReport r;
  const Bodies& b = state_.bodies;
  const Vec3 g = model_.options.gravity;
  const Clumps& c = state_.clumps;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.inv_mass[k] > 0.0) r.kinetic_translational += 0.5 * SquaredNorm(c.velocity[k]) / c.inv_mass[k];
    r.kinetic_rotational += 0.5 * Dot(c.angular_velocity[k], c.angular_momentum[k]);
    r.potential -= c.mass[k] * Dot(g, c.position[k]);
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.clump[i] != kNotInClump) continue;  // counted with its clump
    if (b.inv_mass[i] > 0.0) {
      r.kinetic_translational += 0.5 * SquaredNorm(b.velocity[i]) / b.inv_mass[i];
    }
    if (b.inv_inertia[i] > 0.0) {
      r.kinetic_rotational += 0.5 * SquaredNorm(b.angular_velocity[i]) / b.inv_inertia[i];
    }
    if (b.inv_mass[i] > 0.0) r.potential -= b.mass[i] * Dot(g, b.position[i]);
  }
  // Strain energy F²/(2k) of the springs of every touching contact.
  const std::size_t m = model_.materials.size();
  const auto shifts = ImageShifts(state_.domain);
  const PairList& p = state_.pairs;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!p.touching[k]) continue;
    const std::uint32_t i = p.first[k], j = p.second[k];
    const LinearCoefficients& c = pair_table_[b.material[i] * m + b.material[j]];
    const double dist = Norm(b.position[j] - b.position[i] + shifts[p.image[k]]);
    const double overlap = std::max(0.0, b.radius[i] + b.radius[j] - dist);
    r.strain += 0.5 * c.kn * overlap * overlap + 0.5 * SquaredNorm(p.shear[k]) / c.ks;
    const double kr = RollingStiffness(c, b.radius[i] * b.radius[j] / (b.radius[i] + b.radius[j]));
    if (kr > 0.0) r.strain += 0.5 * SquaredNorm(p.rolling[k]) / kr;
  }
  const WallPairList& wp = state_.wall_pairs;
  WallContactGeometry geo;
  for (std::size_t k = 0; k < wp.size(); ++k) {
    if (!wp.touching[k]) continue;
    const std::uint32_t i = wp.body[k];
    const LinearCoefficients& c = wall_table_[wp.wall[k]];
    double overlap = 0.0;
    if (WallGeometry(model_.walls[wp.wall[k]], state_.walls[wp.wall[k]], state_.domain,
                     b.position[i], b.radius[i], 0.0, geo)) {
      overlap = std::max(0.0, geo.overlap);
    }
    r.strain += 0.5 * c.kn * overlap * overlap + 0.5 * SquaredNorm(wp.shear[k]) / c.ks;
    const double kr = RollingStiffness(c, b.radius[i]);
    if (kr > 0.0) r.strain += 0.5 * SquaredNorm(wp.rolling[k]) / kr;
  }
  r.bond_strain = BondStrainEnergy();
  r.flows = state_.energy;
  return r;
}

namespace {
template <typename T>
std::size_t Bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::size_t World::MemoryBytes() const {
  const Bodies& b = state_.bodies;
  std::size_t bytes = Bytes(b.position) + Bytes(b.velocity) + Bytes(b.angular_velocity) +
                      Bytes(b.force) + Bytes(b.torque) + Bytes(b.radius) + Bytes(b.inv_mass) +
                      Bytes(b.inv_inertia) + Bytes(b.mass) + Bytes(b.material) + Bytes(b.id) +
                      Bytes(b.groups) + Bytes(b.applied_force) + Bytes(state_.position_at_build) +
                      Bytes(b.clump);
  const Clumps& c = state_.clumps;
  bytes += Bytes(c.position) + Bytes(c.velocity) + Bytes(c.orientation) +
           Bytes(c.angular_momentum) + Bytes(c.angular_velocity) + Bytes(c.force) +
           Bytes(c.torque) + Bytes(c.contact_force) + Bytes(c.inv_mass) + Bytes(c.principal_inertia) + Bytes(c.mass) +
           Bytes(c.true_inertia) + Bytes(c.first_pebble) + Bytes(c.pebble_slot) +
           Bytes(c.pebble_offset) + Bytes(c.pebble_image) + Bytes(c.pebble_body);
  const BondList& bl = state_.bonds;
  bytes += Bytes(bl.body_a) + Bytes(bl.body_b) + Bytes(bl.slot_a) + Bytes(bl.slot_b) +
           Bytes(bl.image) + Bytes(bl.type) + Bytes(bl.radius) + Bytes(bl.normal_force) +
           Bytes(bl.shear_force) + Bytes(bl.twist_moment) + Bytes(bl.bending_moment) +
           Bytes(bl.broken) + Bytes(bl.broken_at_time) + Bytes(bl.normal);
  const PairList& p = state_.pairs;
  bytes += Bytes(p.first) + Bytes(p.second) + Bytes(p.image) + Bytes(p.shear) + Bytes(p.rolling) +
           Bytes(p.touching) +
           Bytes(p.coefficients) + Bytes(p.start);
  const WallPairList& w = state_.wall_pairs;
  bytes += Bytes(w.wall) + Bytes(w.body) + Bytes(w.shear) + Bytes(w.rolling) + Bytes(w.touching);
  for (const auto& f : force_buffers_) bytes += Bytes(f);
  for (const auto& f : torque_buffers_) bytes += Bytes(f);
  return bytes + search_.MemoryBytes();
}

}  // namespace interlock
