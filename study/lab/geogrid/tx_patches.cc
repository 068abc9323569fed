#include "study/lab/geogrid/tx_patches.h"

#include <cmath>
#include <string>

#include "engine/error.h"
#include "study/lab/geogrid/lattice.h"

namespace interlock::geogrid {
namespace {

// Builds a finite specimen from junction centres: ribs between every pair one rib length
// apart, spheres, apertures and the bounding box.
GeogridGeometry Build(const GeogridProduct& p, JunctionLattice& lattice) {
  ConnectNeighbours(lattice, p.rib_length);
  GeogridGeometry g;
  PlaceSpheres(p, lattice, nullptr, g);
  g.aperture_count = CountTriangles(lattice);
  SetBoundingBox(g);
  return g;
}

void CheckCount(const char* field, int value, const char* rule) {
  if (value < 1) throw InputError(field, std::to_string(value), rule);
}

}  // namespace

GeogridGeometry GenerateSingleRib(const GeogridProduct& p) {
  p.Validate("geogrid product '" + p.name + "'");
  JunctionLattice lattice;
  lattice.junction = {{-0.5 * p.rib_length, 0.0, 0.0}, {0.5 * p.rib_length, 0.0, 0.0}};
  GeogridGeometry g = Build(p, lattice);
  g.minus_x_edge = {0};
  g.plus_x_edge = {1};
  return g;
}

GeogridGeometry GenerateHexagonStrip(const GeogridProduct& p, int hexagons) {
  p.Validate("geogrid product '" + p.name + "'");
  CheckCount("hexagon strip/hexagons", hexagons, "must be at least 1");
  const double a = p.rib_length;
  const double h = 0.5 * std::sqrt(3.0) * a;
  JunctionLattice lattice;
  // Middle row: x = −a .. (2k − 1)·a; rows y = ±h: x = −a/2 .. (2k − 3/2)·a.
  for (int m = -1; m <= 2 * hexagons - 1; ++m) lattice.junction.push_back({m * a, 0.0, 0.0});
  for (double y : {-h, h}) {
    for (int m = -1; m <= 2 * hexagons - 2; ++m) {
      lattice.junction.push_back({(m + 0.5) * a, y, 0.0});
    }
  }
  GeogridGeometry g = Build(p, lattice);
  // Hexagon 0: the junctions within one rib of the origin, and the ribs between two of them.
  std::vector<bool> in_first(g.junction_count, false);
  for (std::uint32_t j = 0; j < g.junction_count; ++j) {
    if (Norm(lattice.junction[j]) <= a * (1.0 + 1e-9)) {
      in_first[j] = true;
      g.first_hexagon.push_back(j);
    }
  }
  for (std::uint32_t i = static_cast<std::uint32_t>(g.junction_count); i < g.size(); ++i) {
    const auto& edge = lattice.edges[static_cast<std::size_t>(g.rib[i])];
    if (in_first[edge.from] && in_first[edge.to]) g.first_hexagon.push_back(i);
  }
  return g;
}

GeogridGeometry GenerateFinitePatch(const GeogridProduct& p, int nx, int ny) {
  p.Validate("geogrid product '" + p.name + "'");
  CheckCount("finite patch/nx", nx, "must be at least 1 (ribs along x per row)");
  CheckCount("finite patch/ny", ny, "must be at least 1 (rows of apertures)");
  const double a = p.rib_length;
  const double h = 0.5 * std::sqrt(3.0) * a;
  JunctionLattice lattice;
  for (int k = 0; k <= ny; ++k) {
    const bool odd = k % 2 == 1;
    const int count = odd ? nx : nx + 1;
    for (int i = 0; i < count; ++i) {
      lattice.junction.push_back({(i + (odd ? 0.5 : 0.0)) * a, k * h, 0.0});
    }
  }
  GeogridGeometry g = Build(p, lattice);
  const double tolerance = 1e-9 * a;
  for (std::uint32_t j = 0; j < g.junction_count; ++j) {
    const double x = lattice.junction[j].x;
    if (std::abs(x) <= tolerance) g.minus_x_edge.push_back(j);
    if (std::abs(x - nx * a) <= tolerance) g.plus_x_edge.push_back(j);
  }
  return g;
}

}  // namespace interlock::geogrid
