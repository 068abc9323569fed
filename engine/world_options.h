// WorldOptions: every run-wide setting of the engine, with its default and unit.
#pragma once

#include <string>

#include "engine/vec3.h"

namespace interlock {

struct WorldOptions {
  // Time step [s]. 0 selects time_step_safety × the critical time step. A value above the
  // critical time step is an error (World::Prepare says both numbers).
  double time_step = 0.0;
  // Fraction of the critical time step used when time_step is 0 [-].
  double time_step_safety = 0.2;
  Vec3 gravity{0.0, 0.0, -9.81};  // [m/s²]
  // PFC's local non-viscous damping coefficient alpha [-] (Cundall 1987): each force component
  // is reduced by alpha·|F|·sign(v). 0 for dynamic runs; about 0.7 for quasi-static preparation.
  double local_damping = 0.0;
  // Inertial mass multiplier (density scaling) for quasi-static runs [-]: inertia = scale × true
  // mass, weight = true mass × gravity. It raises the critical time step by sqrt(scale).
  double mass_scale = 1.0;
  // Verlet skin [m]: pairs closer than this are kept in the neighbour list, which is rebuilt
  // when some body has moved half of it. 0 selects 0.2 × the mean radius (0.1 × makes a dense,
  // slow bed about 2% faster, but a falling, dilute one rebuilds twice as often).
  double skin = 0.0;
  // Hierarchical cell grid for polydisperse systems (false: one grid sized by the largest
  // sphere; kept for comparisons).
  bool hierarchical_grid = true;
  // Reorder bodies along the cell grid at each rebuild, for memory locality.
  bool spatial_sort = true;
  // Keep the energy ledger (work of walls, dissipation by friction, dashpots, damping). Costs a
  // few per cent; off by default.
  bool track_energy = false;
  // OpenMP threads; 0 uses omp_get_max_threads().
  int threads = 0;
  // Anomaly limits (DESIGN.md tier 3): a run stops when an overlap exceeds this fraction of the
  // smaller radius, or when a body travels more than this fraction of its radius in one step.
  double max_overlap_ratio = 0.5;
  double max_step_travel_ratio = 0.25;

  void Validate() const;
};

}  // namespace interlock
