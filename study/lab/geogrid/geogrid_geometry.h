// GeogridGeometry: the bonded-sphere model of a triaxial geogrid as plain data — sphere centres,
// radii, roles and the list of bonded pairs — with no World attached (install_geogrid.h puts it
// into one). Generators: tx_geogrid.h (periodic sheet), tx_patches.h (lab specimens).
//
// The model is the thesis's (Peralta 2016, §4.4.1 and §4.4.5, Figures 4.25-4.26): a junction
// sphere at each node of an equilateral triangular lattice whose constant is the rib length,
// and along each lattice edge a rib of n equal spheres spaced evenly between the two junction
// surfaces. Bonds join consecutive rib spheres and the end rib spheres to their junctions, so a
// rib is a chain of n + 1 bonds. Spheres are ordered: all junctions first (sphere j is junction
// j), then rib e's n spheres from its first junction to its second (sphere J + e·n + k).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/vec3.h"

namespace interlock::geogrid {

enum class SphereRole : std::uint8_t {
  kJunction,
  kRib,
};

struct GeogridGeometry {
  std::vector<Vec3> position;  // sphere centres [m] (wrapped into the box when periodic)
  std::vector<double> radius;  // [m]
  std::vector<SphereRole> role;
  std::vector<int> rib;  // index of the sphere's rib, -1 for a junction
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bonds;  // sphere indices, first < second
  // Periodic sheet: x and y bounds are the periodic cell, z the sheet's thickness (height ±
  // junction radius). Finite specimens: the bounding box of the spheres (radii included) [m].
  Vec3 box_lower, box_upper;
  bool periodic = false;  // periodic along x and y
  int periods_x = 0;      // whole lattice periods in the box (0 for finite specimens)
  int periods_y = 0;
  std::size_t junction_count = 0;
  std::size_t rib_count = 0;
  std::size_t aperture_count = 0;  // triangular apertures (lattice triangles with all 3 ribs)
  // Spheres a lab test holds or drives (empty when the generator does not define them):
  std::vector<std::uint32_t>
      minus_x_edge;  // finite patch: junctions on the −x edge; single rib: −x junction
  std::vector<std::uint32_t> plus_x_edge;    // the same on +x
  std::vector<std::uint32_t> first_hexagon;  // hexagon strip: every sphere of the clamped hexagon

  std::size_t size() const { return position.size(); }
};

}  // namespace interlock::geogrid
