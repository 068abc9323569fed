// Geogrid products: the measured and modelled data of one triaxial (multiaxial) geogrid, and the
// built-in table of the three Tensar TriAx products studied by the thesis (Peralta 2016, ch. IV:
// TX130S, TX140, TX190L).
//
// A product holds two kinds of numbers: what the physical rib is (its length, cross-section,
// modulus, the stiffness and strength measured in single-rib tensile tests, Table 4.1-4.2) and
// how the DEM model represents it (a chain of `spheres_per_rib` equal spheres between two larger
// junction spheres, parallel-bonded with radius multiplier λ, Table 4.3). The micromechanical
// parameters (contact and bond stiffnesses) are derived from both by micromechanics.h and are
// not stored here, so that a product cannot disagree with its own derivation.
//
// Many cells of the thesis's tables did not survive text extraction; every value in the table
// that is inferred rather than read is marked as such in product_table.cc with its reasoning
// (see also ../shared/data/geogrids.md).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace interlock::geogrid {

struct GeogridProduct {
  std::string name;  // e.g. "TX190L"

  // --- the physical rib ---
  double rib_length = 0.0;        // junction centre to junction centre [m]; > 0
  double rib_area = 0.0;          // real rib cross-section [m²]; > 0
  double rib_width = 0.0;         // in-plane width of the rib [m]; 0 when unknown
  double rib_thickness = 0.0;     // out-of-plane thickness (depth) of the rib [m]; 0 when unknown
  double youngs_modulus = 0.0;    // E of the polymer [Pa]; > 0
  double poisson_ratio = 0.4;     // ν [-] in [0, 0.5); 0.4 is typical of polypropylene
  double density = 905.0;         // [kg/m³]; > 0; polypropylene 905-910
  double target_stiffness = 0.0;  // K, rib stiffness at 0.5% strain [N/m]; > 0
  double rib_tensile_strength = 0.0;  // maximum single-rib load [N]; > 0

  // --- the DEM model of the rib (thesis §4.4.2, Table 4.3) ---
  double sphere_radius = 0.0;      // r, radius of the rib spheres [m]; > 0
  int spheres_per_rib = 0;         // n, rib spheres between two junctions [-]; ≥ 2
  double junction_radius = 0.0;    // R_j, radius of the junction spheres [m]; ≥ r
  double radius_multiplier = 1.0;  // λ: parallel-bond radius = λ·r [-]; > 0

  // Throws interlock::InputError naming `path` + "/field", the value and the rule broken. The
  // geometric rule: n rib spheres and the two junction radii fit in one rib length,
  // 2·R_j + 2·n·r ≤ rib_length (to a relative 1e-9), so that no sphere overlaps its neighbour;
  // and R_j ≥ r, so that the first spheres of two ribs 60° apart at a junction do not overlap
  // (their centres are R_j + r apart, which must be at least 2r).
  void Validate(const std::string& path) const;
};

// The built-in product of that name (exact, case-sensitive). Throws InputError for an unknown
// name, listing the known ones and suggesting the closest ("TX190" → did you mean 'TX190L'?).
const GeogridProduct& FindProduct(std::string_view name);

// Names of the built-in products, in table order.
std::vector<std::string> ProductNames();

}  // namespace interlock::geogrid
