#include "study/protocols/shared/geogrid_specimen.h"

#include <algorithm>
#include <limits>

#include "engine/error.h"

namespace interlock {

const OptionSet<GeogridOptions>& GeogridOptionSet() {
  using O = GeogridOptions;
  static const OptionSet<O> set =
      OptionSet<O>("the geogrid specimen: product, overrides and bond properties")
          .String("product", &O::product, "TX190L", geogrid::ProductNames(),
                  "built-in geogrid product (study/lab/geogrid/product_table.h)")
          .OptionalNumber("radius_multiplier", &O::radius_multiplier, "1", "the product's",
                          OptionRange::OpenClosed(0, 1000),
                          "λ, parallel-bond radius over rib-sphere radius")
          .OptionalInteger("spheres_per_rib", &O::spheres_per_rib, "", "the product's", 2, 10000,
                           "n, rib spheres between two junctions (more shrink to fit the rib)")
          .OptionalNumber("bond_normal_stiffness", &O::bond_normal_stiffness, "Pa/m",
                          "factor × the tension-only estimate K·(n+1)/Ā",
                          OptionRange::OpenClosed(0, 1e20), "k̄n of the rib bonds")
          .Number("bond_normal_stiffness_factor", &O::bond_normal_stiffness_factor, "1", 1.0,
                  OptionRange::OpenClosed(0, 1e6),
                  "multiplies the estimated k̄n (a well-scaled calibration variable)")
          .OptionalNumber("bond_tensile_strength", &O::bond_tensile_strength, "Pa",
                          "rib strength / Ā", OptionRange::OpenClosed(0, 1e15),
                          "σ̄c of the rib bonds")
          .OptionalNumber("bond_moment_contribution", &O::bond_moment_contribution, "1",
                          "the micromechanics' (0: ribs break in tension)",
                          OptionRange::Closed(0, 1),
                          "β̄ of σ̄ = F̄n/Ā + β̄·|M̄b|·R̄/Ī (1 is PFC's; micromechanics.cc)")
          .OptionalNumber("bond_bending_yield_stress", &O::bond_bending_yield_stress, "Pa",
                          "bond_tensile_strength", OptionRange::Closed(0, 1e15),
                          "σ̄y: the bending moment yields at σ̄y·4R̄³/3 (0: elastic bending)")
          .Number("contact_friction", &O::contact_friction, "1", 0.5, OptionRange::Closed(0, 10),
                  "friction of the spheres' linear contacts")
          .Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
            if (o.bond_normal_stiffness && o.bond_normal_stiffness_factor != 1.0) {
              issues->push_back({pointer + "/bond_normal_stiffness_factor",
                                 nlohmann::json(o.bond_normal_stiffness_factor).dump(),
                                 "give bond_normal_stiffness or the factor, not both"});
            }
          })
          .Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
            // The overrides must leave a product that can be built (spheres that fit the rib).
            try {
              (void)MakeGeogridSpecimen(o);
            } catch (const InputError& e) {
              // Validate("") names the field "/sphere_radius": below the parameters.
              issues->push_back({pointer, pointer + e.where() + " = " + e.value(), e.rule()});
            }
          });
  return set;
}

GeogridSpecimen MakeGeogridSpecimen(const GeogridOptions& o) {
  GeogridSpecimen s;
  s.product = geogrid::FindProduct(o.product);
  if (o.radius_multiplier) s.product.radius_multiplier = *o.radius_multiplier;
  if (o.spheres_per_rib) {
    s.product.spheres_per_rib = *o.spheres_per_rib;
    // More spheres in the same rib: shrink them to fit between the junctions.
    const double room = s.product.rib_length - 2.0 * s.product.junction_radius;
    s.product.sphere_radius =
        std::min(s.product.sphere_radius, room / (2.0 * s.product.spheres_per_rib));
  }
  s.product.Validate("");
  s.micro = geogrid::DeriveMicromechanics(s.product);
  s.bond = geogrid::BondPropertiesFor(s.product, s.micro);
  const double shear_ratio = s.micro.shear_modulus / s.product.youngs_modulus;  // G/E
  s.bond.normal_stiffness = o.bond_normal_stiffness.value_or(o.bond_normal_stiffness_factor *
                                                             s.bond.normal_stiffness);
  s.bond.shear_stiffness = shear_ratio * s.bond.normal_stiffness;
  s.bond.tensile_strength = o.bond_tensile_strength.value_or(s.bond.tensile_strength);
  s.bond.moment_contribution = o.bond_moment_contribution.value_or(s.bond.moment_contribution);
  // Plastic bending (engine/parallel_bond.h); 0 keeps the bonds elastic in bending.
  const double yield = o.bond_bending_yield_stress.value_or(s.bond.tensile_strength);
  s.bond.bending_yield_stress = yield > 0.0 ? yield : std::numeric_limits<double>::infinity();

  s.material.name = s.product.name;
  s.material.density = s.product.density;
  s.material.contact.normal_stiffness = s.micro.contact_normal_stiffness;
  s.material.contact.shear_stiffness = s.micro.contact_shear_stiffness;
  s.material.contact.friction = o.contact_friction;
  return s;
}

void ResolveGeogridOptions(GeogridOptions& o) {
  const GeogridSpecimen s = MakeGeogridSpecimen(o);
  o.radius_multiplier = s.product.radius_multiplier;
  o.bond_tensile_strength = s.bond.tensile_strength;
  o.bond_moment_contribution = s.bond.moment_contribution;
  if (!o.bond_bending_yield_stress) o.bond_bending_yield_stress = s.bond.tensile_strength;
}

}  // namespace interlock
