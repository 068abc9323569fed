#include "study/lab/geogrid/product_table.h"

#include <array>
#include <cctype>
#include <cmath>

#include "engine/error.h"
#include "engine/format.h"
#include "study/text/closest_name.h"

namespace interlock::geogrid {
namespace {

// Polypropylene, shared by the three products (geogrids.md: 905-910 kg/m³, ν ≈ 0.4, literature
// values; the thesis's Table 4.2 ν column is illegible).
constexpr double kDensity = 905.0;
constexpr double kPoisson = 0.4;

// TX190L's single-rib maximum load, the mean of 10 trials (thesis Table 4.1).
constexpr double kTx190lStrength = 1230.0;  // [N]
constexpr double kTx190lArea = 4.06e-6;     // [m²]

GeogridProduct Tx130s() {
  GeogridProduct p;
  p.name = "TX130S";
  p.rib_length = 0.033;  // geogrids.md (Tensar data)
  // Table 4.3 legible "1.28E"; exponent inferred: K·L/E = 189e3·0.035/5.44e9 = 1.22e-6 at the
  // tested free length (extension 1.75e-4 m at 0.5% strain → 35 mm).
  p.rib_area = 1.28e-6;
  p.rib_width = 0.0;  // unknown (Table 4.5 gives TX190L only)
  p.rib_thickness = 0.0;
  // Inferred from the modulus standard deviation and COV: 707 MPa / 0.13 = 5.44 GPa.
  p.youngs_modulus = 5.44e9;
  p.poisson_ratio = kPoisson;
  p.density = kDensity;
  p.target_stiffness = 189e3;  // geogrids.md, rib stiffness at 0.5% strain
  // Unknown: TX190L's strength scaled by area, i.e. the same breaking stress of the polymer
  // (1230 N / 4.06e-6 m² = 303 MPa) → 388 N.
  p.rib_tensile_strength = kTx190lStrength * 1.28e-6 / kTx190lArea;
  // Inferred: with λ = 1.14 the bond radius 1.14·0.56 mm = 0.638 mm has π·R̄² = 1.28e-6 m², the
  // rib area (the same construction that gives TX190L's λ = 1.14 with r = 1 mm).
  p.sphere_radius = 0.56e-3;
  p.radius_multiplier = 1.14;
  // Inferred: n = 26 spheres of 1.12 mm leave 33 - 29.12 = 3.88 mm for two junction radii,
  // so R_j = 1.94 mm and the rib is filled exactly (no gap). The thesis's n is illegible.
  p.spheres_per_rib = 26;
  p.junction_radius = 1.94e-3;
  return p;
}

GeogridProduct Tx140() {
  GeogridProduct p;
  p.name = "TX140";
  p.rib_length = 0.040;  // geogrids.md (Tensar data)
  // Inferred (Table 4.3 row illegible): A ≈ K·L/E = 194e3·0.040/5.9e9 = 1.32e-6 → 1.3e-6.
  p.rib_area = 1.3e-6;
  p.rib_width = 0.0;  // unknown
  p.rib_thickness = 0.0;
  // Inferred from the modulus standard deviation and COV: 707 MPa / 0.12 = 5.9 GPa.
  p.youngs_modulus = 5.9e9;
  p.poisson_ratio = kPoisson;
  p.density = kDensity;
  p.target_stiffness = 194e3;  // geogrids.md
  // Unknown: TX190L's strength scaled by area (same polymer breaking stress) → 394 N.
  p.rib_tensile_strength = kTx190lStrength * 1.3e-6 / kTx190lArea;
  // Inferred as for TX130S: λ·r = 0.638 mm gives π·R̄² = 1.28e-6 m², 1.5% below the area.
  p.sphere_radius = 0.56e-3;
  p.radius_multiplier = 1.14;
  // Inferred: 32 spheres of 1.12 mm leave 40 - 35.84 = 4.16 mm, R_j = 2.08 mm (rib filled).
  p.spheres_per_rib = 32;
  p.junction_radius = 2.08e-3;
  return p;
}

GeogridProduct Tx190l() {
  GeogridProduct p;
  p.name = "TX190L";
  p.rib_length = 0.060;  // thesis §5.3 ("rib length equal to 60 mm")
  // Table 4.3 legible "4.06E"; exponent inferred: K·L/E = 451e3·0.055/5.7e9 = 4.35e-6.
  p.rib_area = kTx190lArea;
  // Table 4.5 legible "b = 1.4E-3 m"; the thickness is inferred as area / width (a rectangular
  // section of the same area). That makes the rib deeper (2.9 mm) than wide, so its in-plane
  // second moment is the smaller one, as §4.4.4 says ("a single rib will buckle on the y-y axis
  // (in-plane)").
  p.rib_width = 1.4e-3;
  p.rib_thickness = kTx190lArea / 1.4e-3;
  // Inferred from the modulus standard deviation and COV: 398 MPa / 0.07 = 5.7 GPa.
  p.youngs_modulus = 5.7e9;
  p.poisson_ratio = kPoisson;
  p.density = kDensity;
  p.target_stiffness = 451e3;  // geogrids.md
  p.rib_tensile_strength = kTx190lStrength;
  // Inferred: r = 1 mm with the thesis's λ = 1.14 gives a bond radius of 1.14 mm and
  // π·R̄² = 4.08e-6 m² ≈ the rib area — how λ = 1.14 arises (equal area, thesis §4.4.2: "the
  // geometry of the cross-section area was changed to a circle, but its area value was not
  // changed").
  p.sphere_radius = 1.0e-3;
  p.radius_multiplier = 1.14;
  // Inferred: 28 spheres (kn = 2n·E·A/L then gives the legible 2.17E of Table 4.4) of 2 mm
  // plus two junction radii of 2 mm fill 4 + 56 = 60 mm exactly.
  p.spheres_per_rib = 28;
  p.junction_radius = 2.0e-3;
  return p;
}

// Immutable, built on first use (function-local static: no global mutable state).
const std::array<GeogridProduct, 3>& Table() {
  static const std::array<GeogridProduct, 3> table{Tx130s(), Tx140(), Tx190l()};
  return table;
}

}  // namespace

void GeogridProduct::Validate(const std::string& path) const {
  auto fail = [&](const char* field, const std::string& value, const std::string& rule) {
    throw InputError(path + "/" + field, value, rule);
  };
  auto positive = [&](const char* field, double value, const char* unit) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      fail(field, FormatNumber(value), std::string("must be positive and finite [") + unit + "]");
    }
  };
  auto optional = [&](const char* field, double value) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      fail(field, FormatNumber(value), "must be zero (unknown) or positive [m]");
    }
  };
  if (name.empty()) fail("name", "\"\"", "a product needs a name");
  positive("rib_length", rib_length, "m");
  positive("rib_area", rib_area, "m²");
  optional("rib_width", rib_width);
  optional("rib_thickness", rib_thickness);
  positive("youngs_modulus", youngs_modulus, "Pa");
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5)) {
    fail("poisson_ratio", FormatNumber(poisson_ratio), "must be in [0, 0.5)");
  }
  positive("density", density, "kg/m³");
  positive("target_stiffness", target_stiffness, "N/m");
  positive("rib_tensile_strength", rib_tensile_strength, "N");
  positive("sphere_radius", sphere_radius, "m");
  if (spheres_per_rib < 2) {
    fail("spheres_per_rib", std::to_string(spheres_per_rib),
         "must be at least 2 (a rib is a chain of spheres between two junctions)");
  }
  positive("junction_radius", junction_radius, "m");
  positive("radius_multiplier", radius_multiplier, "-");
  if (junction_radius < sphere_radius) {
    fail("junction_radius", FormatNumber(junction_radius),
         "must be at least sphere_radius (" + FormatNumber(sphere_radius) +
             " m): the first spheres of two ribs 60° apart would overlap at the junction");
  }
  const double filled = 2.0 * junction_radius + 2.0 * spheres_per_rib * sphere_radius;
  if (filled > rib_length * (1.0 + 1e-9)) {
    fail("rib_length", FormatNumber(rib_length),
         "too short for its spheres: 2·junction_radius + 2·spheres_per_rib·sphere_radius = " +
             FormatNumber(filled) + " m must not exceed it");
  }
}

const GeogridProduct& FindProduct(std::string_view name) {
  for (const GeogridProduct& p : Table()) {
    if (p.name == name) return p;
  }
  const std::vector<std::string> names = ProductNames();
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  std::string rule = "unknown geogrid product (known: " + known + ")";
  // A truncated name ("TX190") is as close by edit distance to another product ("TX140") as to
  // its own; a candidate that starts with the name wins the tie.
  // (Compared case-insensitively, as ClosestName does.)
  auto starts_with = [](std::string_view text, std::string_view prefix) {
    if (prefix.empty() || prefix.size() >= text.size()) return false;
    for (std::size_t i = 0; i < prefix.size(); ++i) {
      if (std::tolower(static_cast<unsigned char>(text[i])) !=
          std::tolower(static_cast<unsigned char>(prefix[i]))) {
        return false;
      }
    }
    return true;
  };
  std::string closest;
  for (const std::string& n : names) {
    if (starts_with(n, name)) {
      closest = n;
      break;
    }
  }
  if (closest.empty()) closest = ClosestName(name, names);
  if (!closest.empty()) rule += "; did you mean '" + closest + "'?";
  throw InputError("geogrid product", "'" + std::string(name) + "'", rule);
}

std::vector<std::string> ProductNames() {
  std::vector<std::string> names;
  for (const GeogridProduct& p : Table()) names.push_back(p.name);
  return names;
}

}  // namespace interlock::geogrid
