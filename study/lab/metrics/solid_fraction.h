// Solid fraction of a horizontal slab of a periodic bed: the exact volume of the sphere parts
// inside z0 <= z <= z1 (spherical caps), over the slab volume. Used for packing checks and
// porosity per lift.
#pragma once

#include "engine/world.h"

namespace interlock {

// Volume of the part of a sphere (centre height zc, radius r) between the heights z0 < z1.
double SphereVolumeBetween(double zc, double r, double z0, double z1);

// Solid fraction of the slab z0..z1 over the whole periodic cross-section of the domain.
double SolidFractionInSlab(const World& world, double z0, double z1);

// Height of the bed's top: the mean of the highest sphere tops over the cross-section, taken
// as the mean top of the spheres whose tops are in the highest `top_fraction` of all.
double BedTop(const World& world, double top_fraction = 0.02);

}  // namespace interlock
