// Clump templates: an aggregate particle as a rigid set of overlapping spheres ("pebbles").
//
// Peralta (2016, §3.3, "Clumps Properties Used for Modeling of Aggregate Morphology") models
// each aggregate particle as a PFC3D clump: a rigid body whose surface is the union of its
// pebbles. A template is the clump's shape in its own frame; the scene builder places scaled,
// rotated copies of it. This file holds only geometry (validation, size, scaling): mass
// properties and the engine's rigid-body clumps live elsewhere, so that the morphology tools
// (study/lab/morphology/) can analyse a template without an engine.
//
// Units: metres. A template's origin is its reference point; Scaled() scales about it, so the
// built-in templates are centred on the origin.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/vec3.h"

namespace interlock::clumps {

struct Pebble {
  Vec3 position;        // centre, m, in the template frame
  double radius = 0.0;  // m, > 0
};

// Axis-aligned bounds of the pebbles' surfaces (centre ± radius), m.
struct Extent {
  Vec3 lower;
  Vec3 upper;
  Vec3 Size() const { return upper - lower; }
  double LargestSide() const;
};

// What Scaled() makes equal to the target size.
enum class SizeMeasure {
  // The largest distance between two surface points, i.e. the largest Feret (caliper)
  // diameter: max over pebble pairs of |ci - cj| + ri + rj. Rotation-invariant; the dimension
  // a particle's longest axis has, and the one image analysis calls "longest dimension".
  kLargestDimension,
  // The diameter of the sphere of equal volume, (6V/π)^(1/3), V the volume of the union of
  // the pebbles (overlaps counted once). The usual "equivalent diameter" of DEM gradations.
  kVolumeEquivalentDiameter,
};

// Where a template breaks a rule: the pebble (index, or none for the template as a whole), the
// field ("radius", "position", "" for the template or the pebble as a whole), the value found
// and the rule. Validate() and the JSON reader word the location each in their own terms.
struct TemplateProblem {
  std::optional<std::size_t> pebble;
  std::string field;
  std::string value;
  std::string rule;
};

// The smallest pebble radius a template may have, as a fraction of its largest pebble's.
inline constexpr double kMinPebbleRadiusFraction = 1e-6;

struct ClumpTemplate {
  std::string name;
  std::vector<Pebble> pebbles;

  // The first rule the template breaks, if any: a name, at least one pebble, finite positions,
  // positive finite radii none below kMinPebbleRadiusFraction of the largest, and one connected
  // body (two pebbles are connected when they overlap
  // or touch, |ci - cj| <= ri + rj; the problem names the lowest-numbered pebble not connected
  // to pebble 0).
  std::optional<TemplateProblem> FindProblem() const;
  // Throws InputError("clump template 'NAME' pebble 3 radius", "-0.01", "must be ...").
  void Validate() const;

  // A copy scaled about the origin so that `measure` equals `target_size` (m). Throws
  // InputError naming the template when target_size is not positive and finite, or when the
  // template itself is invalid.
  ClumpTemplate Scaled(double target_size,
                       SizeMeasure measure = SizeMeasure::kLargestDimension) const;

  Extent Bounds() const;
  double LargestDimension() const;          // m, see SizeMeasure::kLargestDimension
  double Volume() const;                    // m³ of the union of the pebbles
  double VolumeEquivalentDiameter() const;  // m
};

// Geometry of a set of pebbles, shared with the morphology tools.
Extent PebbleBounds(const std::vector<Pebble>& pebbles);
double LargestDimension(const std::vector<Pebble>& pebbles);
// Volume of the union of the spheres: exact along z (the union of each column's chord
// intervals), midpoint rule over a samples × samples grid in x and y. For one sphere the error
// is 2e-4 at 64 samples and below 1e-5 at 256, the default.
double UnionVolume(const std::vector<Pebble>& pebbles, int samples = 256);

}  // namespace interlock::clumps
