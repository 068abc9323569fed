// Finite (non-periodic) geogrid specimens for the virtual lab tests of thesis ch. IV, built on
// the same lattice and sphere placement as the sheet (geogrid_geometry.h). All lie in the plane
// z = 0; shift the positions to place them.
#pragma once

#include "study/lab/geogrid/geogrid_geometry.h"
#include "study/lab/geogrid/product_table.h"

namespace interlock::geogrid {

// One rib for the single-rib tensile test (ASTM D6637; thesis §4.4.3, Figure 4.13): junctions
// at x = ∓rib_length/2 (minus_x_edge = {0}, plus_x_edge = {1}) and the n rib spheres between,
// centred on the origin along x. n + 2 spheres, n + 1 bonds.
GeogridGeometry GenerateSingleRib(const GeogridProduct& product);

// A strip of `hexagons` hexagons in a row along +x, for the ASTM D7748 cantilever (flexural
// rigidity) test of §4.4.4 (Figures 4.19-4.21: four hexagons, the first one clamped). A hexagon
// is the 6 triangles round a junction; hexagon m is centred at (2·m·a, 0) and consecutive ones
// share a junction and are joined by the two triangles between them, so the strip is every
// lattice triangle in the band |y| ≤ a√3/2 from x = −a to (2·hexagons − 1)·a: 6k + 1 junctions,
// 14k − 2 ribs and 8k − 2 apertures for k hexagons. first_hexagon lists the 7 junctions and
// 12 ribs' spheres of hexagon 0, the part the test clamps. hexagons ≥ 1.
GeogridGeometry GenerateHexagonStrip(const GeogridProduct& product, int hexagons);

// A rectangular patch for the in-plane compression test (§4.4.4, Figures 4.17 and 4.22):
// junction rows k = 0..ny at y = k·a√3/2, even rows with nx + 1 junctions at x = 0..nx·a, odd
// rows with nx junctions half a rib in; every lattice edge between them is a rib
// (ny·(2nx − 1) apertures). minus_x_edge / plus_x_edge are the junctions at x = 0 and x = nx·a
// (those of the even rows), where the test's clamps hold and push. nx ≥ 1, ny ≥ 1.
GeogridGeometry GenerateFinitePatch(const GeogridProduct& product, int nx, int ny);

}  // namespace interlock::geogrid
