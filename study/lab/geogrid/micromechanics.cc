#include "study/lab/geogrid/micromechanics.h"

#include <cmath>
#include <numbers>

#include "engine/error.h"
#include "engine/format.h"

namespace interlock::geogrid {

Micromechanics DeriveMicromechanics(const GeogridProduct& p) {
  p.Validate("geogrid product '" + p.name + "'");
  const double n = p.spheres_per_rib;
  const double e = p.youngs_modulus;
  Micromechanics m;
  m.shear_modulus = e / (2.0 * (1.0 + p.poisson_ratio));  // isotropic elasticity (§4.4.2)
  const double g_over_e = m.shear_modulus / e;
  // kn/(2n) = E·A/L (§4.4.2, after Itasca 2015).
  m.elastic_rib_stiffness = e * p.rib_area / p.rib_length;
  m.contact_normal_stiffness = 2.0 * n * m.elastic_rib_stiffness;
  m.contact_shear_stiffness = m.contact_normal_stiffness * g_over_e;
  m.bond_radius = p.radius_multiplier * p.sphere_radius;
  m.bond_area = std::numbers::pi * m.bond_radius * m.bond_radius;
  // k̄n = (K − kn/(2n))·n/Ā (§4.4.2), Ā the bond area (see the header).
  m.bond_normal_stiffness = (p.target_stiffness - m.elastic_rib_stiffness) * n / m.bond_area;
  m.bond_shear_stiffness = m.bond_normal_stiffness * g_over_e;
  // n + 1 bonds in series, each of axial stiffness k̄n·Ā: K = k̄n·Ā/(n+1).
  m.bond_normal_stiffness_tension_only = p.target_stiffness * (n + 1.0) / m.bond_area;
  m.bond_shear_stiffness_tension_only = m.bond_normal_stiffness_tension_only * g_over_e;
  m.bond_tensile_strength = p.rib_tensile_strength / m.bond_area;
  return m;
}

BondProperties BondPropertiesFor(const GeogridProduct& p, const Micromechanics& m,
                                 BondStiffnessEstimate estimate) {
  BondProperties b;
  b.name = p.name;
  b.radius_multiplier = p.radius_multiplier;
  const bool thesis = estimate == BondStiffnessEstimate::kThesis;
  b.normal_stiffness = thesis ? m.bond_normal_stiffness : m.bond_normal_stiffness_tension_only;
  b.shear_stiffness = thesis ? m.bond_shear_stiffness : m.bond_shear_stiffness_tension_only;
  if (!(b.normal_stiffness > 0.0)) {
    throw InputError("geogrid product '" + p.name + "' bond normal stiffness",
                     FormatNumber(b.normal_stiffness) + " Pa/m",
                     "the thesis estimate (K − E·A/L)·n/Ā is not positive because E·A/L = " +
                         FormatNumber(m.elastic_rib_stiffness) + " N/m is not below K = " +
                         FormatNumber(p.target_stiffness) + " N/m; use the tension-only estimate");
  }
  b.tensile_strength = m.bond_tensile_strength;
  // How the rib fails. The rib's strength is measured in tension (single-rib tests, Table 4.1),
  // and an oriented polypropylene rib yields in bending rather than snapping. PFC's default
  // β̄ = 1 breaks a bond once σ̄c is reached at the disc's edge by bending alone — at a moment
  // σ̄c·Ī/R̄ = 0.35 N·m for TX190L, where stones press ribs between junctions — so a sheet under
  // a plate tore by bending while its largest tension stayed below 15 % of the rib strength
  // (docs/cyclic-test-log.md). So: bonds break in tension or shear only
  // (β̄ = 0), and the bending moment yields at the full plastic moment σ̄y·4R̄³/3 with
  // σ̄y = σ̄c (inferred: the thesis gives no yield stress; drawn polypropylene's yield is close
  // to its strength).
  b.moment_contribution = 0.0;
  b.bending_yield_stress = m.bond_tensile_strength;
  return b;
}

RibSecondMoments RectangularRibSecondMoments(double width, double thickness) {
  if (!(width > 0.0) || !(thickness > 0.0)) {
    throw InputError("rib section", FormatNumber(width) + " m × " + FormatNumber(thickness) + " m",
                     "width and thickness must be positive");
  }
  RibSecondMoments s;
  s.out_of_plane = width * thickness * thickness * thickness / 12.0;
  s.in_plane = thickness * width * width * width / 12.0;
  return s;
}

double RadiusMultiplierForSecondMoment(double second_moment, double sphere_radius) {
  if (!(second_moment > 0.0) || !std::isfinite(second_moment)) {
    throw InputError("second moment", FormatNumber(second_moment) + " m⁴", "must be positive");
  }
  if (!(sphere_radius > 0.0) || !std::isfinite(sphere_radius)) {
    throw InputError("sphere radius", FormatNumber(sphere_radius) + " m", "must be positive");
  }
  // π·R̄⁴/4 = I for a circular section (Figure 4.18b).
  return std::pow(4.0 * second_moment / std::numbers::pi, 0.25) / sphere_radius;
}

}  // namespace interlock::geogrid
