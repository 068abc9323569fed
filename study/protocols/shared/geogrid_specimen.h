// GeogridSpecimen: the parameters every geogrid lab test shares — which product, with which
// overrides, and the contact and bond properties derived for it (study/lab/geogrid/micromechanics.h).
//
// Parameters read (all optional):
//   product                       built-in product name (default "TX190L")
//   radius_multiplier             λ, overrides the product's [-]
//   spheres_per_rib               n, overrides the product's [-]
//   bond_normal_stiffness         k̄n [Pa/m]; default: the tension-only estimate K·(n+1)/Ā
//   bond_normal_stiffness_factor  multiplies the default estimate (a well-scaled calibration
//                                 variable: 1 is the estimate) [-]
//   bond_tensile_strength         σ̄c [Pa]; default: rib strength / Ā
//   bond_moment_contribution      β̄ of σ̄ = F̄n/Ā + β̄·|M̄b|·R̄/Ī (default 0: ribs break in
//                                 tension; 1 is PFC's default; micromechanics.cc says why)
//   bond_bending_yield_stress     σ̄y [Pa]: the bending moment yields at σ̄y·4R̄³/3 (default
//                                 the bond tensile strength; 0: elastic bending)
//   contact_friction              friction of the spheres' linear contacts (default 0.5)
// k̄s follows k̄n with the ratio G/E, G = E/(2(1+ν)) (thesis §4.4.2).
#pragma once

#include <string>
#include <vector>

#include "engine/parallel_bond.h"
#include "engine/world.h"
#include "study/lab/geogrid/micromechanics.h"
#include "study/lab/geogrid/product_table.h"
#include "study/virtual_test/parameter_reader.h"

namespace interlock {

struct GeogridSpecimen {
  geogrid::GeogridProduct product;
  geogrid::Micromechanics micro;
  BondProperties bond;
  Material material;  // the spheres' density and linear contact
};

// Reads the shared keys through `reader` (its issues collect any error); always returns a
// usable specimen (the default product when the input is bad).
GeogridSpecimen ReadGeogridSpecimen(ParameterReader& reader);

}  // namespace interlock
