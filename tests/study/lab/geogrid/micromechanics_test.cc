// Thesis §4.4.2 micromechanics against the legible cells of Table 4.4 and the formulas'
// identities; §4.4.4's radius multiplier of equal second moment.
#include "study/lab/geogrid/micromechanics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/error.h"

namespace interlock::geogrid {
namespace {

TEST(Micromechanics, Tx190lContactStiffnessMatchesTable44) {
  // Table 4.4: TX190L kn legible as "2.17E" (exponent lost; N/m).
  const Micromechanics m = DeriveMicromechanics(FindProduct("TX190L"));
  EXPECT_NEAR(m.contact_normal_stiffness / 2.17e7, 1.0, 0.01) << m.contact_normal_stiffness;
}

TEST(Micromechanics, Tx130sContactStiffnessDisagreesWithTable44) {
  // Table 4.4: TX130S kn legible as "9.06E". With the table's inferred data (n = 26, E = 5.44
  // GPa, A = 1.28e-6 m², L = 33 mm) kn = 2n·E·A/L = 1.097e7 N/m, 21% above 9.06e6. The thesis's
  // n for TX130S is illegible; n ≈ 21.5 (or a different E or L) would give 9.06e6. Recorded
  // here, not forced to agree: the rib stiffness is calibrated in tension anyway.
  const GeogridProduct& p = FindProduct("TX130S");
  const Micromechanics m = DeriveMicromechanics(p);
  std::printf("TX130S kn = %.4g N/m (thesis Table 4.4: 9.06E+?), ratio %.3f\n",
              m.contact_normal_stiffness, m.contact_normal_stiffness / 9.06e6);
  EXPECT_NEAR(m.contact_normal_stiffness, 1.0972e7, 1e4);
  EXPECT_GT(m.contact_normal_stiffness / 9.06e6, 1.2);
  // And E·A/L exceeds the measured K (211 vs 189 kN/m): the thesis formula gives k̄n < 0.
  EXPECT_GT(m.elastic_rib_stiffness, p.target_stiffness);
  EXPECT_LT(m.bond_normal_stiffness, 0.0);
  EXPECT_THROW(BondPropertiesFor(p, m, BondStiffnessEstimate::kThesis), InputError);
  EXPECT_NO_THROW(BondPropertiesFor(p, m, BondStiffnessEstimate::kTensionOnly));
}

TEST(Micromechanics, FormulaIdentities) {
  for (const std::string& name : ProductNames()) {
    const GeogridProduct& p = FindProduct(name);
    const Micromechanics m = DeriveMicromechanics(p);
    const double n = p.spheres_per_rib;
    const double e = p.youngs_modulus;
    SCOPED_TRACE(name);
    EXPECT_DOUBLE_EQ(m.shear_modulus, e / (2.0 * (1.0 + p.poisson_ratio)));
    // kn/2n = E·A/L.
    EXPECT_NEAR(m.contact_normal_stiffness / (2.0 * n), e * p.rib_area / p.rib_length,
                1e-9 * m.elastic_rib_stiffness);
    // Shear over normal is G/E for contacts and bonds alike.
    EXPECT_NEAR(m.contact_shear_stiffness / m.contact_normal_stiffness, m.shear_modulus / e, 1e-12);
    EXPECT_NEAR(m.bond_shear_stiffness / m.bond_normal_stiffness, m.shear_modulus / e, 1e-12);
    EXPECT_NEAR(m.bond_shear_stiffness_tension_only / m.bond_normal_stiffness_tension_only,
                m.shear_modulus / e, 1e-12);
    // The thesis split: K = Ā·k̄n/n + kn/(2n).
    EXPECT_NEAR(m.bond_area * m.bond_normal_stiffness / n + m.contact_normal_stiffness / (2.0 * n),
                p.target_stiffness, 1e-9 * p.target_stiffness);
    // Bonds alone, n + 1 in series: K = k̄n·Ā/(n + 1).
    EXPECT_NEAR(m.bond_normal_stiffness_tension_only * m.bond_area / (n + 1.0), p.target_stiffness,
                1e-9 * p.target_stiffness);
    EXPECT_DOUBLE_EQ(m.bond_area, std::numbers::pi * m.bond_radius * m.bond_radius);
    EXPECT_DOUBLE_EQ(m.bond_tensile_strength * m.bond_area, p.rib_tensile_strength);
  }
}

TEST(Micromechanics, LargerRadiusMultiplierLowersBondStiffnessNotRibStiffness) {
  // §4.4.4: "as the radius multiplier increases the bond normal stiffness decreases and the
  // single rib tensile extension behaviour remains unchanged" — k̄n·Ā is invariant.
  GeogridProduct p = FindProduct("TX190L");
  const Micromechanics base = DeriveMicromechanics(p);
  p.radius_multiplier = 20.0;
  const Micromechanics wide = DeriveMicromechanics(p);
  EXPECT_LT(wide.bond_normal_stiffness, base.bond_normal_stiffness);
  EXPECT_NEAR(wide.bond_normal_stiffness * wide.bond_area,
              base.bond_normal_stiffness * base.bond_area,
              1e-6 * base.bond_normal_stiffness * base.bond_area);
  EXPECT_DOUBLE_EQ(wide.contact_normal_stiffness, base.contact_normal_stiffness);
}

TEST(Micromechanics, PrintTable44) {
  // Our Table 4.4 (for the report; the thesis's cells are mostly illegible).
  for (const std::string& name : ProductNames()) {
    const Micromechanics m = DeriveMicromechanics(FindProduct(name));
    std::printf(
        "%-7s kn %.4g ks %.4g N/m | bond kn %.4g ks %.4g Pa/m (thesis) | "
        "tension-only bond kn %.4g Pa/m | bond strength %.4g Pa\n",
        name.c_str(), m.contact_normal_stiffness, m.contact_shear_stiffness,
        m.bond_normal_stiffness, m.bond_shear_stiffness, m.bond_normal_stiffness_tension_only,
        m.bond_tensile_strength);
  }
}

TEST(SecondMoment, CircleGivesRadiusMultiplierOne) {
  const double r = 1.0e-3;
  const double circle = std::numbers::pi * r * r * r * r / 4.0;
  EXPECT_NEAR(RadiusMultiplierForSecondMoment(circle, r), 1.0, 1e-12);
  // λ scales as I^(1/4).
  EXPECT_NEAR(RadiusMultiplierForSecondMoment(16.0 * circle, r), 2.0, 1e-12);
  EXPECT_THROW(RadiusMultiplierForSecondMoment(0.0, r), InputError);
  EXPECT_THROW(RadiusMultiplierForSecondMoment(circle, -r), InputError);
}

TEST(SecondMoment, RectangularRib) {
  const RibSecondMoments s = RectangularRibSecondMoments(2.0e-3, 1.0e-3);
  EXPECT_DOUBLE_EQ(s.out_of_plane, 2.0e-3 * 1.0e-9 / 12.0);
  EXPECT_DOUBLE_EQ(s.in_plane, 1.0e-3 * 8.0e-9 / 12.0);
  EXPECT_THROW(RectangularRibSecondMoments(0.0, 1.0e-3), InputError);
  // TX190L (1.4 mm wide, 2.9 mm deep): the equal-second-moment multipliers of Table 4.7.
  const GeogridProduct& p = FindProduct("TX190L");
  const RibSecondMoments tx = RectangularRibSecondMoments(p.rib_width, p.rib_thickness);
  const double lambda_x = RadiusMultiplierForSecondMoment(tx.out_of_plane, p.sphere_radius);
  const double lambda_y = RadiusMultiplierForSecondMoment(tx.in_plane, p.sphere_radius);
  std::printf("TX190L I_x %.4g m^4 (lambda %.3f), I_y %.4g m^4 (lambda %.3f)\n", tx.out_of_plane,
              lambda_x, tx.in_plane, lambda_y);
  EXPECT_GT(tx.out_of_plane, tx.in_plane);
  EXPECT_GT(lambda_x, p.radius_multiplier);
  EXPECT_LT(lambda_y, p.radius_multiplier);
}

TEST(BondProperties, TensionOnlyIsTheDefault) {
  const GeogridProduct& p = FindProduct("TX190L");
  const Micromechanics m = DeriveMicromechanics(p);
  const BondProperties b = BondPropertiesFor(p, m);
  EXPECT_EQ(b.name, "TX190L");
  EXPECT_DOUBLE_EQ(b.radius_multiplier, 1.14);
  EXPECT_DOUBLE_EQ(b.normal_stiffness, m.bond_normal_stiffness_tension_only);
  EXPECT_DOUBLE_EQ(b.tensile_strength, m.bond_tensile_strength);
  const BondProperties thesis = BondPropertiesFor(p, m, BondStiffnessEstimate::kThesis);
  EXPECT_DOUBLE_EQ(thesis.normal_stiffness, m.bond_normal_stiffness);
  EXPECT_GT(thesis.normal_stiffness, 0.0);  // TX190L: E·A/L = 386 kN/m < K = 451 kN/m
}

}  // namespace
}  // namespace interlock::geogrid
