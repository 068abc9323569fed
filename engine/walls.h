// Walls: rigid boundaries that bodies touch but that obey no equation of motion.
//
// As in PFC, a wall moves only as the user prescribes (a translation velocity) and reports the
// total force the bodies exert on it. Two shapes:
//   - kPlane: an infinite one-sided plane through `point` with unit `normal` pointing to the
//     side where bodies live; a sphere whose centre is closer than its radius (or behind) is
//     pushed back along `normal`.
//   - kRectangle: a finite two-sided rectangle centred at `point`, spanned by the unit axes
//     `axis_u`, `axis_v` with half-extents `half_u`, `half_v`; contact with its closest point,
//     edges and corners included.
// Each wall has its own linear-contact properties (e.g. the soft subgrade, kn = ks = 4.9e6 N/m).
#pragma once

#include <string>

#include "engine/contact_properties.h"
#include "engine/domain.h"
#include "engine/vec3.h"

namespace interlock {

enum class WallShape { kPlane, kRectangle };

struct WallSpec {
  std::string name;
  WallShape shape = WallShape::kPlane;
  Vec3 point{0.0, 0.0, 0.0};   // a point of the plane, or the rectangle's centre [m]
  Vec3 normal{0.0, 0.0, 1.0};  // plane: unit normal towards the bodies
  Vec3 axis_u{1.0, 0.0, 0.0};  // rectangle: first in-plane unit axis
  Vec3 axis_v{0.0, 1.0, 0.0};  // rectangle: second in-plane unit axis, orthogonal to axis_u
  double half_u = 0.5;         // rectangle half-extent along axis_u [m]
  double half_v = 0.5;         // rectangle half-extent along axis_v [m]
  Vec3 velocity{0.0, 0.0, 0.0};  // prescribed translation velocity [m/s]
  ContactProperties contact;

  void Validate(const std::string& where) const;
};

// Mutable part of a wall.
struct WallState {
  Vec3 displacement{0.0, 0.0, 0.0};  // translation since the wall was added [m]
  Vec3 velocity{0.0, 0.0, 0.0};      // current prescribed velocity [m/s]
  Vec3 force{0.0, 0.0, 0.0};         // total force the bodies exert on the wall this step [N]
  Vec3 displacement_at_build{0.0, 0.0, 0.0};  // for the neighbour-list skin test
};

// Closest-point geometry of a sphere against a wall. Returns false when farther than
// `cutoff` from the wall surface (distance - radius > cutoff).
struct WallContactGeometry {
  Vec3 normal;         // unit vector from the sphere centre towards the wall
  double overlap;      // radius - distance [m] (negative: a gap)
  Vec3 contact_point;  // point of the wall surface closest to the centre [m]
};

bool WallGeometry(const WallSpec& spec, const WallState& state, const Domain& domain,
                  const Vec3& centre, double radius, double cutoff, WallContactGeometry& out);

}  // namespace interlock
