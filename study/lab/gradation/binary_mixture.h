// Peralta's binary mixtures (2016 thesis, chapter V, §5.2): spheres of two sizes whose coarse
// diameter is tied to the geogrid's rib length, and the particle counts that fill a layer.
//
// The thesis relates the coarse diameter Dmax to the rib length of the triaxial geogrid (not to
// its aperture, as square-aperture studies do: Brown et al. 2007, Indraratna et al. 2012), takes
// a particle size ratio PSR = Dmax/Dmin = 2.1 as a tractable start (McGeary 1961 needs ≈ 7 for
// the densest binary packing) and 40 % fines by mass, the lowest void ratio of Fuggle et al.
// (2014) and the best gravel-to-sand ratio (1.5) of Xiao et al. (2012). For the TX190L geogrid
// (rib length 60 mm):
//   BM50  Dmax = 0.5 rib = 30 mm, Dmin = 14.3 mm: 444 coarse + 2,752 fine spheres
//   BM70  Dmax = 0.7 rib = 42 mm, Dmin = 20 mm:   280 coarse + 1,732 fine spheres
// (the thesis's §5.3 text says "280 particles with a diameter equal to 40 mm"; the counts give
// 40 % fines by mass only with 42 mm, as Dmax = 0.7 × 60 mm says: with 40 mm they would give
// 43.6 %).
//
// Counts here: solid volume = layer volume × (1 − porosity); the mass fractions are volume
// fractions (one density); each size's count is its volume over one sphere's, rounded. What the
// thesis's counts imply about its box and porosity is worked out in tests/study/lab/gradation/
// binary_mixture_test.cc (ThesisCounts*): a 250 mm layer in a 0.35 m × 0.35 m periodic box at
// porosity 0.408 holds the BM70 counts; the BM50 counts are, to 0.2 %, those of the same
// volume filled with a Dmax = 36 mm (0.6 × rib) mixture, not of the 30/14.3 mm spheres.
#pragma once

#include <cstdint>
#include <string_view>

#include "study/lab/gradation/sieve_gradation.h"

namespace interlock::gradation {

// The thesis's mixture parameters (above): the one place they are written. The cyclic plate
// test's declaration (study/protocols/cyclic_plate/cyclic_plate_options.cc) takes its defaults
// from here.
inline constexpr double kThesisBm50DmaxOverRib = 0.5;   // BM50: Dmax = 0.5 rib length [-]
inline constexpr double kThesisSizeRatio = 2.1;         // PSR = Dmax / Dmin [-]
inline constexpr double kThesisFinesMassFraction = 0.4;  // fines mass / total mass [-]

struct BinaryMixtureSpec {
  double dmax_over_rib = kThesisBm50DmaxOverRib;  // coarse diameter / rib length [-]
  double size_ratio = kThesisSizeRatio;           // Dmax / Dmin [-], >= 1
  double fines_mass_fraction = kThesisFinesMassFraction;  // fine mass / total mass [-], 0 .. 1
  double rib_length = 0.060;         // geogrid rib length [m] (TX190L: 60 mm)

  double CoarseDiameter() const { return dmax_over_rib * rib_length; }   // Dmax [m]
  double FineDiameter() const { return CoarseDiameter() / size_ratio; }  // Dmin [m]
};

// The thesis's two mixtures for the TX190L geogrid (§5.3, "Preparation and cyclic loading test").
BinaryMixtureSpec ThesisBm50();  // Dmax 30 mm, PSR 2.1 (Dmin 14.29 mm; the thesis rounds 14.3)
BinaryMixtureSpec ThesisBm70();  // Dmax 42 mm, PSR 2.1 (Dmin 20 mm)

// The layer the mixture fills: a box periodic in x and y, `thickness` tall. The defaults are the
// box inferred from the thesis's BM70 counts (see above); the thesis gives only the thickness.
struct LayerBox {
  double length_x = 0.35;    // periodic length along x [m]
  double length_y = 0.35;    // periodic length along y [m]
  double thickness = 0.250;  // layer thickness [m] (thesis §5.3: 250 mm)

  double Volume() const { return length_x * length_y * thickness; }  // [m³]
};

struct ParticleCounts {
  double coarse_diameter = 0.0;  // Dmax [m]
  double fine_diameter = 0.0;    // Dmin [m]
  std::int64_t coarse = 0;       // number of coarse spheres
  std::int64_t fine = 0;         // number of fine spheres
  double solid_volume = 0.0;     // layer volume × (1 − porosity): the target [m³]
  double porosity_used = 0.0;    // the target porosity [-]

  // What the rounded counts hold and give (they differ from the targets by under half a sphere
  // of each size).
  double CountedSolidVolume() const;        // [m³]
  double CountedFinesMassFraction() const;  // [-]
};

// Throws InputError naming `path`/field, the value and the rule: rib_length and dmax_over_rib
// finite and > 0, size_ratio finite and >= 1, fines_mass_fraction within 0 .. 1.
void Validate(const BinaryMixtureSpec& spec, std::string_view path = "gradation");

// Throws InputError (`path`/length_x, ...) unless every length is finite and > 0.
void Validate(const LayerBox& layer, std::string_view path = "layer");

// The counts of each size that fill `layer` at `target_porosity`. Throws InputError for an
// invalid spec or layer (paths "gradation/..." and "layer/..."), target_porosity outside
// [0, 1) ("gradation/target_porosity"), Dmax larger than the layer thickness or than the
// smaller periodic length (a sphere that cannot fit the box), or a layer that holds no whole
// sphere.
ParticleCounts BinaryMixtureCounts(const BinaryMixtureSpec& spec, const LayerBox& layer,
                                   double target_porosity);

// The mixture as a degenerate sieve table (sieve_gradation.h): sizes Dmin, Dmin, Dmax, Dmax
// passing 0, 100·f, 100·f, 100 (f the fines mass fraction); for size_ratio 1 the single size
// twice, passing 0 and 100. SampleParticles on it gives BinaryMixtureCounts's counts.
SieveTable BinaryMixtureTable(const BinaryMixtureSpec& spec);

}  // namespace interlock::gradation
