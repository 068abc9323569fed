// Puts a GeogridGeometry into a World: one sphere per geometry sphere and one parallel bond per
// geometry bond. The geometry's explicit bond list is used rather than World::BondGroup's
// proximity search, so that two ribs crossing near a junction can never be bonded by accident.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/world.h"
#include "study/lab/geogrid/geogrid_geometry.h"

namespace interlock::geogrid {

// Adds the spheres (material `material`, group mask `groups`, mass from the material density)
// and bonds of `g` to `world` and returns the stable body ids in geometry order (ids[i] is
// sphere i). A periodic sheet needs a world periodic along x and y with the sheet's box lengths
// (relative 1e-9), or its ribs would not close across the faces: otherwise InputError.
// `inertia_scale` multiplies every sphere's inertial mass (SphereSpec::inertia_scale; selective
// mass scaling of the geogrid in a specimen of much heavier aggregate).
std::vector<BodyId> InstallGeogrid(World& world, const GeogridGeometry& g, MaterialId material,
                                   BondTypeId bond_type, std::uint32_t groups,
                                   double inertia_scale = 1.0);

}  // namespace interlock::geogrid
