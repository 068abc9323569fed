// Rigid clumps: bodies made of overlapping spheres ("pebbles") that move as one (PFC's clumps;
// thesis ch. III). Pebbles are ordinary entries of Bodies — so contact detection, the contact
// law and walls treat them like any sphere — flagged with the clump they belong to. Pebbles of
// one clump never contact each other (their pairs are dropped at each neighbour rebuild); the
// forces and torques on a clump's pebbles gather to the clump, which integrates its translation
// and its rotation (a unit quaternion, Euler's equations in the principal frame), and then sets
// its pebbles' positions and velocities.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "engine/bodies.h"
#include "engine/quaternion.h"
#include "engine/vec3.h"

namespace interlock {

using ClumpShapeId = std::uint32_t;
using ClumpId = std::uint32_t;
constexpr std::uint32_t kNotInClump = std::numeric_limits<std::uint32_t>::max();

struct Pebble {
  Vec3 center;    // in the shape's own frame [m]
  double radius;  // [m]
};

// How a clump's mass, centre of mass and inertia tensor are obtained from its pebbles.
enum class ClumpMassRule : std::uint8_t {
  kUnion,          // the volume of the union of the pebbles (overlaps counted once), integrated
                   // on a voxel grid (ClumpShapeSpec::voxels across the largest extent)
  kSumOfPebbles,   // PFC's simple rule: each pebble a full sphere, overlaps counted twice
};

struct ClumpShapeSpec {
  std::string name;
  std::vector<Pebble> pebbles;
  ClumpMassRule mass_rule = ClumpMassRule::kUnion;
  int voxels = 160;  // union rule: voxels across the largest extent (error ~ 1/voxels²)
};

// Mass properties of one shape at unit density and unit scale (Model; scaled per clump).
struct ClumpShape {
  std::string name;
  std::vector<Pebble> pebbles;       // as given (shape frame)
  ClumpMassRule mass_rule = ClumpMassRule::kUnion;
  double volume = 0.0;               // [m³]
  Vec3 center_of_mass;               // in the shape frame [m]
  Vec3 principal_inertia;            // per unit density: I/ρ about the principal axes [m⁵]
  Quat principal_frame;              // rotates principal-frame vectors into the shape frame
  std::vector<Vec3> body_offsets;    // pebble centres relative to the COM, principal frame [m]
};

// Bits of Clumps::free_dofs.
enum ClumpDof : std::uint8_t {
  kClumpMoveX = 1,
  kClumpMoveY = 2,
  kClumpMoveZ = 4,
  kClumpRotate = 8,
  kAllDofs = 15,
};

// Where and how a clump is placed (World::AddClump).
struct ClumpSpec {
  ClumpShapeId shape = 0;
  double scale = 1.0;        // lengths × scale (mass × scale³, inertia × scale⁵)
  Vec3 position;             // where the shape frame's origin goes [m]
  Quat orientation;          // rotates the shape frame into the world frame
  Vec3 velocity;             // of the centre of mass [m/s]
  Vec3 angular_velocity;     // [rad/s], world frame
  std::uint16_t material = 0;
  std::uint32_t groups = 0;
  double density = 0.0;      // [kg/m³]; 0: the material's
  double mass = 0.0;         // [kg]; > 0 overrides the density (inertia scaled with it), e.g.
                             // a loading plate of a set weight
};

// The clumps of a World, as a structure of arrays (State).
struct Clumps {
  // --- hot ---
  std::vector<Vec3> position;           // centre of mass [m] (not wrapped: pebbles are)
  std::vector<Vec3> velocity;           // [m/s]
  std::vector<Quat> orientation;        // principal frame → world
  std::vector<Vec3> angular_momentum;   // world frame [kg·m²/s] (inertial, i.e. mass-scaled)
  std::vector<Vec3> angular_velocity;   // world frame [rad/s], derived from the momentum
  std::vector<Vec3> force;              // total of the step [N]
  std::vector<Vec3> torque;             // about the centre of mass [N·m]
  std::vector<Vec3> contact_force;      // sum of the pebbles' contact forces of the step [N]
                                        // (no gravity, no applied force): e.g. a plate's load
  std::vector<double> inv_mass;         // 1 / inertial mass
  std::vector<Vec3> principal_inertia;  // inertial (mass-scaled) [kg·m²]
  std::vector<double> mass;             // true mass [kg]
  std::vector<Vec3> true_inertia;       // true principal inertia [kg·m²]
  // 1 until the angular momentum has been set from angular_velocity (at Prepare, once the
  // inertial inertia is known).
  std::vector<std::uint8_t> momentum_pending;
  std::vector<std::uint32_t> first_pebble;  // pebbles of clump c: first_pebble[c] .. [c+1]-1
  std::vector<std::uint32_t> pebble_slot;   // body slot of each pebble (refreshed at rebuilds)
  std::vector<Vec3> pebble_offset;          // principal frame, scaled [m]
  // Periodic image of each pebble: position = COM + R·offset + image (a whole number of box
  // lengths per periodic axis, refreshed at rebuilds when the pebbles are wrapped).
  std::vector<Vec3> pebble_image;
  std::vector<BodyId> pebble_body;          // stable id of each pebble
  // --- cold ---
  std::vector<ClumpShapeId> shape;
  std::vector<double> scale;
  std::vector<Vec3> applied_force;  // [N]
  // Degrees of freedom the clump may move in (ClumpDof bits; kAllDofs = a free rigid body). A
  // locked translation component is held at its component of held_velocity (zero: a fixed
  // guide; otherwise a jack driven at that speed), and a locked rotation at rest, every step,
  // whatever the forces — an ideal guide, as the rod of a plate-load jack; the guide's reaction
  // is not booked in the ledger.
  std::vector<std::uint8_t> free_dofs;
  std::vector<Vec3> held_velocity;  // [m/s]; only the locked components count

  std::size_t size() const { return position.size(); }
};

// Mass properties of a shape (validates it: throws InputError for no pebbles, a non-positive
// or non-finite radius, or a shape in two pieces, naming the shape and the pebble).
ClumpShape ComputeClumpShape(const ClumpShapeSpec& spec);

// Rotation of the rigid body by one step of free motion with body-frame angular momentum `pi`
// (kg·m²/s) and principal inertia `inertia`: the symplectic splitting of Dullweber, Leimkuhler
// & McLachlan (1997, "NO_SQUISH" with Miller et al. 2002), x(h/2) y(h/2) z(h) y(h/2) x(h/2).
// Updates the orientation (principal → world) and `pi`; conserves |pi| and, per sub-step, the
// kinetic energy exactly.
void RotateFree(Quat& orientation, Vec3& pi, const Vec3& inertia, double h);

}  // namespace interlock
