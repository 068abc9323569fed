// Micromechanical parameters of a bonded-sphere geogrid rib, from the rib's measured properties
// (thesis Peralta 2016, §4.4.2 "Development of micromechanical parameters for geogrid model",
// Table 4.4; and §4.4.4, Tables 4.5-4.7, for the radius multiplier of equal second moment).
//
// The thesis's chain of n spheres has a contact part and a bond part acting together (Itasca
// 2015), and splits the measured rib stiffness K between them:
//
//     K = Ā·k̄n/n + kn/(2n),     kn/(2n) = E·A/L                       (§4.4.2)
//
// so the contact stiffness comes from the elastic rib alone, kn = 2n·E·A/L, and the bond takes
// the rest, k̄n = (K − kn/(2n))·n/Ā. Shear stiffnesses follow from G = E/(2(1+ν)) with the same
// ratio, ks/kn = k̄s/k̄n = G/E (the thesis's "k̄s ≈ G/2r" fragment is PFC's deformability pair
// k̄n = E/2r, k̄s = G/2r, whose ratio is the same G/E).
//
// Ā here is the *bond* area π(λr)², which is what PFC uses. The thesis's λ = 1.14 was chosen so
// that Ā equals the rib area (§4.4.2: the section "was changed to a circle, but its area value
// was not changed"), so for that λ this is the thesis's A; for other λ, dividing by Ā gives
// exactly the thesis's remark (§4.4.4) that "as the radius multiplier increases the bond normal
// stiffness decreases and the single rib tensile extension behaviour remains unchanged".
//
// The split assumes contacts that carry tension. This engine's linear contact does not (it acts
// only on overlap), so in a pulled rib the bonds act alone: n + 1 bonds in series (n spheres
// between two junctions), each of axial stiffness k̄n·Ā, give K = k̄n·Ā/(n+1). That second
// estimate, k̄n = K·(n+1)/Ā, is the calibration's starting point here. (When E·A/L ≥ K — the
// elastic rib alone is already stiffer than measured, as with the TX130S data — the thesis
// formula gives k̄n ≤ 0; it is reported as computed, not clipped.)
#pragma once

#include "engine/parallel_bond.h"
#include "study/lab/geogrid/product_table.h"

namespace interlock::geogrid {

struct Micromechanics {
  double shear_modulus = 0.0;             // G = E/(2(1+ν)) [Pa]
  double elastic_rib_stiffness = 0.0;     // E·A/L = kn/(2n), A the real rib area [N/m]
  double contact_normal_stiffness = 0.0;  // kn = 2n·E·A/L [N/m]
  double contact_shear_stiffness = 0.0;   // ks = kn·G/E [N/m]
  double bond_radius = 0.0;               // R̄ = λ·r [m]
  double bond_area = 0.0;                 // Ā = π·R̄² [m²]
  double bond_normal_stiffness = 0.0;  // k̄n = (K − kn/(2n))·n/Ā, thesis [Pa/m]; may be ≤ 0
  double bond_shear_stiffness = 0.0;   // k̄s = k̄n·G/E [Pa/m]
  // Bonds alone in tension (no-tension contacts): k̄n = K·(n+1)/Ā, k̄s = k̄n·G/E [Pa/m].
  double bond_normal_stiffness_tension_only = 0.0;
  double bond_shear_stiffness_tension_only = 0.0;
  // Normal stress on a bond when the rib carries its maximum load in pure tension: every bond
  // of the chain carries the whole load, σ̄ = F_max/Ā [Pa].
  double bond_tensile_strength = 0.0;
};

// Validates the product (InputError) and derives its parameters as above.
Micromechanics DeriveMicromechanics(const GeogridProduct& product);

// Which bond stiffness estimate BondPropertiesFor uses.
enum class BondStiffnessEstimate {
  kTensionOnly,  // k̄n = K·(n+1)/Ā: bonds alone carry tension (this engine's contacts)
  kThesis,       // k̄n = (K − kn/(2n))·n/Ā, thesis §4.4.2
};

// Parallel-bond properties of the product (engine/parallel_bond.h): λ, the chosen stiffness
// estimate, the tensile strength above, and an unbreakable shear strength (the thesis gives no
// shear or junction strength; a test that needs one sets it). Throws InputError when the chosen
// estimate is not positive (the thesis formula for a rib with E·A/L ≥ K).
BondProperties BondPropertiesFor(
    const GeogridProduct& product, const Micromechanics& m,
    BondStiffnessEstimate estimate = BondStiffnessEstimate::kTensionOnly);

// Second moments of area of a rectangular rib (thesis Figure 4.18a, Table 4.5): width w in the
// plane of the sheet, thickness t out of it.
struct RibSecondMoments {
  double out_of_plane = 0.0;  // I_x = w·t³/12, bending out of the sheet's plane [m⁴]
  double in_plane = 0.0;      // I_y = t·w³/12, bending in the plane [m⁴]
};
RibSecondMoments RectangularRibSecondMoments(double width, double thickness);

// The radius multiplier λ that gives a circular bond section of radius λ·r the second moment I:
// π(λr)⁴/4 = I → λ = (4I/π)^(1/4)/r (thesis §4.4.4, Figure 4.18b, Table 4.7). Throws InputError
// unless both arguments are positive.
double RadiusMultiplierForSecondMoment(double second_moment, double sphere_radius);

}  // namespace interlock::geogrid
