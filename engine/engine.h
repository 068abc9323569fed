// The DEM engine's public interface: what code outside engine/ may use. Include this header, or
// one of the public headers it lists; nothing else in engine/ is meant for other folders, and
// scripts/check-layout (ctest layout_rules) fails on an include of any other engine header from
// outside engine/ (the engine's own unit tests, tests/engine/, may test the internals).
//
// Public: the World and what its methods take and return.
//   world.h             World: scene building (materials, spheres, clumps, bonds, walls),
//                       Step()/Run(), queries, snapshots (SaveSnapshot/LoadSnapshot), SphereSpec,
//                       Material, the step pipeline in its header comment
//   world_options.h     WorldOptions: time step, gravity, skin, threads, ... (defaults beside
//                       each field)
//   bodies.h            Bodies: the state of every sphere as a structure of arrays, Digest()
//   clumps.h            rigid clumps: ClumpShapeSpec, ClumpShape, ClumpSpec, Clumps
//   quaternion.h        the unit quaternions of clump orientations
//   contact_properties.h  ContactProperties: the linear contact model's parameters
//   parallel_bond.h     BondProperties and the bond list (Potyondy & Cundall 2004)
//   walls.h             planes and rectangles, WallSpec
//   domain.h            Domain: bounds and periodic axes
//   energy.h            EnergyReport: work and dissipation by mechanism
//   run_status.h        RunStatus: how a step or run ended (a failure is returned, not thrown)
//   stage_timer.h       StageTimes: seconds per pipeline stage (bench output)
//   error.h             InputError: a user value that breaks a rule (thrown before any step)
//   format.h            FormatNumber: the spelling of numbers in every error message
//   vec3.h              Vec3
//
// Internal (the step pipeline's kernels and data structures; their types reach other folders
// only through World's members, never by a direct include):
//   linear_contact.h, linear_contact_x2.h, rolling_resistance.h  the contact law, per pair and
//                       two pairs at a time (lanes)
//   vec3x2.h            two Vec3 in SIMD lanes
//   free_rotation.h     the clumps' rotation integrator
//   local_damping.h     PFC's local damping
//   neighbor_search.h, pair_list.h  cell grids and Verlet pair lists
//   thread_ranges.h     the static split of loops over threads
//
// engine/scenes/ (target interlock_scenes) is not part of the engine: small scenes built on these
// public headers alone, shared by the engine's tests and `interlock bench`.
#pragma once

#include "engine/bodies.h"
#include "engine/clumps.h"
#include "engine/contact_properties.h"
#include "engine/domain.h"
#include "engine/energy.h"
#include "engine/error.h"
#include "engine/format.h"
#include "engine/parallel_bond.h"
#include "engine/quaternion.h"
#include "engine/run_status.h"
#include "engine/stage_timer.h"
#include "engine/vec3.h"
#include "engine/walls.h"
#include "engine/world.h"
#include "engine/world_options.h"
