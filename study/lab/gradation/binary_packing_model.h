// Analytic estimates of the packing fraction of a binary mixture of spheres against its fines
// fraction: how dense a coarse/fine gradation can get, the reason the thesis (§5.2, after
// McGeary 1961 and Fuggle et al. 2014) picks 40 % fines.
//
// Ideal mixing (Westman & Hugill 1930, "The packing of particles", J. Am. Ceram. Soc. 13,
// 767-779; Furnas 1931, "Grading aggregates I", Ind. Eng. Chem. 23, 1052-1058): for an infinite
// size ratio the fines either fill the coarse skeleton's voids without disturbing it
// (coarse-dominant) or the coarse grains sit in a fine matrix displacing their own volume
// (fine-dominant). With y the fines volume fraction of the solids and φ_c, φ_f the packing
// fractions of each size alone, the apparent volume per unit solid volume is
//   V = max( (1 − y)/φ_c ,  (1 − y) + y/φ_f )   and   φ = 1/V,
// peaking where the two meet, at y* = (1/φ_c − 1) / (1/φ_c − 1 + 1/φ_f). With McGeary's
// single-size 0.625 this is y* = 0.273 and φ = 0.859, the 86 % McGeary (1961) measured for
// large size ratios.
//
// Finite size ratios: the linear packing model of Stovall, de Larrard & Buil (1986, "Linear
// packing density model of grain mixtures", Powder Technol. 48, 1-12), which adds the loosening
// effect a of fines wedged between coarse grains and the wall effect b of coarse grains on the
// fines' packing. For coarse (1) and fine (2) classes,
//   coarse-dominant  γ1 = φ_c / (1 − (1 − a φ_c/φ_f) y)
//   fine-dominant    γ2 = φ_f / (1 − (1 − φ_f + b φ_f (1 − 1/φ_c)) (1 − y))
//   φ = min(γ1, γ2),
// with de Larrard's interaction functions of r = Dmin/Dmax (de Larrard 1999, "Concrete Mixture
// Proportioning", E & FN Spon, §1.2, fitted on binary mixtures of beads and aggregates):
//   a(r) = sqrt(1 − (1 − r)^1.02),   b(r) = 1 − (1 − r)^1.50.
// It tends to ideal mixing as r → 0 (a, b → 0) and to φ_c = φ_f as r → 1. Used here with
// measured single-size packing fractions (as Stovall et al. do), it underestimates the dense
// random packings at large ratios (0.78 at PSR 7 against McGeary's 0.86): a trend, not a target.
//
// One density throughout: mass fractions equal volume fractions.
#pragma once

#include <string_view>

namespace interlock::gradation {

struct BinaryPackingOptions {
  // Packing fraction of the coarse spheres alone [-], (0, 1); McGeary (1961): 0.625 for
  // vibrated single-size shot (the thesis's §5.2 "62.5 %").
  double coarse_packing = 0.625;
  // Packing fraction of the fine spheres alone [-], (0, 1).
  double fine_packing = 0.625;
};

struct DensestBinaryMixture {
  double fines_fraction = 0.0;    // fines fraction by volume (= mass) at the peak [-]
  double packing_fraction = 0.0;  // the peak packing fraction [-]
};

// Throws InputError (`path`/coarse_packing, `path`/fine_packing) unless both are in (0, 1).
void Validate(const BinaryPackingOptions& options, std::string_view path = "packing_model");

// Ideal mixing (Westman & Hugill 1930; Furnas 1931): infinite size ratio. Throws InputError
// for fines_fraction outside [0, 1] or invalid options.
double IdealBinaryPackingFraction(double fines_fraction, const BinaryPackingOptions& options = {});

// The linear packing model at size_ratio = Dmax/Dmin >= 1 (Stovall et al. 1986, de Larrard
// 1999). Throws InputError for fines_fraction outside [0, 1], size_ratio not finite and >= 1,
// or invalid options.
double BinaryPackingFraction(double fines_fraction, double size_ratio,
                             const BinaryPackingOptions& options = {});

// The densest mixture of the linear packing model at `size_ratio`: where its two branches meet
// (closed form). For size_ratio 1 with equal packings every fraction is as dense; the fines
// fraction is then 0. Same errors as BinaryPackingFraction.
DensestBinaryMixture DensestBinaryPacking(double size_ratio,
                                          const BinaryPackingOptions& options = {});

}  // namespace interlock::gradation
