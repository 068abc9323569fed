// Brute-force checks of a GeogridGeometry shared by the geogrid tests: overlaps, bond gaps and
// connectivity, by minimum image in a periodic sheet. Header-only, in interlock::geogrid::test.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include "engine/domain.h"
#include "study/lab/geogrid/geogrid_geometry.h"

namespace interlock::geogrid::test {

inline Domain DomainOf(const GeogridGeometry& g) {
  Domain d;
  d.lower = g.box_lower;
  d.upper = g.box_upper;
  d.periodic = {g.periodic, g.periodic, false};
  return d;
}

// Surface gap of spheres i and j (negative: overlap) [m].
inline double SurfaceGap(const GeogridGeometry& g, std::size_t i, std::size_t j) {
  const Vec3 d = DomainOf(g).MinimumImage(g.position[j] - g.position[i]);
  return Norm(d) - g.radius[i] - g.radius[j];
}

// The smallest surface gap over all pairs within touching reach (1 m when none is) [m].
inline double MinimumGap(const GeogridGeometry& g) {
  const Domain box = DomainOf(g);
  double worst = 1.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const Vec3 d = box.MinimumImage(g.position[j] - g.position[i]);
      const double reach = g.radius[i] + g.radius[j];
      if (std::abs(d.x) > reach || std::abs(d.y) > reach || std::abs(d.z) > reach) continue;
      worst = std::min(worst, Norm(d) - reach);
    }
  }
  return worst;
}

// The largest |surface gap| over the bonded pairs [m].
inline double LargestBondGap(const GeogridGeometry& g) {
  double worst = 0.0;
  for (const auto& [a, b] : g.bonds) worst = std::max(worst, std::abs(SurfaceGap(g, a, b)));
  return worst;
}

// Number of connected components of the bond graph.
inline std::size_t Components(const GeogridGeometry& g) {
  std::vector<std::size_t> parent(g.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [a, b] : g.bonds) parent[find(a)] = find(b);
  std::size_t roots = 0;
  for (std::size_t i = 0; i < g.size(); ++i) roots += find(i) == i;
  return roots;
}

// Bonds per sphere.
inline std::vector<int> Degrees(const GeogridGeometry& g) {
  std::vector<int> degree(g.size(), 0);
  for (const auto& [a, b] : g.bonds) {
    ++degree[a];
    ++degree[b];
  }
  return degree;
}

}  // namespace interlock::geogrid::test
