// Heap surface: the angle of repose of a conical heap from the positions of its spheres.
//
// The free surface is read as the upper envelope of the spheres. Around the heap's axis the
// plane is cut into `sectors` equal angular sectors and each sector into radial bins of
// `bin_width`; the surface point of a bin is the highest point, over the bin's centre radius,
// of the spheres whose centres lie in the sector, each seen along the radial line through its
// centre (so bins narrower than a particle still find the surface). A sector's surface runs
// outward from its first occupied bin until two bins in a row are empty (the toe: isolated
// particles beyond it, which rolled away, are ignored).
//
// The heap height is the top of the sector-averaged surface profile (not the single highest
// sphere, which may be one particle perched on the top). The flank is the part of the surface
// outward of that top (the profile's peak radius: a stream may leave a shallow crater at the
// axis, and a bin near the axis holds few particles, whose highest may lie deep in the heap),
// between fit_lower and fit_upper of the heap height and at least min_height high (the flat
// top under the stream, the rounded toe and the single layer of particles that rolled out over
// the floor are left out). A least-squares line h = a + b·r fits it, refitted without the
// points more than three robust standard deviations off the line; the angle of repose is
// atan(−b). Each sector gives an angle (their mean and spread say how conical the heap is);
// one line through the flank points of all sectors gives the pooled angle and, where it meets
// the floor, the base radius.
//
// The heap's axis is found from the heap itself: the centroid (in x, y) of the sphere volume
// whose tops are in the upper half of the heap, which for a cone lies on its axis and is not
// pulled by particles that rolled away.
#pragma once

#include <vector>

#include "engine/vec3.h"

namespace interlock {

struct SurfaceSphere {
  Vec3 centre;          // [m]
  double radius = 0.0;  // [m]
};

struct HeapFitOptions {
  double floor_height = 0.0;  // heights are measured from here [m]
  int sectors = 8;            // angular sectors about the axis
  double bin_width = 0.01;    // radial bin [m], about half a particle size
  double fit_lower = 0.2;     // flank: surface heights in [fit_lower, fit_upper] × heap height
  double fit_upper = 0.8;
  double min_height = 0.0;  // and at least this high [m] (a particle size: the single layer of
                            // particles that rolled out over the floor is not the flank)
  int min_points = 3;       // fewer flank points in a sector: no angle for it
};

struct HeapFit {
  double centre_x = 0.0, centre_y = 0.0;  // the heap's axis [m]
  double height = 0.0;            // top of the sector-averaged profile above floor_height [m]
  double highest_top = 0.0;       // the highest sphere top above floor_height [m]
  double peak_radius = 0.0;       // radius of the profile's highest bin (its centre) [m]
  double angle_deg = 0.0;         // mean of the sector angles [°] (NaN if no sector fitted)
  double angle_std_deg = 0.0;     // sample standard deviation of the sector angles [°]
  double pooled_angle_deg = 0.0;  // one line through all sectors' flank points [°]
  double base_radius = 0.0;       // where the pooled line meets the floor [m]
  int sectors_fitted = 0;
  int flank_points = 0;                  // surface points used by the pooled fit
  std::vector<double> sector_angle_deg;  // per sector, NaN where too few points
  // Surface profile: bin-centre radius [m] and the mean over sectors of the bin's surface
  // height [m], out to the farthest bin any sector's surface reached.
  std::vector<double> profile_radius, profile_height;
};

// Throws std::invalid_argument for options out of range (sectors < 1, bin_width <= 0,
// not 0 <= fit_lower < fit_upper <= 1) or no spheres.
HeapFit FitHeapSurface(const std::vector<SurfaceSphere>& spheres, const HeapFitOptions& options);

}  // namespace interlock
