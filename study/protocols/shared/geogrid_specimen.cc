#include "study/protocols/shared/geogrid_specimen.h"

#include <limits>

#include "engine/error.h"

namespace interlock {

GeogridSpecimen ReadGeogridSpecimen(ParameterReader& r) {
  GeogridSpecimen s;
  const std::string name = r.String("product", "TX190L");
  try {
    s.product = geogrid::FindProduct(name);
  } catch (const InputError& e) {
    r.Issue("product", "\"" + name + "\"", e.rule());
    s.product = geogrid::FindProduct("TX190L");
  }
  s.product.radius_multiplier =
      r.Positive("radius_multiplier", s.product.radius_multiplier, 1000.0);
  s.product.spheres_per_rib = r.Integer("spheres_per_rib", s.product.spheres_per_rib, 2, 10000);
  if (r.Has("spheres_per_rib")) {
    // More spheres in the same rib: shrink them to fit between the junctions.
    const double room = s.product.rib_length - 2.0 * s.product.junction_radius;
    s.product.sphere_radius = std::min(s.product.sphere_radius,
                                       room / (2.0 * s.product.spheres_per_rib));
  }
  try {
    s.product.Validate(r.pointer());
    s.micro = geogrid::DeriveMicromechanics(s.product);
  } catch (const InputError& e) {
    r.Issue("", e.where() + " = " + e.value(), e.rule());
    s.product = geogrid::FindProduct("TX190L");
    s.micro = geogrid::DeriveMicromechanics(s.product);
  }
  s.bond = geogrid::BondPropertiesFor(s.product, s.micro);
  const double factor = r.Positive("bond_normal_stiffness_factor", 1.0, 1e6);
  const double shear_ratio = s.micro.shear_modulus / s.product.youngs_modulus;  // G/E
  s.bond.normal_stiffness =
      r.Positive("bond_normal_stiffness", factor * s.bond.normal_stiffness, 1e20);
  if (r.Has("bond_normal_stiffness") && r.Has("bond_normal_stiffness_factor")) {
    r.Issue("bond_normal_stiffness_factor", "given", "give bond_normal_stiffness or the factor, not both");
  }
  s.bond.shear_stiffness = shear_ratio * s.bond.normal_stiffness;
  s.bond.tensile_strength = r.Positive("bond_tensile_strength", s.bond.tensile_strength, 1e15);
  s.bond.moment_contribution =
      r.Number("bond_moment_contribution", s.bond.moment_contribution, 0.0, 1.0);
  // Plastic bending (engine/parallel_bond.h); default the tensile strength (micromechanics.cc);
  // 0 keeps the bonds elastic in bending.
  const double yield = r.Number("bond_bending_yield_stress", s.bond.tensile_strength, 0.0, 1e15);
  s.bond.bending_yield_stress = yield > 0.0 ? yield : std::numeric_limits<double>::infinity();

  s.material.name = s.product.name;
  s.material.density = s.product.density;
  s.material.contact.normal_stiffness = s.micro.contact_normal_stiffness;
  s.material.contact.shear_stiffness = s.micro.contact_shear_stiffness;
  s.material.contact.friction = r.Number("contact_friction", 0.5, 0.0, 10.0);
  return s;
}

}  // namespace interlock
