#include "study/lab/geogrid/lattice.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace interlock::geogrid {

void ConnectNeighbours(JunctionLattice& lattice, double rib_length) {
  const std::size_t count = lattice.junction.size();
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = i + 1; j < count; ++j) {
      const Vec3 d = lattice.junction[j] - lattice.junction[i];
      if (std::abs(Norm(d) - rib_length) <= 1e-9 * rib_length) {
        lattice.edges.push_back(
            {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), (1.0 / Norm(d)) * d});
      }
    }
  }
}

void PlaceSpheres(const GeogridProduct& p, const JunctionLattice& lattice, const Domain* wrap,
                  GeogridGeometry& g) {
  const std::size_t junctions = lattice.junction.size();
  const std::size_t n = static_cast<std::size_t>(p.spheres_per_rib);
  const double r = p.sphere_radius;
  const double rj = p.junction_radius;
  // Uniform gap between neighbours along the rib; Validate() allowed a 1e-9 relative excess of
  // the spheres over the rib length, which is taken as touching.
  const double gap = std::max(0.0, (p.rib_length - 2.0 * rj - 2.0 * n * r) / (n + 1.0));
  const std::size_t total = junctions + lattice.edges.size() * n;
  g.position.reserve(total);
  g.radius.reserve(total);
  g.role.reserve(total);
  g.rib.reserve(total);
  g.bonds.reserve(lattice.edges.size() * (n + 1));
  auto place = [&](const Vec3& x) { return wrap ? wrap->Wrap(x) : x; };
  for (const Vec3& x : lattice.junction) {
    g.position.push_back(place(x));
    g.radius.push_back(rj);
    g.role.push_back(SphereRole::kJunction);
    g.rib.push_back(-1);
  }
  for (std::size_t e = 0; e < lattice.edges.size(); ++e) {
    const JunctionLattice::Edge& edge = lattice.edges[e];
    const Vec3& origin = lattice.junction[edge.from];
    const auto first = static_cast<std::uint32_t>(g.position.size());
    for (std::size_t k = 1; k <= n; ++k) {
      const double s = rj + r + gap * k + 2.0 * r * (k - 1.0);
      g.position.push_back(place(origin + s * edge.direction));
      g.radius.push_back(r);
      g.role.push_back(SphereRole::kRib);
      g.rib.push_back(static_cast<int>(e));
    }
    const auto last = static_cast<std::uint32_t>(first + n - 1);
    // from-junction – sphere 1 – ... – sphere n – to-junction: n + 1 bonds.
    g.bonds.emplace_back(std::min(edge.from, first), std::max(edge.from, first));
    for (std::uint32_t k = first; k < last; ++k) g.bonds.emplace_back(k, k + 1);
    g.bonds.emplace_back(std::min(edge.to, last), std::max(edge.to, last));
  }
  g.junction_count = junctions;
  g.rib_count = lattice.edges.size();
}

std::size_t CountTriangles(const JunctionLattice& lattice) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edge_set;
  std::vector<std::vector<std::uint32_t>> neighbours(lattice.junction.size());
  for (const auto& e : lattice.edges) {
    edge_set.emplace(std::min(e.from, e.to), std::max(e.from, e.to));
    neighbours[e.from].push_back(e.to);
    neighbours[e.to].push_back(e.from);
  }
  // Each triangle u < v < w once: from its smallest vertex u and edge (u, v).
  std::size_t triangles = 0;
  for (std::uint32_t u = 0; u < neighbours.size(); ++u) {
    for (std::uint32_t v : neighbours[u]) {
      if (v <= u) continue;
      for (std::uint32_t w : neighbours[v]) {
        if (w > v && edge_set.count({u, w})) ++triangles;
      }
    }
  }
  return triangles;
}

void SetBoundingBox(GeogridGeometry& g) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (std::size_t i = 0; i < g.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], g.position[i][a] - g.radius[i]);
      hi[a] = std::max(hi[a], g.position[i][a] + g.radius[i]);
    }
  }
  g.box_lower = lo;
  g.box_upper = hi;
}

}  // namespace interlock::geogrid
