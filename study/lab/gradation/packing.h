// Random loose placement of spheres in a box: the "pour" generator for a lift.
//
// Random sequential addition (RSA; Widom 1966, Feder 1980; for spheres e.g. Torquato,
// "Random Heterogeneous Materials", 2002, §11.1): spheres are placed one at a time at uniformly
// random positions, a position that overlaps a sphere already placed is rejected and redrawn,
// and a sphere once placed never moves. Largest first, as the small spheres then fill the
// gaps the large ones leave (the usual order for polydisperse RSA; smallest first jams the box
// for the large ones far earlier). The result is a loose, non-overlapping cloud — a pour's
// starting state, which the engine then drops under gravity (the thesis's lifts, §5.3). RSA
// of equal spheres jams near a solid fraction of 0.38 (Torquato 2002, §11.1.1; Zhang &
// Torquato 2013: 0.3841); a lift region should be sized for about 0.2-0.3.
//
// The box is periodic in x and y (minimum image, as the engine's Domain is) and bounded in z:
// each sphere lies wholly inside [z0, z1]. Overlaps are found on a cell grid whose cells are as
// wide as the smallest sphere; each sphere is listed in every cell its bounding cube touches, so
// that a query looks at a few cells whatever the size ratio (a grid sized by the largest sphere
// would scan hundreds of fines per trial at PSR 7).
//
// Deterministic for a given seed (std::mt19937_64 mapped by uniform.h, no threads).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/error.h"
#include "engine/vec3.h"

namespace interlock::gradation {

// The region [lower.x, upper.x] × [lower.y, upper.y] × [lower.z, upper.z] [m].
struct PackingRegion {
  Vec3 lower{0.0, 0.0, 0.0};    // [m]
  Vec3 upper{0.35, 0.35, 0.5};  // [m]

  Vec3 Lengths() const { return upper - lower; }
  double Volume() const;  // [m³]
};

struct PackingOptions {
  bool periodic_x = true;  // wrap in x (minimum image); false: spheres wholly inside x0..x1
  bool periodic_y = true;  // wrap in y
  double gap = 0.0;        // least clearance between two sphere surfaces [m], >= 0
  // Trial positions one sphere may have rejected in a row before the packing gives up with a
  // PackingError [-], >= 1. RSA needs few trials far from jamming and very many close to it.
  std::int64_t attempts_per_sphere = 20'000;
};

struct PackingResult {
  std::vector<Vec3> centers;    // centres [m], centers[i] for diameters[i] (the input order)
  double solid_fraction = 0.0;  // solid volume / region volume [-]
  std::int64_t attempts = 0;    // trial positions drawn in all [-]
};

// The packing could not place every sphere within its attempt budget: an input problem (too
// many spheres for the region), reported with how far it got.
class PackingError : public InputError {
 public:
  PackingError(std::int64_t placed, std::int64_t requested, double solid_fraction_reached,
               double solid_fraction_requested, std::int64_t attempts_per_sphere);

  std::int64_t placed() const { return placed_; }
  std::int64_t requested() const { return requested_; }
  double solid_fraction_reached() const { return solid_fraction_reached_; }      // [-]
  double solid_fraction_requested() const { return solid_fraction_requested_; }  // [-]

 private:
  std::int64_t placed_;
  std::int64_t requested_;
  double solid_fraction_reached_;
  double solid_fraction_requested_;
};

// Throws InputError naming `path`/field unless the region's extents are finite and positive.
void Validate(const PackingRegion& region, std::string_view path = "packing/region");
// Throws InputError unless gap is finite and >= 0 and attempts_per_sphere >= 1.
void Validate(const PackingOptions& options, std::string_view path = "packing/options");

// Places the spheres without overlap (and at least options.gap apart). Throws InputError for an
// invalid region or options, a diameter that is not finite and > 0 ("packing/diameters/i"), a
// sphere wider than the region's z extent or than a periodic length (it would meet its own
// image), or a solid volume not below the region's; PackingError when a sphere finds no place
// within its attempt budget.
PackingResult PackRandomLoose(std::span<const double> diameters, const PackingRegion& region,
                              std::uint64_t seed, const PackingOptions& options = {});

// Σ π d³ / 6 [m³].
double SolidVolume(std::span<const double> diameters);

// SolidVolume(diameters) / region.Volume() [-] (the spheres are all inside the region).
double SolidFraction(std::span<const double> diameters, const PackingRegion& region);

// Solid fraction of the slab z0 <= z <= z1 over the region's whole x-y cross-section [-]: the
// exact volume of the sphere parts inside the slab (spherical caps) over the slab's volume, as
// study/lab/metrics/solid_fraction.h does for a World. With periodic x and y the parts of a sphere
// that cross a side are inside the cross-section through its image, so no sphere is cut there.
// Throws InputError unless there is one centre per diameter.
double SolidFractionInSlab(std::span<const Vec3> centers, std::span<const double> diameters,
                           const PackingRegion& region, double z0, double z1);

}  // namespace interlock::gradation
