#include "engine/walls.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/error.h"
#include "engine/format.h"

namespace interlock {
namespace {

std::string VecString(const Vec3& v) { return fmt::format("({}, {}, {})", v.x, v.y, v.z); }

}  // namespace

void WallSpec::Validate(const std::string& where) const {
  contact.Validate(where);
  auto unit = [&](const char* name, const Vec3& v) {
    if (!IsFinite(v) || std::abs(Norm(v) - 1.0) > 1e-9) {
      throw InputError(where + " " + name, VecString(v), "must be a unit vector");
    }
  };
  if (!IsFinite(point)) throw InputError(where + " point", VecString(point), "must be finite");
  if (!IsFinite(velocity)) {
    throw InputError(where + " velocity", VecString(velocity), "must be finite");
  }
  if (shape == WallShape::kPlane) {
    unit("normal", normal);
  } else {
    unit("axis_u", axis_u);
    unit("axis_v", axis_v);
    if (std::abs(Dot(axis_u, axis_v)) > 1e-9) {
      throw InputError(where + " axis_v", VecString(axis_v), "must be orthogonal to axis_u");
    }
    if (!(half_u > 0.0)) {
      throw InputError(where + " half_u", FormatNumber(half_u), "must be positive");
    }
    if (!(half_v > 0.0)) {
      throw InputError(where + " half_v", FormatNumber(half_v), "must be positive");
    }
  }
}

bool WallGeometry(const WallSpec& spec, const WallState& state, const Domain& domain,
                  const Vec3& centre, double radius, double cutoff, WallContactGeometry& out) {
  const Vec3 origin = spec.point + state.displacement;
  if (spec.shape == WallShape::kPlane) {
    const double distance = Dot(centre - origin, spec.normal);
    const double overlap = radius - distance;
    if (-overlap > cutoff) return false;
    out.normal = -spec.normal;
    out.overlap = overlap;
    out.contact_point = centre - distance * spec.normal;
    return true;
  }
  // Rectangle: clamp the in-plane coordinates of the centre to the rectangle.
  const Vec3 offset = domain.MinimumImage(centre - origin);
  double u = Dot(offset, spec.axis_u);
  double v = Dot(offset, spec.axis_v);
  u = std::fmax(-spec.half_u, std::fmin(spec.half_u, u));
  v = std::fmax(-spec.half_v, std::fmin(spec.half_v, v));
  const Vec3 closest_offset = u * spec.axis_u + v * spec.axis_v;
  const Vec3 to_wall = closest_offset - offset;  // from the centre to the closest point
  const double distance_sq = SquaredNorm(to_wall);
  const double reach = radius + cutoff;
  if (distance_sq > reach * reach) return false;
  const double distance = std::sqrt(distance_sq);
  if (distance > 0.0) {
    out.normal = (1.0 / distance) * to_wall;
  } else {
    // Centre exactly on the rectangle: push along its normal, towards the side it came from.
    out.normal = -Cross(spec.axis_u, spec.axis_v);
  }
  out.overlap = radius - distance;
  out.contact_point = centre + to_wall;
  return true;
}

}  // namespace interlock
