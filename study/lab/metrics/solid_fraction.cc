#include "study/lab/metrics/solid_fraction.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace interlock {

double SphereVolumeBetween(double zc, double r, double z0, double z1) {
  // Volume of the sphere below height h above its bottom: pi·h²·(3r - h)/3.
  auto below = [&](double z) {
    const double h = std::clamp(z - (zc - r), 0.0, 2.0 * r);
    return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
  };
  return below(z1) - below(z0);
}

double SolidFractionInSlab(const World& world, double z0, double z1) {
  const Bodies& b = world.bodies();
  const Vec3 length = world.domain().Lengths();
  double solid = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    solid += SphereVolumeBetween(b.position[i].z, b.radius[i], z0, z1);
  }
  return solid / (length.x * length.y * (z1 - z0));
}

double BedTop(const World& world, double top_fraction) {
  const Bodies& b = world.bodies();
  if (b.size() == 0) return 0.0;
  std::vector<double> tops(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) tops[i] = b.position[i].z + b.radius[i];
  std::sort(tops.begin(), tops.end(), std::greater<>());
  const std::size_t k = std::max<std::size_t>(1, static_cast<std::size_t>(top_fraction * tops.size()));
  double sum = 0.0;
  for (std::size_t i = 0; i < k; ++i) sum += tops[i];
  return sum / static_cast<double>(k);
}

}  // namespace interlock
