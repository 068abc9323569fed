// The engine demonstration (scripts/demo's job until the gradation study exists): a jittered
// lattice of spheres falls into the pour-periodic box and settles; its figures are printed.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/vec3.h"

namespace interlock {

// The jittered 12 mm lattice of ../shared/bench/gen_lattice.py: 16 x 16 spheres per layer in the
// 0.2 m periodic box, `layers` layers, deterministic jitter of +-0.5 mm from `seed`.
std::vector<Vec3> JitteredLattice(int layers, std::uint64_t seed);

}  // namespace interlock
