#include "study/lab/clumps/clump_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/error.h"

namespace interlock {

ClumpShapeSpec ToClumpShapeSpec(const clumps::ClumpTemplate& t, ClumpMassRule rule) {
  ClumpShapeSpec spec;
  spec.name = t.name;
  spec.mass_rule = rule;
  spec.pebbles.reserve(t.pebbles.size());
  for (const clumps::Pebble& p : t.pebbles) spec.pebbles.push_back({p.position, p.radius});
  return spec;
}

ClumpShapeId AddClumpTemplate(World& world, const clumps::ClumpTemplate& t, ClumpMassRule rule) {
  return world.AddClumpShape(ToClumpShapeSpec(t, rule));
}

double SceneRandom::Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double SceneRandom::Uniform(double lower, double upper) {
  return lower + (upper - lower) * Uniform();
}

std::size_t SceneRandom::Index(std::size_t n) {
  // Reject the top partial block of the 64-bit range so that every index is equally likely.
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t r = engine_();
  while (r >= limit) r = engine_();
  return static_cast<std::size_t>(r % range);
}

Quat SceneRandom::Orientation() {
  // Shoemake (1992): three uniform numbers give a unit quaternion uniform on S³, i.e. a rotation
  // uniform in SO(3).
  const double u1 = Uniform(), u2 = Uniform(), u3 = Uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double two_pi = 2.0 * std::numbers::pi;
  return Normalized(Quat{b * std::cos(two_pi * u3), a * std::sin(two_pi * u2),
                         a * std::cos(two_pi * u2), b * std::sin(two_pi * u3)});
}

BoundingSphere TemplateBoundingSphere(const clumps::ClumpTemplate& t) {
  const clumps::Extent e = t.Bounds();
  BoundingSphere s;
  s.centre = 0.5 * (e.lower + e.upper);
  for (const clumps::Pebble& p : t.pebbles) {
    s.radius = std::max(s.radius, Norm(p.position - s.centre) + p.radius);
  }
  return s;
}

namespace {

// Horizontal cell centres of one layer, in lattice order.
std::vector<Vec3> LayerCells(const PlacementRegion& region, double cell) {
  std::vector<Vec3> cells;
  const double cx = 0.5 * (region.lower.x + region.upper.x);
  const double cy = 0.5 * (region.lower.y + region.upper.y);
  const auto nx = static_cast<long>(std::floor((region.upper.x - region.lower.x) / cell + 1e-9));
  const auto ny = static_cast<long>(std::floor((region.upper.y - region.lower.y) / cell + 1e-9));
  for (long j = 0; j < ny; ++j) {
    for (long i = 0; i < nx; ++i) {
      const double x = cx + (static_cast<double>(i) - 0.5 * static_cast<double>(nx - 1)) * cell;
      const double y = cy + (static_cast<double>(j) - 0.5 * static_cast<double>(ny - 1)) * cell;
      if (region.cylinder_radius > 0.0 &&
          std::hypot(x - cx, y - cy) + 0.5 * cell > region.cylinder_radius * (1.0 + 1e-12)) {
        continue;
      }
      cells.push_back({x, y, 0.0});
    }
  }
  return cells;
}

}  // namespace

std::size_t CellsPerLayer(const PlacementRegion& region, double cell) {
  return LayerCells(region, cell).size();
}

std::vector<ClumpPlacement> PlaceClumps(const clumps::ClumpTemplate& t, std::size_t count,
                                        const PlacementRegion& region, double cell,
                                        SceneRandom& random) {
  const BoundingSphere sphere = TemplateBoundingSphere(t);
  if (!(cell >= 2.0 * sphere.radius) || !std::isfinite(cell)) {
    throw InputError("placement cell", fmt::format("{}", cell),
                     fmt::format("must be finite and at least the template's bounding diameter "
                                 "({} m)",
                                 2.0 * sphere.radius));
  }
  const std::vector<Vec3> layer = LayerCells(region, cell);
  if (layer.empty() && count > 0) {
    throw InputError("placement region", fmt::format("{} m cells", cell),
                     "holds no cell: widen the region or make the clumps smaller");
  }
  const double height = region.upper.z - region.lower.z;
  const std::size_t layers_needed = layer.empty() ? 0 : (count + layer.size() - 1) / layer.size();
  if (std::isfinite(height)) {
    const auto layers = static_cast<std::size_t>(std::floor(height / cell + 1e-9));
    if (layers < layers_needed) {
      throw InputError("placement region", fmt::format("{} cells", layers * layer.size()),
                       fmt::format("holds fewer cells than the {} clumps to place", count));
    }
  }
  const double slack = 0.5 * (cell - 2.0 * sphere.radius);
  std::vector<ClumpPlacement> out;
  out.reserve(count);
  std::vector<std::size_t> order(layer.size());
  for (std::size_t k = 0; out.size() < count; ++k) {
    // Fisher–Yates shuffle of this layer's cells.
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[random.Index(i)]);
    const double z = region.lower.z + (static_cast<double>(k) + 0.5) * cell;
    for (std::size_t i = 0; i < order.size() && out.size() < count; ++i) {
      ClumpPlacement p;
      p.orientation = random.Orientation();
      const Vec3 jitter{random.Uniform(-slack, slack), random.Uniform(-slack, slack),
                        random.Uniform(-slack, slack)};
      p.centre = Vec3{layer[order[i]].x, layer[order[i]].y, z} + jitter;
      p.position = p.centre - Rotate(p.orientation, sphere.centre);
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace interlock
