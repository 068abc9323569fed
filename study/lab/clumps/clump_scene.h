// Clump scenes: the bridge from the clump templates of study/lab/clumps/ (geometry only, pebbles
// with a `position`) to the engine's rigid clumps (engine/clumps.h, pebbles with a `center`), and
// the seeded placement of many clumps in a region.
//
// Placement works on a lattice of cubic cells, each as wide as the sphere that holds the
// template in any orientation (its bounding sphere about the centre of its bounding box) plus a
// gap: one clump per cell, rotated at random and shifted at random inside the slack its cell
// leaves, so that no two clumps can overlap whatever their orientations. Cells are filled layer
// by layer from the bottom (z) up, the cells of a layer in random order, which is what a hopper
// or a pluviation column wants: the placements come out ordered by height.
//
// Random numbers come from std::mt19937_64, whose output the C++ standard fixes, mapped to
// doubles here rather than by std::uniform_real_distribution, whose algorithm the standard
// leaves to the library: the same seed gives the same scene with any standard library.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "engine/world.h"
#include "study/lab/clumps/clump_template.h"

namespace interlock {

// The engine's shape for a template (positions become centres, radii kept, name kept).
ClumpShapeSpec ToClumpShapeSpec(const clumps::ClumpTemplate& t,
                                ClumpMassRule rule = ClumpMassRule::kUnion);
// Adds the template's shape to the world (World::AddClumpShape: InputError for a bad shape).
ClumpShapeId AddClumpTemplate(World& world, const clumps::ClumpTemplate& t,
                              ClumpMassRule rule = ClumpMassRule::kUnion);

// Seeded random numbers, the same on every platform and standard library.
class SceneRandom {
 public:
  explicit SceneRandom(std::uint64_t seed) : engine_(seed) {}
  double Uniform();                            // [0, 1), 53 random bits
  double Uniform(double lower, double upper);  // [lower, upper)
  std::size_t Index(std::size_t n);            // 0 .. n-1 (n > 0), by rejection: unbiased
  Quat Orientation();  // uniformly distributed rotation (Shoemake 1992, "Uniform random rotations")

 private:
  std::mt19937_64 engine_;
};

// The smallest sphere about the centre of the template's bounding box that holds every pebble:
// any rotation about that centre keeps the template inside it.
struct BoundingSphere {
  Vec3 centre;          // template frame [m]
  double radius = 0.0;  // [m]
};
BoundingSphere TemplateBoundingSphere(const clumps::ClumpTemplate& t);

// Where clumps may go: an axis-aligned box, optionally cut down to the vertical cylinder of
// `cylinder_radius` about the box's vertical centre line. upper.z may be +infinity: layers are
// then stacked as high as the count needs (a hopper column).
struct PlacementRegion {
  Vec3 lower;
  Vec3 upper;
  double cylinder_radius = 0.0;  // [m]; 0: the whole box
};

struct ClumpPlacement {
  Vec3 position;     // where the template frame's origin goes [m] (ClumpSpec::position)
  Quat orientation;  // template frame → world (ClumpSpec::orientation)
  Vec3 centre;       // where the bounding sphere's centre went [m]
};

// One lattice cell of `cell` metres across per clump (cell >= 2 × bounding radius), bottom
// layer first, each layer's cells taken in random order; each clump rotated at random and
// shifted at random within the slack (cell − 2 × bounding radius) / 2 along each axis.
// Throws InputError when the region holds fewer than `count` cells or none at all.
std::vector<ClumpPlacement> PlaceClumps(const clumps::ClumpTemplate& t, std::size_t count,
                                        const PlacementRegion& region, double cell,
                                        SceneRandom& random);

// Number of cells of one layer of PlaceClumps (for flow rates through a column).
std::size_t CellsPerLayer(const PlacementRegion& region, double cell);

}  // namespace interlock
