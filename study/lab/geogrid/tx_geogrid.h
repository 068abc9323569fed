// The periodic triaxial geogrid sheet: the geogrid layer of the cyclic plate test (thesis
// Peralta 2016, §5.3: a TX190L sheet in a box periodic in x and y).
//
// Junctions form an equilateral triangular lattice of constant a = rib_length with ribs along
// 0°, 60° and 120°. Its rectangular periodic cell is a × a√3 and holds 2 junctions, 6 ribs and 4
// triangular apertures, so a box of px × py cells holds 2·px·py junctions, 6·px·py ribs,
// 2·px·py·(1 + 3n) spheres, 6·px·py·(n + 1) bonds and 4·px·py apertures. The box must be a
// whole number of cells along both axes, or the lattice would not close on itself; ribs cross
// the periodic faces, and their bonds join spheres on opposite sides of the box (the engine
// bonds and contacts by minimum image).
//
// The thesis's sheet was a finite 42-aperture patch of 2,222 spheres (§5.3, Table 4.9), which a
// periodic box cannot reproduce exactly (apertures come in fours): TX190L's 4 × 3 cells
// (0.24 m × 0.3118 m) give 48 apertures and 2,040 spheres.
#pragma once

#include <string>

#include "study/lab/geogrid/geogrid_geometry.h"
#include "study/lab/geogrid/product_table.h"

namespace interlock::geogrid {

struct SheetOptions {
  // Cells along x (each a = rib_length) and y (each a·√3) [-]. 0 takes the count from box_x /
  // box_y; a count given together with a box length must agree with it.
  int periods_x = 4;
  int periods_y = 3;
  // Requested periodic lengths [m]; 0 = not requested. A requested length must be a whole
  // number of cells (relative 1e-9), or InputError names it, the cell and the nearest valid
  // lengths.
  double box_x = 0.0;
  double box_y = 0.0;
  double origin_x = 0.0;  // lower x, y corner of the periodic box [m]
  double origin_y = 0.0;
  double height = 0.0;  // z of every sphere centre [m]
};

// Validates the product and options (InputError, fields named "sheet/...") and builds the sheet.
// Junctions sit a quarter cell in from the box's lower corner (a/4, a√3/4), so none lies on a
// periodic face.
GeogridGeometry GenerateTriaxialSheet(const GeogridProduct& product, const SheetOptions& options);

// The whole number of cells of length `period` in `length` (relative tolerance 1e-9); otherwise
// InputError(where, length, rule naming the period and the nearest valid lengths).
int WholePeriods(const std::string& where, double length, double period);

}  // namespace interlock::geogrid
