// GeogridSpecimen: the options every geogrid test shares — which product, with which overrides,
// and the contact and bond properties derived for it (study/lab/geogrid/micromechanics.h). The
// rib, flexural and compression tests read these options beside their own (OptionSet::Include);
// the cyclic plate test reads them under "geogrid" (OptionSet::Object). `interlock describe
// rib_tensile` lists them with their units, defaults and ranges (GeogridOptionSet() below).
// k̄s follows k̄n with the ratio G/E, G = E/(2(1+ν)) (thesis §4.4.2).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/parallel_bond.h"
#include "engine/world.h"
#include "study/lab/geogrid/micromechanics.h"
#include "study/lab/geogrid/product_table.h"
#include "study/virtual_test/option_set.h"

namespace interlock {

// The geogrid options as given; the computed defaults (the product's λ, the bond estimates)
// are unset until ResolveGeogridOptions() fills those that feed back unchanged. Defaults: the
// declaration, GeogridOptionSet().
struct GeogridOptions {
  std::string product;
  std::optional<double> radius_multiplier;      // λ [-]; default the product's
  std::optional<int> spheres_per_rib;           // n; default the product's
  std::optional<double> bond_normal_stiffness;  // k̄n [Pa/m]; default factor × estimate
  double bond_normal_stiffness_factor;
  std::optional<double> bond_tensile_strength;     // σ̄c [Pa]; default rib strength / Ā
  std::optional<double> bond_moment_contribution;  // β̄; default the micromechanics' (0)
  std::optional<double> bond_bending_yield_stress;  // σ̄y [Pa]; default σ̄c; 0: elastic
  double contact_friction;
  bool operator==(const GeogridOptions&) const = default;
};

const OptionSet<GeogridOptions>& GeogridOptionSet();

struct GeogridSpecimen {
  geogrid::GeogridProduct product;
  geogrid::Micromechanics micro;
  BondProperties bond;
  Material material;  // the spheres' density and linear contact
};

// The specimen of valid options (GeogridOptionSet().Read() refused any that cannot be built).
// Throws InputError for options that were not read through the declaration and break a rule.
GeogridSpecimen MakeGeogridSpecimen(const GeogridOptions& options);

// Fills the computed defaults that give the same specimen when read back: λ, σ̄c, β̄, σ̄y.
// k̄n stays unset unless given (it is factor × the estimate: read back beside a factor other
// than 1 it would be refused) and so does n (giving n also shrinks the spheres to fit); the
// metrics report both.
void ResolveGeogridOptions(GeogridOptions& options);

}  // namespace interlock
