// World: rigid clumps — placing them, keeping their pebbles' slots and periodic images across
// rebuilds, and the two per-step passes (predict: half kick, drift, free rotation, pebbles
// follow; integrate: gather pebble forces, gravity, damping, half kick). Velocity Verlet for
// the translation; for the rotation the symplectic splitting of RotateFree (clump_shape.cc)
// between two half kicks of the angular momentum, as in Dullweber et al. (1997).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/error.h"
#include "engine/format.h"
#include "engine/free_rotation.h"
#include "engine/local_damping.h"
#include "engine/world.h"

namespace interlock {
namespace {


// Fewer clumps than this are integrated by one thread: starting and joining a team costs a
// few microseconds (3.5 µs on this project's 2-core machine), more than one loading plate's
// 300 pebbles take, and the other thread would only wait.
constexpr std::int64_t kParallelClumps = 16;

// Holds a guided clump's locked degrees of freedom (Clumps::free_dofs): the linear velocity
// components it may not move along at those of its held velocity, its angular momentum at zero
// if it may not rotate.
void HoldLockedDofs(Clumps& c, std::size_t k) {
  const std::uint8_t dofs = c.free_dofs[k];
  const Vec3 held = c.held_velocity[k];
  if (!(dofs & kClumpMoveX)) c.velocity[k].x = held.x;
  if (!(dofs & kClumpMoveY)) c.velocity[k].y = held.y;
  if (!(dofs & kClumpMoveZ)) c.velocity[k].z = held.z;
  if (!(dofs & kClumpRotate)) c.angular_momentum[k] = Vec3{};
}

// The guide's reaction: the locked components of the force and the whole torque of a clump
// that may not rotate are taken away before they kick the velocity, so that neither half kick
// moves the clump along a locked direction (holding the velocity after the second kick alone
// let the first one drift it by dt²·F/(2m) per step, and turn a non-rotating plate a little at
// every step).
void RemoveGuideReaction(std::uint8_t dofs, Vec3& f, Vec3& tq) {
  if (!(dofs & kClumpMoveX)) f.x = 0.0;
  if (!(dofs & kClumpMoveY)) f.y = 0.0;
  if (!(dofs & kClumpMoveZ)) f.z = 0.0;
  if (!(dofs & kClumpRotate)) tq = Vec3{};
}

}  // namespace

ClumpShapeId World::AddClumpShape(const ClumpShapeSpec& spec) {
  model_.clump_shapes.push_back(ComputeClumpShape(spec));
  return static_cast<ClumpShapeId>(model_.clump_shapes.size() - 1);
}

ClumpId World::AddClump(const ClumpSpec& spec) {
  if (spec.shape >= model_.clump_shapes.size()) {
    throw InputError("clump shape", std::to_string(spec.shape), "is not a shape of this world");
  }
  const ClumpShape& shape = model_.clump_shapes[spec.shape];
  const std::string where = "clump of shape '" + shape.name + "'";
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale)) {
    throw InputError(where + " scale", FormatNumber(spec.scale), "must be positive");
  }
  if (spec.material >= model_.materials.size()) {
    throw InputError(where + " material", std::to_string(spec.material), "is not a material");
  }
  if (spec.mass < 0.0 || spec.density < 0.0) {
    throw InputError(where + " mass/density", FormatNumber(std::min(spec.mass, spec.density)),
                     "must not be negative (0: from the material)");
  }
  const double s = spec.scale;
  const double volume = shape.volume * s * s * s;
  double density = spec.density > 0.0 ? spec.density : model_.materials[spec.material].density;
  if (spec.mass > 0.0) density = spec.mass / volume;
  const double mass = density * volume;
  const Quat q = Normalized(spec.orientation * shape.principal_frame);
  const Vec3 com = spec.position + Rotate(spec.orientation, s * shape.center_of_mass);

  Clumps& c = state_.clumps;
  const ClumpId id = static_cast<ClumpId>(c.size());
  c.position.push_back(com);
  c.velocity.push_back(spec.velocity);
  c.orientation.push_back(q);
  c.angular_momentum.push_back({});
  c.angular_velocity.push_back(spec.angular_velocity);
  c.force.push_back({});
  c.torque.push_back({});
  c.contact_force.push_back({});
  c.inv_mass.push_back(0.0);
  c.principal_inertia.push_back({});
  c.mass.push_back(mass);
  c.true_inertia.push_back(density * s * s * s * s * s * shape.principal_inertia);
  c.momentum_pending.push_back(1);
  c.shape.push_back(spec.shape);
  c.scale.push_back(s);
  c.applied_force.push_back({});
  c.free_dofs.push_back(kAllDofs);
  c.held_velocity.push_back({});
  if (c.first_pebble.empty()) c.first_pebble.push_back(0);
  for (std::size_t k = 0; k < shape.pebbles.size(); ++k) {
    const Vec3 offset = s * shape.body_offsets[k];
    const Vec3 arm = Rotate(q, offset);
    SphereSpec pebble;
    pebble.position = com + arm;
    pebble.radius = s * shape.pebbles[k].radius;
    pebble.material = spec.material;
    pebble.groups = spec.groups;
    pebble.velocity = spec.velocity + Cross(spec.angular_velocity, arm);
    pebble.angular_velocity = spec.angular_velocity;
    // The whole sphere's mass at the clump's density: what the time step needs to know.
    pebble.mass = density * 4.0 / 3.0 * std::numbers::pi * std::pow(pebble.radius, 3);
    const BodyId body = AddSphere(pebble);
    state_.bodies.clump.back() = id;
    c.pebble_slot.push_back(static_cast<std::uint32_t>(state_.bodies.size() - 1));
    c.pebble_offset.push_back(offset);
    c.pebble_image.push_back({});
    c.pebble_body.push_back(body);
  }
  c.first_pebble.push_back(static_cast<std::uint32_t>(c.pebble_slot.size()));
  return id;
}

std::vector<BodyId> World::PebblesOf(ClumpId clump) const {
  const Clumps& c = state_.clumps;
  if (clump >= c.size()) throw std::out_of_range("no clump " + std::to_string(clump));
  return {c.pebble_body.begin() + c.first_pebble[clump],
          c.pebble_body.begin() + c.first_pebble[clump + 1]};
}

ClumpId World::ClumpOf(BodyId body) const { return state_.bodies.clump[IndexOf(body)]; }

void World::SetClumpVelocity(ClumpId clump, const Vec3& velocity) {
  // The pebbles follow at once: a caller that drives a clump step by step (a plate raised at a
  // set speed) must not pay for a whole Prepare() at every step.
  Clumps& c = state_.clumps;
  c.velocity.at(clump) = velocity;
  Bodies& b = state_.bodies;
  for (std::uint32_t p = c.first_pebble[clump]; p < c.first_pebble[clump + 1]; ++p) {
    const Vec3 arm = Rotate(c.orientation[clump], c.pebble_offset[p]);
    b.velocity[c.pebble_slot[p]] = velocity + Cross(c.angular_velocity[clump], arm);
  }
}

void World::SetClumpAngularVelocity(ClumpId clump, const Vec3& angular_velocity) {
  state_.clumps.angular_velocity.at(clump) = angular_velocity;
  state_.clumps.momentum_pending.at(clump) = 1;
  prepared_ = false;
}

void World::SetClumpFreeDofs(ClumpId clump, std::uint8_t dofs, const Vec3& held_velocity) {
  if (dofs > kAllDofs) {
    throw InputError("clump " + std::to_string(clump) + " free_dofs", std::to_string(dofs),
                     "must combine kClumpMoveX/Y/Z and kClumpRotate (0 .. 15)");
  }
  if (!IsFinite(held_velocity)) {
    throw InputError("clump " + std::to_string(clump) + " held_velocity", "not finite",
                     "must be finite (m/s)");
  }
  Clumps& c = state_.clumps;
  c.free_dofs.at(clump) = dofs;
  c.held_velocity.at(clump) = held_velocity;
  RemoveGuideReaction(dofs, c.force[clump], c.torque[clump]);  // the next step's first kick
  // The locked motion stops now, not after the next step's first drift.
  HoldLockedDofs(c, clump);
  if (!(dofs & kClumpRotate)) {
    c.angular_velocity[clump] = Vec3{};
    c.momentum_pending[clump] = 0;
  }
  prepared_ = false;  // the pebbles' velocities follow at the next Prepare
}

void World::SetClumpAppliedForce(ClumpId clump, const Vec3& force) {
  state_.clumps.applied_force.at(clump) = force;
}

void World::SetClumpPose(ClumpId clump, const Vec3& center_of_mass, const Quat& orientation) {
  Clumps& c = state_.clumps;
  if (clump >= c.size()) throw std::out_of_range("no clump " + std::to_string(clump));
  if (!IsFinite(center_of_mass)) {
    throw InputError("clump " + std::to_string(clump) + " position", "not finite", "must be finite");
  }
  c.position[clump] = center_of_mass;
  c.orientation[clump] = Normalized(orientation);
  c.velocity[clump] = Vec3{};
  c.angular_velocity[clump] = Vec3{};
  c.angular_momentum[clump] = Vec3{};
  c.force[clump] = Vec3{};
  c.torque[clump] = Vec3{};
  Bodies& b = state_.bodies;
  for (std::uint32_t p = c.first_pebble[clump]; p < c.first_pebble[clump + 1]; ++p) {
    const std::uint32_t i = c.pebble_slot[p];
    b.position[i] = center_of_mass + Rotate(c.orientation[clump], c.pebble_offset[p]);
    c.pebble_image[p] = Vec3{};
    b.velocity[i] = Vec3{};
    b.angular_velocity[i] = Vec3{};
  }
  // Rebuild the lists (keeping the other contacts' history) and the forces at the next step.
  rebuild_pending_ = true;
  state_.forces_valid = false;
  prepared_ = false;
}

void World::ResolveClumpMasses() {
  Clumps& c = state_.clumps;
  Bodies& b = state_.bodies;
  const double scale = model_.options.mass_scale;
  for (std::size_t k = 0; k < c.size(); ++k) {
    c.inv_mass[k] = 1.0 / (c.mass[k] * scale);
    c.principal_inertia[k] = scale * c.true_inertia[k];
    if (c.momentum_pending[k]) {
      // L = R·diag(I)·Rᵀ·ω, once: afterwards ω is derived from L, so snapshots stay exact.
      const Vec3 w = RotateInverse(c.orientation[k], c.angular_velocity[k]);
      const Vec3 inertia = c.principal_inertia[k];
      c.angular_momentum[k] =
          Rotate(c.orientation[k], Vec3{inertia.x * w.x, inertia.y * w.y, inertia.z * w.z});
      c.momentum_pending[k] = 0;
    }
    for (std::uint32_t p = c.first_pebble[k]; p < c.first_pebble[k + 1]; ++p) {
      const std::uint32_t i = c.pebble_slot[p];
      b.inv_mass[i] = c.inv_mass[k];
      b.inv_inertia[i] = 0.0;  // pebbles do not rotate on their own
      const Vec3 arm = Rotate(c.orientation[k], c.pebble_offset[p]);
      b.velocity[i] = c.velocity[k] + Cross(c.angular_velocity[k], arm);
      b.angular_velocity[i] = c.angular_velocity[k];
    }
  }
}

void World::RefreshClumps(const std::vector<std::uint32_t>& new_slot_of_old) {
  Clumps& c = state_.clumps;
  Bodies& b = state_.bodies;
  for (std::uint32_t& slot : c.pebble_slot) slot = new_slot_of_old[slot];
  const Domain& d = state_.domain;
  for (std::size_t k = 0; k < c.size(); ++k) {
    c.position[k] = d.Wrap(c.position[k]);
    for (std::uint32_t p = c.first_pebble[k]; p < c.first_pebble[k + 1]; ++p) {
      const Vec3 base = c.position[k] + Rotate(c.orientation[k], c.pebble_offset[p]);
      const Vec3 wrapped = d.Wrap(base);
      c.pebble_image[p] = wrapped - base;
      b.position[c.pebble_slot[p]] = base + c.pebble_image[p];
    }
  }
}

void World::DropExcludedPairs() {
  PairList& p = state_.pairs;
  const std::vector<std::uint32_t>& clump = state_.bodies.clump;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::uint32_t a = clump[p.first[k]];
    if (a != kNotInClump && a == clump[p.second[k]]) continue;
    if (!pair_interacts_[p.coefficients[k]]) continue;
    p.first[kept] = p.first[k];
    p.second[kept] = p.second[k];
    p.image[kept] = p.image[k];
    p.shear[kept] = p.shear[k];
    p.rolling[kept] = p.rolling[k];
    p.touching[kept] = p.touching[k];
    p.coefficients[kept] = p.coefficients[k];
    ++kept;
  }
  p.Resize(kept);
  p.IndexByFirst(state_.bodies.size());
}

namespace {

// The first half of a clump's step: half kick with the forces of the last step, drift, free
// rotation, and the pebbles follow (positions, velocities; forces cleared for the contact
// stage). Shared by the predict stage and by the integrate pass running on into the next step.
// Each returns the largest squared pebble displacement since the last rebuild.
//
// It comes in three parts so that two clumps can share the free rotation's lanes
// (engine/free_rotation.h): the kick and drift, which return the body-frame angular momentum;
// the rotation; and the pebbles placed from the new orientation. `rotation` is the clump's
// rotation matrix at the start (the integrate pass has it already); a clump at rest in rotation
// keeps its orientation, so the same matrix places its pebbles.
inline bool Turning(const Vec3& pi) { return pi.x != 0.0 || pi.y != 0.0 || pi.z != 0.0; }

inline Vec3 KickDriftClump(Clumps& c, std::size_t k, double dt, const Rotation& rotation) {
  const double half_dt = 0.5 * dt;
  c.velocity[k] += (half_dt * c.inv_mass[k]) * c.force[k];
  c.angular_momentum[k] += half_dt * c.torque[k];
  c.force[k] = Vec3{};
  c.torque[k] = Vec3{};
  c.position[k] += dt * c.velocity[k];
  return rotation.TransposeTimes(c.angular_momentum[k]);
}

inline double PlacePebbles(Clumps& c, Bodies& b, const Vec3* position_at_build, std::size_t k,
                           const Vec3& pi, const Rotation& rotation) {
  const Vec3 inertia = c.principal_inertia[k];
  c.angular_momentum[k] = rotation * pi;
  const Vec3 w = rotation * Vec3{pi.x / inertia.x, pi.y / inertia.y, pi.z / inertia.z};
  c.angular_velocity[k] = w;
  const Vec3 com = c.position[k], v = c.velocity[k];
  double max_sq = 0.0;
  for (std::uint32_t p = c.first_pebble[k]; p < c.first_pebble[k + 1]; ++p) {
    const std::uint32_t i = c.pebble_slot[p];
    const Vec3 arm = rotation * c.pebble_offset[p];
    b.position[i] = com + arm + c.pebble_image[p];
    b.velocity[i] = v + Cross(w, arm);
    b.angular_velocity[i] = w;
    b.force[i] = Vec3{};
    b.torque[i] = Vec3{};
    max_sq = std::max(max_sq, SquaredNorm(b.position[i] - position_at_build[i]));
  }
  return max_sq;
}

inline double PredictClump(Clumps& c, Bodies& b, const Vec3* position_at_build, std::size_t k,
                           double dt, const Rotation& rotation) {
  Vec3 pi = KickDriftClump(c, k, dt, rotation);
  if (!Turning(pi)) return PlacePebbles(c, b, position_at_build, k, pi, rotation);
  RotateFree(c.orientation[k], pi, c.principal_inertia[k], dt);
  return PlacePebbles(c, b, position_at_build, k, pi, Rotation(c.orientation[k]));
}

// Clumps k and l, their rotations in the two lanes: the same bits as PredictClump on each.
inline double PredictClumpPair(Clumps& c, Bodies& b, const Vec3* position_at_build,
                               std::size_t k, std::size_t l, double dt, const Rotation& rotation0,
                               const Rotation& rotation1) {
  Vec3 pi0 = KickDriftClump(c, k, dt, rotation0), pi1 = KickDriftClump(c, l, dt, rotation1);
  const bool turning0 = Turning(pi0), turning1 = Turning(pi1);
  if (turning0 && turning1) {
    Quat2 orientation = Quat2::Pack(c.orientation[k], c.orientation[l]);
    Vec3x2 pi = Vec3x2::Pack(pi0, pi1);
    RotateFreeX2(orientation, pi, Vec3x2::Pack(c.principal_inertia[k], c.principal_inertia[l]), dt);
    c.orientation[k] = orientation.Lane(0);
    c.orientation[l] = orientation.Lane(1);
    pi0 = pi.Lane(0);
    pi1 = pi.Lane(1);
  } else if (turning0) {
    RotateFree(c.orientation[k], pi0, c.principal_inertia[k], dt);
  } else if (turning1) {
    RotateFree(c.orientation[l], pi1, c.principal_inertia[l], dt);
  }
  const double sq0 = PlacePebbles(c, b, position_at_build, k, pi0,
                                  turning0 ? Rotation(c.orientation[k]) : rotation0);
  const double sq1 = PlacePebbles(c, b, position_at_build, l, pi1,
                                  turning1 ? Rotation(c.orientation[l]) : rotation1);
  return std::max(sq0, sq1);
}

}  // namespace

double World::ClumpPredict() {
  Clumps& c = state_.clumps;
  Bodies& b = state_.bodies;
  const double dt = dt_;
  const Vec3* position_at_build = state_.position_at_build.data();
  double max_sq = 0.0;
  const auto n = static_cast<std::int64_t>(c.size());
  const std::int64_t pairs = n / 2;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : max_sq) \
    if (n >= kParallelClumps)
  for (std::int64_t j = 0; j < pairs; ++j) {
    const std::size_t k = 2 * j, l = k + 1;
    max_sq = std::max(max_sq, PredictClumpPair(c, b, position_at_build, k, l, dt,
                                               Rotation(c.orientation[k]),
                                               Rotation(c.orientation[l])));
  }
  if (n % 2 != 0) {
    const std::size_t k = n - 1;
    max_sq = std::max(max_sq, PredictClump(c, b, position_at_build, k, dt, Rotation(c.orientation[k])));
  }
  return max_sq;
}

template <bool kTrackEnergy>
double World::ClumpIntegrate(std::uint32_t& bad_clump, bool run_on) {
  Clumps& c = state_.clumps;
  Bodies& b = state_.bodies;
  const double half_dt = 0.5 * dt_, dt = dt_;
  const Vec3 gravity = model_.options.gravity;
  const double alpha = model_.options.local_damping;
  double damping_dissipated = 0.0, applied_work = 0.0;
  std::uint32_t bad = kNotInClump;
  double max_sq = 0.0;
  const Vec3* position_at_build = state_.position_at_build.data();
  const auto n = static_cast<std::int64_t>(c.size());
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min : bad) \
    reduction(+ : damping_dissipated, applied_work) reduction(max : max_sq) \
    if (n >= kParallelClumps)
  for (std::int64_t j = 0; j < (n + 1) / 2; ++j) {
    // The pebbles of the pair two ahead: their slots follow the spatial sort, not the clump
    // order, so the hardware prefetcher cannot guess them, and the passes below would stall on
    // each of their cache lines.
    for (std::int64_t ahead = 2 * j + 4; ahead < std::min<std::int64_t>(2 * j + 6, n); ++ahead) {
      for (std::uint32_t p = c.first_pebble[ahead]; p < c.first_pebble[ahead + 1]; ++p) {
        const std::uint32_t i = c.pebble_slot[p];
        __builtin_prefetch(&b.force[i]);
        __builtin_prefetch(&b.torque[i]);
        if (run_on) {
          __builtin_prefetch(&b.position[i], 1);
          __builtin_prefetch(&b.velocity[i], 1);
          __builtin_prefetch(&b.angular_velocity[i], 1);
          __builtin_prefetch(&position_at_build[i]);
        }
      }
    }
    // The second half of clump k's step; returns the clump's rotation matrix (its orientation
    // is not changed here), which the first half of the next step starts from.
    auto integrate = [&](std::int64_t k) -> Rotation {
      // Gather: the pebbles' forces (already summed over threads by the sphere pass) and their
      // moments about the centre of mass, with the lever arm from the orientation (exact, and
      // free of the periodic images of the pebble positions).
      const Rotation rotation(c.orientation[k]);
      Vec3 contact, tq;
      for (std::uint32_t p = c.first_pebble[k]; p < c.first_pebble[k + 1]; ++p) {
        const std::uint32_t i = c.pebble_slot[p];
        const Vec3 arm = rotation * c.pebble_offset[p];
        contact += b.force[i];
        tq += Cross(arm, b.force[i]) + b.torque[i];
      }
      c.contact_force[k] = contact;
      Vec3 f = contact + c.applied_force[k] + c.mass[k] * gravity;
      if constexpr (kTrackEnergy) applied_work += Dot(c.applied_force[k], c.velocity[k]) * dt;
      if (c.free_dofs[k] != kAllDofs) RemoveGuideReaction(c.free_dofs[k], f, tq);
      if (alpha > 0.0) {  // engine/local_damping.h
        const double power =
            ApplyLocalDamping(alpha, c.velocity[k], c.angular_velocity[k], f, tq);
        if constexpr (kTrackEnergy) damping_dissipated += power * dt;
      }
      c.force[k] = f;
      c.torque[k] = tq;
      c.velocity[k] += (half_dt * c.inv_mass[k]) * f;
      c.angular_momentum[k] += half_dt * tq;
      if (c.free_dofs[k] != kAllDofs) HoldLockedDofs(c, k);  // a guided clump
      if (run_on) {
        // The next step's first half (below) sets the angular velocity from the momentum after
        // its kick; computing it here too would be thrown away. The momentum is finite
        // exactly when that angular velocity will be (the inertia is positive and finite).
        const Vec3 check = c.velocity[k] + c.angular_momentum[k];
        if (!std::isfinite(check.x + check.y + check.z)) bad = std::min(bad, std::uint32_t(k));
        return rotation;
      }
      const Vec3 inertia = c.principal_inertia[k];
      const Vec3 pi = rotation.TransposeTimes(c.angular_momentum[k]);
      const Vec3 w = rotation * Vec3{pi.x / inertia.x, pi.y / inertia.y, pi.z / inertia.z};
      c.angular_velocity[k] = w;
      const Vec3 check = c.velocity[k] + w;
      if (!std::isfinite(check.x + check.y + check.z)) bad = std::min(bad, std::uint32_t(k));
      for (std::uint32_t p = c.first_pebble[k]; p < c.first_pebble[k + 1]; ++p) {
        const std::uint32_t i = c.pebble_slot[p];
        b.velocity[i] = c.velocity[k] + Cross(w, rotation * c.pebble_offset[p]);
        b.angular_velocity[i] = w;
      }
      return rotation;
    };
    const std::int64_t k = 2 * j;
    const Rotation rotation0 = integrate(k);
    if (2 * j + 1 == n) {
      if (run_on) max_sq = std::max(max_sq, PredictClump(c, b, position_at_build, k, dt, rotation0));
      continue;
    }
    const std::int64_t l = k + 1;
    const Rotation rotation1 = integrate(l);
    if (run_on) {  // straight on into the next step's first half (World::Run)
      max_sq = std::max(max_sq, PredictClumpPair(c, b, position_at_build, k, l, dt, rotation0,
                                                 rotation1));
    }
  }
  if constexpr (kTrackEnergy) {
    state_.energy.damping_dissipated += damping_dissipated;
    state_.energy.applied_work += applied_work;
  }
  bad_clump = bad;
  return max_sq;
}

template double World::ClumpIntegrate<true>(std::uint32_t&, bool);
template double World::ClumpIntegrate<false>(std::uint32_t&, bool);

}  // namespace interlock
