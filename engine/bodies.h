// Bodies: every sphere of a World, as a structure of arrays.
//
// The hot arrays (position .. inv_inertia) are what the step loop streams through; they are
// split from the cold ones (id, group, material name lookups) as in Box2D v3. Index i is a
// body's slot, which changes when the engine sorts bodies spatially; `id` is its stable name,
// never reused, and World::IndexOf(id) finds the current slot.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/vec3.h"

namespace interlock {

using BodyId = std::uint32_t;

struct Bodies {
  // --- hot, per step ---
  std::vector<Vec3> position;          // centre [m]; wrapped into the box at each list rebuild
  std::vector<Vec3> velocity;          // [m/s]
  std::vector<Vec3> angular_velocity;  // [rad/s]
  std::vector<Vec3> force;             // total force of the current step [N]
  std::vector<Vec3> torque;            // total torque of the current step [N·m]
  std::vector<double> radius;          // [m]
  std::vector<double> inv_mass;        // 1 / inertial mass [1/kg]; 0 = kinematic (moves at its velocity)
  std::vector<double> inv_inertia;     // 1 / inertial moment of inertia [1/(kg·m²)]
  std::vector<double> mass;            // true (gravitational) mass [kg]; differs from 1/inv_mass under mass scaling
  std::vector<std::uint16_t> material;  // index into Model::materials

  // --- cold ---
  std::vector<BodyId> id;             // stable id
  std::vector<std::uint32_t> groups;  // bit mask of group tags (Model::group_names)
  std::vector<Vec3> applied_force;    // user force added every step [N] (e.g. a surcharge)
  std::vector<std::uint8_t> kinematic;  // 1: moves at its velocity, unaffected by forces
  // Clump of a pebble (engine/clumps.h), or kNotInClump (UINT32_MAX) for a free sphere. A
  // pebble's inv_mass is its clump's (contact dashpots use it); its `mass` is that of the
  // whole sphere at the clump's density, used only for the time step.
  std::vector<std::uint32_t> clump;
  // Inertial mass multiplier of this body alone [-] (1 = none), on top of the run-wide
  // WorldOptions::mass_scale: its inertia becomes scale × its true mass and moment of inertia,
  // its weight stays true. For selective mass scaling of a stiff, light subsystem (a bonded
  // geogrid among much heavier aggregate), which otherwise sets the whole run's time step.
  std::vector<double> inertia_scale;

  std::size_t size() const { return position.size(); }

  // FNV-1a over ids, positions, velocities and angular velocities in slot order: a fingerprint
  // of the dynamic state, equal for two runs exactly when they stepped the same bits (the
  // determinism tests, and `interlock bench pour`, so that a speed change can show it kept
  // every result).
  std::uint64_t Digest() const;
  // Reorders every array so that new slot k holds old slot order[k].
  void Permute(const std::vector<std::uint32_t>& order);
  void Reserve(std::size_t n);
};

}  // namespace interlock
