// Measurements on a granular layer in a box periodic in x and y, restricted to the bodies of
// chosen groups (the aggregate, not the geogrid or a parked surcharge): solid volume and
// porosity of horizontal slabs, the surface height, and the highest particle under a footprint.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/world.h"

namespace interlock::cyclic {

// Solid volume of the group's spheres between heights z0 < z1 (exact spherical caps) [m³].
double SolidVolumeInSlab(const World& world, std::uint32_t group_mask, double z0, double z1);

// 1 − solid volume / slab volume over the whole periodic cross-section [-].
double SlabPorosity(const World& world, std::uint32_t group_mask, double z0, double z1);

// Porosity of consecutive slabs of `thickness` from z0 up to z1 (the last one may be thinner):
// the profile through the depth [-], lowest slab first.
std::vector<double> PorosityProfile(const World& world, std::uint32_t group_mask, double z0,
                                    double z1, double thickness);

// Surface height of the layer: the cross-section divided into square columns about `column`
// metres wide (a whole number along each periodic length), the highest sphere top in each, and
// the mean over the columns [m]. Columns no sphere centre falls in are left out.
double SurfaceHeight(const World& world, std::uint32_t group_mask, double column);

// The highest sphere top of the group among spheres that reach within `radius` of the vertical
// axis through (x, y) (horizontal minimum-image distance < radius + sphere radius) [m];
// -infinity when there is none.
double HighestTopUnder(const World& world, std::uint32_t group_mask, double x, double y,
                       double radius);

// Mean centre height of the group's spheres [m] (0 when there are none).
double MeanHeight(const World& world, std::uint32_t group_mask);

// Largest speed of the group's non-kinematic spheres [m/s].
double MaxSpeed(const World& world, std::uint32_t group_mask);

// Root-mean-square speed of the group's non-kinematic spheres [m/s] (0 when there are none).
double RmsSpeed(const World& world, std::uint32_t group_mask);

}  // namespace interlock::cyclic
