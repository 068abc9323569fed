// The pour-periodic scene of ../shared/bench/pour-periodic.md, defined once for the benchmark
// (`interlock bench pour`), the determinism tests and the demo.
//
// Monodisperse spheres (r = 5 mm, 2650 kg/m³), linear spring-dashpot with history: kn = 1e6
// N/m, ks = 0.5e6 N/m, mu = 0.5, absolute damping 11.35 N·s/m (restitution 0.5 for a pair);
// the floor z = 0 with the same law; a 0.2 m × 0.2 m box periodic in x and y, open above;
// gravity 9.81 m/s²; time step 1e-5 s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/world.h"

namespace interlock {

struct PourSceneOptions {
  double radius = 0.005;        // [m]
  double density = 2650.0;      // [kg/m³]
  double box_length = 0.2;      // periodic length in x and y [m]
  double time_step = 1.0e-5;    // [s]
  // Damping given as the protocol's absolute coefficient (true) or as the equivalent
  // critical-damping ratio 0.2155 of a sphere pair (false; needed when sizes differ, since an
  // absolute coefficient over-damps small spheres).
  bool absolute_damping = true;
  // How the contacts carry their shear spring (engine/contact_properties.h): the protocol's
  // projection by default.
  ShearRotation shear_rotation = ShearRotation::kProject;
  WorldOptions world;           // threads, skin, grid and sorting choices
};

// Reads "x y z" lines (metres). Throws std::runtime_error naming the file and line.
std::vector<Vec3> ReadXyz(const std::string& path);

// A World with one sphere per position (radius per sphere, or all options.radius).
World MakePourScene(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                    const PourSceneOptions& options);

// The polydisperse variant of the settled bed: the same bed volume (solid volume) as
// `positions`, with 90% of the spheres `size_ratio` times smaller. Large spheres keep their
// settled positions (a deterministic few removed to keep the solid volume), small ones are
// placed without overlap in the pores by random sequential addition (seeded).
void MakePolydisperseBed(const std::vector<Vec3>& positions, double radius, double size_ratio,
                         double box_length, std::uint64_t seed, std::vector<Vec3>& out_positions,
                         std::vector<double>& out_radii);

}  // namespace interlock
