#include "study/lab/morphology/angularity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/error.h"

namespace interlock::morphology {

void AngularityOptions::Validate() const {
  if (sides < 3 || sides > 10000) {
    throw InputError("angularity sides", std::to_string(sides), "must be 3 to 10000");
  }
  if (!std::isfinite(class_width_deg) || class_width_deg <= 0.0 || class_width_deg > 360.0) {
    throw InputError("angularity class_width_deg", fmt::format("{}", class_width_deg),
                     "must be in (0, 360] degrees");
  }
  if (!std::isfinite(smoothing) || smoothing < 0.0 || smoothing > 0.1) {
    throw InputError("angularity smoothing", fmt::format("{}", smoothing),
                     "must be 0 to 0.1 of the perimeter");
  }
  if (start_phases < 1 || start_phases > 1000) {
    throw InputError("angularity start_phases", std::to_string(start_phases), "must be 1 to 1000");
  }
  if (!std::isfinite(max_class_deg) || max_class_deg < 0.0) {
    throw InputError("angularity max_class_deg", fmt::format("{}", max_class_deg),
                     "must be a non-negative number of degrees");
  }
}

PolygonAngularity PolygonAngularityOf(const std::vector<Point2>& polygon,
                                      const AngularityOptions& options) {
  options.Validate();
  const std::size_t n = polygon.size();
  if (n < 3) {
    throw InputError("polygon", std::to_string(n) + " vertices", "needs at least 3 vertices");
  }
  PolygonAngularity result;
  result.vertex_angle_deg.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& prev = polygon[(i + n - 1) % n];
    const Point2& here = polygon[i];
    const Point2& next = polygon[(i + 1) % n];
    // Signed turn from the incoming to the outgoing side, left (counter-clockwise) positive;
    // the interior angle of a counter-clockwise polygon is 180° minus the turn, so convex
    // vertices have α < 180° and concave ones α > 180°.
    const double in_u = here.u - prev.u;
    const double in_v = here.v - prev.v;
    const double out_u = next.u - here.u;
    const double out_v = next.v - here.v;
    const double turn = std::atan2(in_u * out_v - in_v * out_u, in_u * out_u + in_v * out_v);
    result.vertex_angle_deg[i] = 180.0 - turn * 180.0 / std::numbers::pi;
  }
  const double w = options.class_width_deg;
  const int classes = static_cast<int>(std::floor(options.max_class_deg / w + 1e-9)) + 1;
  result.class_count.assign(classes, 0);
  result.angle_change_deg.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double beta = std::abs(result.vertex_angle_deg[i] - result.vertex_angle_deg[(i + 1) % n]);
    result.angle_change_deg[i] = beta;
    // Class k holds [k·w, (k+1)·w); the 1e-9 (of a class width) keeps an exact 120° out of the 110°
    // class despite rounding in atan2.
    const int k = static_cast<int>(std::floor(beta / w + 1e-9));
    if (k < classes) ++result.class_count[k];
  }
  for (int k = 0; k < classes; ++k) result.angularity_deg += k * w * result.class_count[k];
  return result;
}

std::vector<Point2> EqualArcPolygon(const std::vector<Point2>& polygon, int sides,
                                    std::size_t start, double offset) {
  const std::size_t n = polygon.size();
  std::vector<Point2> vertices;
  if (n == 0 || sides < 1) return vertices;
  const double total = ClosedLength(polygon);
  if (!(total > 0.0)) return std::vector<Point2>(sides, polygon[0]);
  const double step = total / sides;
  offset = std::fmod(std::fmod(offset, total) + total, total);
  // Walk the edges from vertex `start`, dropping a vertex at arc lengths offset + m·step.
  double walked = 0.0;  // arc length from `start` to the start of the current edge
  std::size_t k = start % n;
  std::size_t edges_walked = 0;
  for (int m = 0; m < sides; ++m) {
    const double target = offset + m * step;
    for (;;) {
      const Point2& a = polygon[k];
      const Point2& b = polygon[(k + 1) % n];
      const double edge = std::hypot(b.u - a.u, b.v - a.v);
      // The last vertices may lie past the walk's start when offset > 0: the walk goes on
      // round the closed polygon (at most two turns).
      if (walked + edge >= target || edges_walked >= 2 * n) {
        const double t = edge > 0.0 ? std::clamp((target - walked) / edge, 0.0, 1.0) : 0.0;
        vertices.push_back({a.u + t * (b.u - a.u), a.v + t * (b.v - a.v)});
        break;
      }
      walked += edge;
      k = (k + 1) % n;
      ++edges_walked;
    }
  }
  return vertices;
}

std::size_t FarthestFromCentroid(const std::vector<Point2>& polygon) {
  // Area centroid (shoelace moments); falls back to the vertex mean for a degenerate polygon.
  double a2 = 0.0;
  double cu = 0.0;
  double cv = 0.0;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Point2& p = polygon[k];
    const Point2& q = polygon[(k + 1) % n];
    const double cross = p.u * q.v - q.u * p.v;
    a2 += cross;
    cu += (p.u + q.u) * cross;
    cv += (p.v + q.v) * cross;
  }
  if (std::abs(a2) > 0.0) {
    cu /= 3.0 * a2;
    cv /= 3.0 * a2;
  } else {
    cu = cv = 0.0;
    for (const Point2& p : polygon) {
      cu += p.u / n;
      cv += p.v / n;
    }
  }
  std::size_t best = 0;
  double best_d2 = -1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d2 =
        (polygon[k].u - cu) * (polygon[k].u - cu) + (polygon[k].v - cv) * (polygon[k].v - cv);
    if (d2 > best_d2 * (1.0 + 1e-12)) {
      best_d2 = d2;
      best = k;
    }
  }
  return best;
}

std::vector<Point2> Smoothed(const std::vector<Point2>& polygon, int half_width) {
  const std::size_t n = polygon.size();
  if (half_width <= 0 || n < 3) return polygon;
  const int w = static_cast<int>(std::min<std::size_t>(half_width, (n - 1) / 2));
  std::vector<Point2> smoothed(n);
  for (std::size_t k = 0; k < n; ++k) {
    double u = 0.0;
    double v = 0.0;
    for (int d = -w; d <= w; ++d) {
      const Point2& p = polygon[(k + n + d) % n];
      u += p.u;
      v += p.v;
    }
    smoothed[k] = {u / (2 * w + 1), v / (2 * w + 1)};
  }
  return smoothed;
}

double OutlineAngularity(const Outline& outline, const AngularityOptions& options) {
  options.Validate();
  const std::vector<Point2> boundary = Smoothed(
      outline.boundary, static_cast<int>(std::lround(options.smoothing * outline.boundary.size())));
  const std::size_t anchor = FarthestFromCentroid(boundary);
  const double side = ClosedLength(boundary) / options.sides;
  double sum = 0.0;
  for (int phase = 0; phase < options.start_phases; ++phase) {
    const std::vector<Point2> polygon =
        EqualArcPolygon(boundary, options.sides, anchor, side * phase / options.start_phases);
    sum += PolygonAngularityOf(polygon, options).angularity_deg;
  }
  return sum / options.start_phases;
}

}  // namespace interlock::morphology
