// Internal to study/lab/geogrid/: the junction lattice (nodes and rib edges) from which the sheet and
// specimen generators build their spheres, so that sphere placement and bonding are written once.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/domain.h"
#include "engine/vec3.h"
#include "study/lab/geogrid/geogrid_geometry.h"
#include "study/lab/geogrid/product_table.h"

namespace interlock::geogrid {

struct JunctionLattice {
  struct Edge {
    std::uint32_t from = 0, to = 0;
    Vec3 direction;  // unit vector from → to (explicit, so it survives periodic wrapping)
  };
  std::vector<Vec3> junction;  // junction centres [m]
  std::vector<Edge> edges;     // one rib each
};

// Every pair of junctions exactly one rib length apart (relative 1e-9) becomes an edge, in
// (from, to) order with from < to: the finite specimens' ribs. O(J²), for small specimens.
void ConnectNeighbours(JunctionLattice& lattice, double rib_length);

// Builds the spheres and bonds of a validated product on `lattice` into `g` (positions, radii,
// roles, ribs, bonds, junction and rib counts). Rib spheres sit at distance
// s_k = R_j + r + g·k + 2r·(k−1) along the edge (k = 1..n, g the uniform gap
// (L − 2R_j − 2nr)/(n+1) ≥ 0), so neighbours touch, or have the same small gap, and never
// overlap. With `wrap` (a periodic domain) positions are wrapped into its box.
void PlaceSpheres(const GeogridProduct& product, const JunctionLattice& lattice, const Domain* wrap,
                  GeogridGeometry& g);

// Lattice triangles whose three edges are all ribs (finite lattices: no edge may repeat a pair).
std::size_t CountTriangles(const JunctionLattice& lattice);

// Sets g's box to the bounding box of its spheres, radii included.
void SetBoundingBox(GeogridGeometry& g);

}  // namespace interlock::geogrid
