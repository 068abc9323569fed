#include "study/lab/morphology/flat_elongated.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace interlock::morphology {
namespace {

double Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
}

}  // namespace

std::vector<Point2> ConvexHull(std::vector<Point2> points) {
  std::sort(points.begin(), points.end(), [](const Point2& a, const Point2& b) {
    return a.u < b.u || (a.u == b.u && a.v < b.v);
  });
  points.erase(
      std::unique(points.begin(), points.end(),
                  [](const Point2& a, const Point2& b) { return a.u == b.u && a.v == b.v; }),
      points.end());
  if (points.size() < 3) return points;
  std::vector<Point2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Point2& p : points) {  // lower hull
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) {  // upper hull
    const Point2& p = points[i];
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

ViewDimensions MeasureDimensions(const Outline& outline) {
  const std::vector<Point2> hull = ConvexHull(outline.boundary);
  ViewDimensions d;
  if (hull.size() < 2) return d;
  // Largest Feret diameter: the farthest pair of hull vertices. O(h²) over a few hundred hull
  // vertices at the default resolution; rotating calipers would not pay for itself here.
  std::size_t a = 0;
  std::size_t b = 1;
  double best = -1.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    for (std::size_t j = i + 1; j < hull.size(); ++j) {
      const double d2 = (hull[i].u - hull[j].u) * (hull[i].u - hull[j].u) +
                        (hull[i].v - hull[j].v) * (hull[i].v - hull[j].v);
      if (d2 > best) {
        best = d2;
        a = i;
        b = j;
      }
    }
  }
  d.longest = std::sqrt(best);
  // Width across it: the spread of the hull along the unit normal of the longest chord.
  const double nu = -(hull[b].v - hull[a].v) / d.longest;
  const double nv = (hull[b].u - hull[a].u) / d.longest;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Point2& p : hull) {
    const double s = p.u * nu + p.v * nv;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  d.perpendicular = hi - lo;
  // Smallest caliper width: attained with one caliper flush with a hull edge, so the least over
  // edges of the farthest hull vertex from that edge's line.
  d.smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2& p = hull[i];
    const Point2& q = hull[(i + 1) % hull.size()];
    const double length = std::hypot(q.u - p.u, q.v - p.v);
    if (length == 0.0) continue;
    double farthest = 0.0;
    for (const Point2& r : hull) farthest = std::max(farthest, Cross(p, q, r) / length);
    d.smallest = std::min(d.smallest, farthest);
  }
  if (!std::isfinite(d.smallest)) d.smallest = d.perpendicular;
  return d;
}

double FlatElongatedRatio(const std::vector<ViewDimensions>& views, FeWidth reading) {
  double largest = 0.0;
  double smallest = std::numeric_limits<double>::infinity();
  for (const ViewDimensions& v : views) {
    largest = std::max({largest, v.longest, v.Width(reading)});
    smallest = std::min({smallest, v.longest, v.Width(reading)});
  }
  return smallest > 0.0 ? largest / smallest : std::numeric_limits<double>::infinity();
}

}  // namespace interlock::morphology
