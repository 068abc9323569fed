// World: installing parallel bonds, keeping their slots across rebuilds and reading them (the
// bond stage of the step pipeline is in world_bond_stage.cc; the model is described in
// engine/parallel_bond.h).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/error.h"
#include "engine/format.h"
#include "engine/thread_ranges.h"
#include "engine/world.h"

namespace interlock {
namespace {

// Periodic image code (pair_list.h) of b relative to a by minimum image.
std::uint8_t MinimumImage(const Domain& domain, const Vec3& a, const Vec3& b) {
  const Vec3 length = domain.Lengths();
  const Vec3 d = b - a;
  int code[3] = {0, 0, 0};
  for (int axis = 0; axis < 3; ++axis) {
    if (!domain.periodic[axis]) continue;
    if (d[axis] > 0.5 * length[axis]) code[axis] = -1;
    if (d[axis] < -0.5 * length[axis]) code[axis] = 1;
  }
  return static_cast<std::uint8_t>((code[0] + 1) + 3 * (code[1] + 1) + 9 * (code[2] + 1));
}

}  // namespace

BondTypeId World::AddBondType(const BondProperties& p) {
  const std::string where = "bond type '" + p.name + "'";
  auto check = [&](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw InputError(where + " " + field, FormatNumber(value), rule);
  };
  check(p.radius_multiplier > 0.0 && std::isfinite(p.radius_multiplier), "radius_multiplier",
        p.radius_multiplier, "must be positive (the bond radius is λ·min(R1, R2))");
  check(p.normal_stiffness > 0.0 && std::isfinite(p.normal_stiffness), "normal_stiffness",
        p.normal_stiffness, "must be positive [Pa/m]");
  check(p.shear_stiffness >= 0.0 && std::isfinite(p.shear_stiffness), "shear_stiffness",
        p.shear_stiffness, "must be zero or positive [Pa/m]");
  check(p.tensile_strength > 0.0, "tensile_strength", p.tensile_strength,
        "must be positive [Pa] (infinity for an unbreakable bond)");
  check(p.shear_strength > 0.0, "shear_strength", p.shear_strength,
        "must be positive [Pa] (infinity for an unbreakable bond)");
  check(p.moment_contribution >= 0.0 && p.moment_contribution <= 1.0, "moment_contribution",
        p.moment_contribution, "must be in [0, 1]");
  check(p.bending_yield_stress > 0.0, "bending_yield_stress", p.bending_yield_stress,
        "must be positive [Pa] (infinity for elastic bending)");
  if (model_.bond_types.size() >= 65535) {
    throw InputError("bond types", std::to_string(model_.bond_types.size()), "at most 65535");
  }
  model_.bond_types.push_back(p);
  prepared_ = false;
  return static_cast<BondTypeId>(model_.bond_types.size() - 1);
}

std::size_t World::AddBond(BodyId a, BodyId b, BondTypeId type) {
  if (type >= model_.bond_types.size()) {
    throw InputError("bond type", std::to_string(type), "is not a bond type of this world");
  }
  const std::string where = "bond (" + std::to_string(a) + ", " + std::to_string(b) + ")";
  if (a == b) throw InputError(where, std::to_string(a), "a body cannot be bonded to itself");
  std::size_t slot_a = 0, slot_b = 0;
  try {
    slot_a = IndexOf(a);
    slot_b = IndexOf(b);
  } catch (const std::out_of_range&) {
    throw InputError(where, std::to_string(a) + ", " + std::to_string(b),
                     "both bodies must exist");
  }
  if (state_.bodies.clump[slot_a] != kNotInClump || state_.bodies.clump[slot_b] != kNotInClump) {
    throw InputError(where, "a pebble", "bonds join free spheres; a clump's pebbles are rigid");
  }
  BondList& bonds = state_.bonds;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if ((bonds.body_a[k] == a && bonds.body_b[k] == b) ||
        (bonds.body_a[k] == b && bonds.body_b[k] == a)) {
      throw InputError(where, "duplicate", "the two bodies are already bonded (bond " +
                                               std::to_string(k) + ")");
    }
  }
  const Bodies& bodies = state_.bodies;
  const std::uint8_t image =
      MinimumImage(state_.domain, bodies.position[slot_a], bodies.position[slot_b]);
  const Vec3 d = bodies.position[slot_b] - bodies.position[slot_a] +
                 ImageShifts(state_.domain)[image];
  const Vec3 length = state_.domain.Lengths();
  for (int axis = 0; axis < 3; ++axis) {
    if (state_.domain.periodic[axis] && std::abs(d[axis]) >= 0.5 * length[axis]) {
      throw InputError(where, FormatNumber(Norm(d)) + " m",
                       "a bond must be shorter than half the periodic box");
    }
  }
  const std::size_t k = bonds.size();
  bonds.Resize(k + 1);
  bonds.body_a[k] = a;
  bonds.body_b[k] = b;
  bonds.slot_a[k] = static_cast<std::uint32_t>(slot_a);
  bonds.slot_b[k] = static_cast<std::uint32_t>(slot_b);
  bonds.image[k] = image;
  bonds.type[k] = type;
  bonds.radius[k] = model_.bond_types[type].radius_multiplier *
                    std::min(bodies.radius[slot_a], bodies.radius[slot_b]);
  bonds.normal[k] = (1.0 / Norm(d)) * d;
  // Bonds change the stiffest connection of their bodies: re-derive the time step.
  prepared_ = false;
  return k;
}

std::size_t World::BondGroup(std::uint32_t group_mask, double gap_tolerance, BondTypeId type) {
  if (!(gap_tolerance >= 0.0) || !std::isfinite(gap_tolerance)) {
    throw InputError("bond gap tolerance", FormatNumber(gap_tolerance), "must be zero or positive");
  }
  const Bodies& b = state_.bodies;
  std::vector<std::size_t> members;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.groups[i] & group_mask) members.push_back(i);
  }
  // All pairs of members: O(m²) cheap tests, about 0.1 s for the 10⁴ spheres of a large
  // geogrid sheet, done once per scene (the generators bond explicitly and skip this).
  const auto shifts = ImageShifts(state_.domain);
  double r_max = 0.0;
  for (std::size_t i : members) r_max = std::max(r_max, b.radius[i]);
  const double reach = 2.0 * r_max + gap_tolerance;
  std::vector<std::pair<BodyId, BodyId>> found;
  for (std::size_t u = 0; u < members.size(); ++u) {
    for (std::size_t w = u + 1; w < members.size(); ++w) {
      const std::size_t i = members[u], j = members[w];
      const std::uint8_t image = MinimumImage(state_.domain, b.position[i], b.position[j]);
      const Vec3 d = b.position[j] - b.position[i] + shifts[image];
      if (std::abs(d.x) > reach || std::abs(d.y) > reach || std::abs(d.z) > reach) continue;
      if (Norm(d) - b.radius[i] - b.radius[j] <= gap_tolerance) {
        found.emplace_back(b.id[i], b.id[j]);
      }
    }
  }
  for (const auto& [a, c] : found) AddBond(a, c, type);
  return found.size();
}

void World::RefreshBondSlots(const std::vector<std::uint32_t>& new_slot_of_old) {
  BondList& bonds = state_.bonds;
  const Bodies& b = state_.bodies;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    bonds.slot_a[k] = new_slot_of_old[bonds.slot_a[k]];
    bonds.slot_b[k] = new_slot_of_old[bonds.slot_b[k]];
    // Positions were just wrapped into the box: the image of each bond may have changed.
    bonds.image[k] = MinimumImage(state_.domain, b.position[bonds.slot_a[k]],
                                  b.position[bonds.slot_b[k]]);
  }
}

void World::AssignBondsToThreads() {
  // A thread that updates a bond writes the forces of both its bodies. If those bodies lie in
  // another thread's range of slots, every write hits a cache line the other core has just
  // written in the integrate stage: the bond stage then took as long on two threads as on one
  // (perf, the cyclic plate test). So each thread takes the bonds whose first body it owns.
  const BondList& bonds = state_.bonds;
  const std::size_t count = bonds.size();
  bond_thread_start_.assign(threads_ + 1, 0);
  std::vector<int> owner(count);
  for (std::size_t k = 0; k < count; ++k) {
    int t = 0;
    while (t + 1 < threads_ && bonds.slot_a[k] >= body_split_[t + 1]) ++t;
    owner[k] = t;
    bond_thread_start_[t + 1]++;
  }
  for (int t = 0; t < threads_; ++t) bond_thread_start_[t + 1] += bond_thread_start_[t];
  std::vector<std::size_t> fill(bond_thread_start_.begin(), bond_thread_start_.end() - 1);
  bond_order_.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    bond_order_[fill[owner[k]]++] = static_cast<std::uint32_t>(k);
  }
}

void World::ResolveBondTable() {
  bond_table_.clear();
  for (const BondProperties& p : model_.bond_types) {
    BondCoefficients c;
    c.radius_multiplier = p.radius_multiplier;
    c.normal_stiffness = p.normal_stiffness;
    c.shear_stiffness = p.shear_stiffness;
    c.tensile_strength = p.tensile_strength;
    c.shear_strength = p.shear_strength;
    c.moment_contribution = p.moment_contribution;
    c.bending_yield_stress = p.bending_yield_stress;
    bond_table_.push_back(c);
  }
}

void World::AddBondStiffness(std::vector<double>& translational,
                             std::vector<double>& rotational) const {
  // Each intact bond adds to both of its bodies the stiffest of its translational springs
  // (k̄n·Ā, k̄s·Ā) and of its rotational ones (k̄n·Ī, k̄s·J̄), plus the rotational stiffness its
  // shear spring exerts through the lever arm (k̄s·Ā·R²) — PFC 5.0 "Timestep Determination"
  // sums the stiffnesses of all contacts of a body.
  const BondList& bonds = state_.bonds;
  const Bodies& b = state_.bodies;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (bonds.broken[k]) continue;
    const BondCoefficients& c = bond_table_[bonds.type[k]];
    const BondSection s = BondSection::OfRadius(bonds.radius[k]);
    const double k_trans = std::max(c.normal_stiffness, c.shear_stiffness) * s.area;
    const double k_rot =
        std::max(c.normal_stiffness * s.inertia, c.shear_stiffness * s.polar);
    for (std::uint32_t slot : {bonds.slot_a[k], bonds.slot_b[k]}) {
      const double r = b.radius[slot];
      translational[slot] += k_trans;
      rotational[slot] += k_rot + c.shear_stiffness * s.area * r * r;
    }
  }
}

BondReport World::BondStateAt(std::size_t k) const {
  const BondList& bonds = state_.bonds;
  if (k >= bonds.size()) throw std::out_of_range("no bond " + std::to_string(k));
  BondReport r;
  r.body_a = bonds.body_a[k];
  r.body_b = bonds.body_b[k];
  r.broken = bonds.broken[k] != 0;
  r.normal_force = bonds.normal_force[k];
  r.shear_force = Norm(bonds.shear_force[k]);
  r.twist_moment = std::abs(bonds.twist_moment[k]);
  r.bending_moment = Norm(bonds.bending_moment[k]);
  const BondProperties& p = model_.bond_types[bonds.type[k]];
  BondCoefficients c;
  c.moment_contribution = p.moment_contribution;
  BondStresses(c, BondSection::OfRadius(bonds.radius[k]), bonds.normal_force[k],
               bonds.shear_force[k], bonds.twist_moment[k], bonds.bending_moment[k],
               r.normal_stress, r.shear_stress);
  const Bodies& b = state_.bodies;
  const Vec3 xa = b.position[bonds.slot_a[k]];
  const Vec3 d = b.position[bonds.slot_b[k]] - xa + ImageShifts(state_.domain)[bonds.image[k]];
  r.normal = Norm(d) > 0.0 ? (1.0 / Norm(d)) * d : Vec3{};
  r.midpoint = state_.domain.Wrap(xa + 0.5 * d);
  return r;
}

std::size_t World::BrokenBondCount() const {
  return static_cast<std::size_t>(
      std::count(state_.bonds.broken.begin(), state_.bonds.broken.end(), std::uint8_t{1}));
}

double World::BondStrainEnergy() const {
  const BondList& bonds = state_.bonds;
  double e = 0.0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (bonds.broken[k]) continue;
    const BondProperties& c = model_.bond_types[bonds.type[k]];
    e += BondEnergy(c.normal_stiffness, c.shear_stiffness, BondSection::OfRadius(bonds.radius[k]),
                    bonds.normal_force[k], bonds.shear_force[k], bonds.twist_moment[k],
                    bonds.bending_moment[k]);
  }
  return e;
}


}  // namespace interlock
